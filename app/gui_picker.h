// SPDX-License-Identifier: MIT
#pragma once
// The seed picker (paper section 3): a low-resolution isosurface rotated with the mouse, white
// away from the slice and red where the slice cuts it; the slice plane (orthogonal to the
// rendering's view direction) with screen-door transparency showing the data; seed and seedling
// markers. The isosurface is extracted on its own worker thread. GUI thread for everything else.
#include <atomic>
#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>

#include <imgui.h>

#include "app/gui_gl.h"
#include "engine/render/isosurface.h"
#include "engine/render/matte.h"
#include "engine/render/sampler.h"
#include "engine/render/slice.h"
#include "engine/render/window_level.h"

namespace seed::gui {

// Extracts isosurfaces off the GUI thread; the newest request wins.
class IsosurfaceWorker {
 public:
  explicit IsosurfaceWorker(std::shared_ptr<const Volume> volume);
  ~IsosurfaceWorker();
  void request(const IsosurfaceSettings& settings);
  // The latest finished mesh (may be null) and its version; extraction time in ms.
  std::shared_ptr<const Mesh> mesh(uint64_t* version = nullptr, double* ms = nullptr) const;
  bool busy() const { return busy_; }

 private:
  void run();
  std::shared_ptr<const Volume> volume_;
  mutable std::mutex m_;
  std::condition_variable cv_;
  std::optional<IsosurfaceSettings> pending_;
  std::shared_ptr<const Mesh> mesh_;
  uint64_t version_ = 0;
  double ms_ = 0;
  std::atomic<bool> busy_{false};
  bool quit_ = false;
  Progress progress_;
  std::thread thread_;
};

struct PickerInput {
  const Sampler* sampler = nullptr;
  const ViewGeometry* renderView = nullptr;  // the cache's view: fixes the slice orientation
  const std::vector<Seed>* seeds = nullptr;
  const std::vector<glm::ivec3>* seedlingVoxels = nullptr;
  const WindowLevel* window = nullptr;  // the slice's grey mapping (null: the full value range)
  std::optional<glm::ivec3> crosshair;  // the slice views' crosshair voxel, marked
  int cutSeed = -1;  // index into seeds of the selected seed with a cut-away: its plane gets a handle
};

class PickerView {
 public:
  float azimuthDeg = 30, elevationDeg = 20;  // picker rotation relative to the rendering's camera
  float zoom = 1.0f;
  SlicePlane slice;

  // Draws in the current window at the cursor, `size` pixels. Returns a pick when the user
  // clicked (pressed and released without dragging) on the slice. Wheel moves the slice.
  std::optional<SlicePick> draw(const char* id, ImVec2 size, const PickerInput& in, const Mesh* mesh,
                                uint64_t meshVersion);
  // The slice point under view-relative fractions (fx, fy) of the last drawn view, if on it.
  std::optional<SlicePick> pickAt(ImVec2 fractions, const PickerInput& in) const;
  // After the volume changed: re-upload the mesh and re-sample the slice on the next draw.
  void invalidate() {
    rendered_.reset();
    uploadedMesh_ = 0;
    sampledSlice_ = SlicePlane{-1.0f};
  }
  // GPU memory it holds: the offscreen target (RGBA8 + 24-bit depth), the slice texture and the
  // uploaded mesh.
  size_t gpuBytes() const {
    return size_t(fbo_.width()) * size_t(fbo_.height()) * 8 +
           (sliceTex_ ? size_t(kSliceTexels) * kSliceTexels * 4 : 0) + meshBytes_;
  }
  // A new cut-plane normal (volume frame, unit) for seeds[in.cutSeed], set while its handle is
  // dragged: the tip follows the mouse on a sphere about the seed. Read once.
  std::optional<glm::vec3> takeCutNormal() { return std::exchange(cutNormal_, std::nullopt); }
  ImVec2 lastMin() const { return lastMin_; }
  ImVec2 lastSize() const { return lastSize_; }

 private:
  void ensureGl();
  void render(const ViewGeometry& pv, const PickerInput& in, const Mesh* mesh, uint64_t meshVersion);

  Framebuffer fbo_;
  GLuint meshProgram_ = 0, sliceProgram_ = 0;
  GLuint meshVao_ = 0, meshVbo_ = 0, meshIbo_ = 0, sliceVao_ = 0, sliceVbo_ = 0;
  static constexpr int kSliceTexels = 256;  // the slice texture's edge
  GLuint sliceTex_ = 0;
  size_t meshBytes_ = 0;
  uint64_t uploadedMesh_ = 0;
  GLsizei meshIndices_ = 0;
  SlicePlane sampledSlice_{-1.0f};
  CameraPose sampledPose_;
  // What the offscreen image shows: drawn again only when one of these changes (under llvmpipe
  // a picker frame of ch2's 157k-triangle mesh costs several ms of the GUI thread). The markers
  // are ImGui lines over it, drawn every frame.
  struct RenderKey {
    CameraPose picker, rendering;
    SlicePlane slice;
    uint64_t meshVersion = 0;
    std::optional<WindowLevel> window;
    bool operator==(const RenderKey&) const = default;
  };
  std::optional<RenderKey> rendered_;
  std::vector<glm::vec2> sampled_;          // the slice's samples (value over the range, inside)
  std::optional<WindowLevel> shownWindow_;  // what the texture was coloured with
  ImVec2 lastMin_{0, 0}, lastSize_{0, 0};
  ImVec2 pressPos_{0, 0};
  bool pressed_ = false, dragged_ = false;
  bool normalDrag_ = false;  // the cut-plane handle is held: the drag tilts the plane, not the view
  std::optional<glm::vec3> cutNormal_;
  void drawCutPlane(ImDrawList* dl, const ViewGeometry& pv, const PickerInput& in, bool pressedNow);
};

}  // namespace seed::gui
