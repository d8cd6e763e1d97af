// SPDX-License-Identifier: MIT
#pragma once
// The three orthogonal slice views (axial, coronal, sagittal; engine/render/ortho_slice.h): one
// texture per view, re-made only when its slice, the window/level, the overlays or the volume
// change. They share the crosshair (a voxel) with the picker and the live image, and the
// window/level with the picker's slice. Input: left click or drag moves the crosshair (release:
// the seed goes there), the wheel moves the slice, right-drag sets the window/level, Ctrl+wheel
// zooms about the mouse, middle-drag pans, hover shows voxel, RAS mm and value. GUI thread only.
#include <array>
#include <optional>
#include <vector>

#include <imgui.h>

#include "app/gui_gl.h"
#include "app/workbench.h"
#include "engine/render/ortho_slice.h"

namespace seed::gui {

struct SliceViewInput {
  const Volume* volume = nullptr;
  const std::vector<Seed>* seeds = nullptr;
  int selectedSeed = -1;
  const std::vector<Seedling>* seedlings = nullptr;  // overlay tints (matte.tint), in order
  SeedlingMembers members;                           // their shown voxels
};

// A left click (or the end of a left drag) on a view: the seed goes to `voxel`; `newSeed` when
// Shift was held (plant another seed rather than move the current one).
struct SliceClick {
  glm::ivec3 voxel{0};
  bool newSeed = false;
};

// The crosshair's mark in the 3-D views (picker, live image): a small cross at `at`.
void crosshairMarker(ImDrawList* drawList, ImVec2 at);

class SliceViews {
 public:
  glm::ivec3 crosshair{0};  // 0-based voxel index, inside the volume
  WindowLevel wl;
  bool showSeedlings = true;  // the seedling overlay
  static constexpr float kOverlayStrength = 0.45f;

  // A new volume: the crosshair at its centre voxel, the window from its 1-99% percentiles.
  void reset(const Volume& volume);
  // Draws the W/L row and the three views in `size` (side by side when wider than tall, else
  // stacked) at the cursor. Returns a click to act on.
  std::optional<SliceClick> draw(ImVec2 size, const SliceViewInput& in);
  // The last drawn image rectangle of a view (screen pixels), for scripts and tests.
  ImVec2 imageMin(SliceAxis axis) const { return views_[int(axis)].min; }
  ImVec2 imageSize(SliceAxis axis) const { return views_[int(axis)].size; }
  int sliceOf(SliceAxis axis) const { return views_[int(axis)].key.slice; }
  float zoomOf(SliceAxis axis) const { return views_[int(axis)].zoom; }
  glm::vec2 centreOf(SliceAxis axis) const { return views_[int(axis)].centre; }
  static constexpr float kMaxZoom = 16.0f;
  // Keeps `wl` and the session's field in step, once or more a frame: the side edited since the
  // last call wins (a drag, a preset or a script sets the view; loading or undo the session);
  // the field stays absent while the view shows the volume's automatic window.
  void syncWindow(std::optional<WindowLevel>& session);
  // The volume's own window at load (autoWindow): what a session without "sliceWindow" shows.
  const WindowLevel& automaticWindow() const { return automatic_; }
  // GPU memory of the three views' RGBA8 textures.
  size_t gpuBytes() const {
    size_t b = 0;
    for (const View& v : views_) b += size_t(v.texture.width()) * size_t(v.texture.height()) * 4;
    return b;
  }

 private:
  struct Key {
    const Volume* volume = nullptr;
    int slice = -1;
    WindowLevel wl;
    uint64_t membersVersion = 0;
    std::vector<float> tints;  // r, g, b per seedling, or empty when the overlay is off
    bool operator==(const Key&) const = default;
  };
  struct View {
    SliceFrame frame;
    Texture texture;
    Key key;
    ImVec2 min{0, 0}, size{0, 0};
    // Zoom (1 = the whole slice fits; up to kMaxZoom) about `centre`, the shown centre in texture
    // coordinates (0..1 across the slice image), kept so the image covers the view.
    float zoom = 1.0f;
    glm::vec2 centre{0.5f};
    glm::vec2 uvMin() const { return centre - 0.5f / zoom; }
  };
  void update(View& v, const SliceViewInput& in);
  std::optional<SliceClick> drawView(SliceAxis axis, ImVec2 cell, const SliceViewInput& in);

  std::array<View, 3> views_;
  const Volume* volume_ = nullptr;  // the frames are of this volume
  glm::ivec3 dims_{0};
  int dragButton_ = -1;  // the button the active view was pressed with (ImGuiMouseButton)
  WindowLevel automatic_, lastSynced_;
  int followedSeed_ = -1;  // the selected seed and where it was, as last seen
  glm::vec3 followedPosition_{0.0f};
};

}  // namespace seed::gui
