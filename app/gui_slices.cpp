// SPDX-License-Identifier: MIT
// The slice views (app/gui_slices.h) and the workbench's use of them: the strip they fill, seed
// placement from a click, the crosshair following the selected seed.
#include "app/gui_slices.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "app/gui_app.h"
#include "engine/io/world_frame.h"
#include "ui/window_level_panel.h"

namespace seed::gui {
namespace {

constexpr ImU32 kCrosshair = IM_COL32(90, 170, 255, 220);
constexpr ImU32 kSeed = IM_COL32(60, 255, 120, 255);

void letter(ImDrawList* dl, char c, ImVec2 at) {
  const char text[2] = {c, 0};
  dl->AddText(ImVec2(at.x + 1, at.y + 1), IM_COL32(0, 0, 0, 255), text);
  dl->AddText(at, IM_COL32(255, 255, 220, 255), text);
}

std::string voxelText(glm::ivec3 v) {
  return "voxel (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

}  // namespace

void crosshairMarker(ImDrawList* dl, ImVec2 at) {
  for (const float sign : {-1.0f, 1.0f}) {  // four arms with a gap, so the voxel stays visible
    dl->AddLine(ImVec2(at.x + sign * 3, at.y), ImVec2(at.x + sign * 10, at.y), kCrosshair, 2.0f);
    dl->AddLine(ImVec2(at.x, at.y + sign * 3), ImVec2(at.x, at.y + sign * 10), kCrosshair, 2.0f);
  }
}

void SliceViews::reset(const Volume& volume) {
  const glm::ivec3 dims = volume.dims();
  for (const SliceAxis a : kSliceAxes) {
    View& v = views_[int(a)];
    v.frame = sliceFrame(volume.geometry(), a);
    v.key = Key{};
  }
  if (dims != dims_) crosshair = dims / 2;  // another frame of the same grid keeps the crosshair
  crosshair = glm::clamp(crosshair, glm::ivec3(0), dims - 1);
  volume_ = &volume;
  dims_ = dims;
  wl = automatic_ = lastSynced_ = autoWindow(volume.histogram());
  followedSeed_ = -1;
  for (View& v : views_) v.zoom = 1.0f, v.centre = glm::vec2(0.5f);
}

void SliceViews::syncWindow(std::optional<WindowLevel>& session) {
  const WindowLevel sessionSide = session.value_or(automatic_);
  if (sessionSide != lastSynced_)
    wl = sessionSide;
  else if (wl != lastSynced_)
    session = wl;
  lastSynced_ = wl;
}

void SliceViews::update(View& v, const SliceViewInput& in) {
  Key k;
  k.volume = in.volume;
  k.slice = crosshair[v.frame.normalAxis];
  k.wl = wl;
  if (showSeedlings && in.seedlings && in.members.voxels) {
    k.membersVersion = in.members.version;
    for (const Seedling& s : *in.seedlings)
      k.tints.insert(k.tints.end(), {s.matte.tint.r, s.matte.tint.g, s.matte.tint.b});
  }
  if (k == v.key && v.texture.id()) return;
  std::vector<SliceOverlay> overlays;
  if (!k.tints.empty())
    for (size_t i = 0; i < in.members.voxels->size() && i < in.seedlings->size(); ++i)
      overlays.push_back({&(*in.members.voxels)[i], (*in.seedlings)[i].matte.tint, kOverlayStrength});
  const std::vector<uint8_t> rgba = renderSlice(*in.volume, v.frame, k.slice, wl, overlays);
  v.texture.setNearest(true);  // a pixel is a voxel: keep them square
  v.texture.uploadRgba8(v.frame.width, v.frame.height, rgba.data());
  v.key = std::move(k);
}

std::optional<SliceClick> SliceViews::drawView(SliceAxis axis, ImVec2 cell, const SliceViewInput& in) {
  View& v = views_[int(axis)];
  const SliceFrame& f = v.frame;
  const Volume& vol = *in.volume;
  ImGui::BeginGroup();
  ImGui::PushID(int(axis));
  const int n = f.normalAxis;
  ImGui::Text("%s  %c %d of 0..%d", sliceAxisName(axis), "ijk"[n], crosshair[n], f.slices - 1);
  if (v.zoom > 1.0f) {
    ImGui::SameLine();
    ImGui::TextDisabled("x%.2g", v.zoom);
    ImGui::SameLine();
    if (ImGui::SmallButton("fit")) v.zoom = 1.0f, v.centre = glm::vec2(0.5f);
  }
  // Fit the cell, aspect in mm kept, centred across.
  const float captionH = ImGui::GetTextLineHeightWithSpacing();
  const ImVec2 avail(std::max(8.0f, cell.x), std::max(8.0f, cell.y - captionH));
  const float aspect = float(f.width * f.pixelWidthMm / (f.height * f.pixelHeightMm));
  ImVec2 s(avail.x, avail.x / aspect);
  if (s.y > avail.y) s = ImVec2(avail.y * aspect, avail.y);
  s = ImVec2(std::max(4.0f, std::floor(s.x)), std::max(4.0f, std::floor(s.y)));
  ImGui::SetCursorPosX(ImGui::GetCursorPosX() + 0.5f * (avail.x - s.x));
  v.min = ImGui::GetCursorScreenPos();
  v.size = s;
  const std::string label = std::string(sliceAxisName(axis)) + " view";
  ImGui::InvisibleButton(
      label.c_str(), s,
      ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight | ImGuiButtonFlags_MouseButtonMiddle);
  const bool hovered = ImGui::IsItemHovered(), active = ImGui::IsItemActive();
  ImGuiIO& io = ImGui::GetIO();
  // Screen <-> texture coordinates through the zoom: the view shows [uvMin, uvMin + 1/zoom].
  const auto fractionAt = [&](ImVec2 m) { return glm::vec2((m.x - v.min.x) / s.x, (m.y - v.min.y) / s.y); };
  const auto uvAt = [&](ImVec2 m) { return v.uvMin() + fractionAt(m) / v.zoom; };
  const auto pixelUnder = [&](ImVec2 m) {
    const glm::vec2 uv = uvAt(m);
    return glm::clamp(glm::ivec2(int(std::floor(uv.x * float(f.width))), int(std::floor(uv.y * float(f.height)))),
                      glm::ivec2(0), glm::ivec2(f.width - 1, f.height - 1));
  };
  const auto keepCovered = [&] {
    v.zoom = std::clamp(v.zoom, 1.0f, kMaxZoom);
    v.centre = glm::clamp(v.centre, glm::vec2(0.5f / v.zoom), glm::vec2(1.0f - 0.5f / v.zoom));
  };
  std::optional<SliceClick> click;
  if (ImGui::IsItemActivated())
    dragButton_ = io.MouseDown[ImGuiMouseButton_Left]     ? ImGuiMouseButton_Left
                  : io.MouseDown[ImGuiMouseButton_Middle] ? ImGuiMouseButton_Middle
                                                          : ImGuiMouseButton_Right;
  const bool moved = io.MouseDelta.x != 0 || io.MouseDelta.y != 0;
  if (active && dragButton_ == ImGuiMouseButton_Left)
    crosshair = voxelAtPixel(f, crosshair[n], pixelUnder(io.MousePos));
  if (active && dragButton_ == ImGuiMouseButton_Right && moved)
    wl = dragWindowLevel(wl, io.MouseDelta.x, io.MouseDelta.y, vol.maxValue() - vol.minValue());
  if (active && dragButton_ == ImGuiMouseButton_Middle && moved) {  // the image follows the mouse
    v.centre -= glm::vec2(io.MouseDelta.x / s.x, io.MouseDelta.y / s.y) / v.zoom;
    keepCovered();
  }
  if (ImGui::IsItemDeactivated() && dragButton_ == ImGuiMouseButton_Left) click = SliceClick{crosshair, io.KeyShift};
  if (hovered && io.MouseWheel != 0 && io.KeyCtrl) {  // zoom about the point under the mouse
    const glm::vec2 fixed = uvAt(io.MousePos);
    v.zoom = std::clamp(v.zoom * std::pow(1.25f, io.MouseWheel), 1.0f, kMaxZoom);
    v.centre = fixed + (0.5f - fractionAt(io.MousePos)) / v.zoom;  // `fixed` stays under the mouse
    keepCovered();
  } else if (hovered && io.MouseWheel != 0) {
    crosshair[n] = std::clamp(crosshair[n] + f.normalSign * int(std::lround(io.MouseWheel)), 0, f.slices - 1);
  }

  update(v, in);
  const int slice = crosshair[n];
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const ImVec2 max(v.min.x + s.x, v.min.y + s.y);
  const glm::vec2 uv0 = v.uvMin(), uv1 = uv0 + 1.0f / v.zoom;
  dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(v.texture.id())), v.min, max, ImVec2(uv0.x, uv0.y),
               ImVec2(uv1.x, uv1.y));
  dl->PushClipRect(v.min, max, true);
  const auto screen = [&](glm::vec2 p) {  // slice image pixel -> screen
    const glm::vec2 uv = p / glm::vec2(float(f.width), float(f.height));
    return ImVec2(v.min.x + (uv.x - uv0.x) * v.zoom * s.x, v.min.y + (uv.y - uv0.y) * v.zoom * s.y);
  };
  const ImVec2 c = screen(pixelOfVoxel(f, glm::vec3(crosshair)));
  dl->AddLine(ImVec2(v.min.x, c.y), ImVec2(max.x, c.y), kCrosshair);
  dl->AddLine(ImVec2(c.x, v.min.y), ImVec2(c.x, max.y), kCrosshair);
  if (in.seeds)
    for (size_t i = 0; i < in.seeds->size(); ++i) {
      const std::optional<SeedSection> cut = seedOnSlice(f, vol.geometry(), (*in.seeds)[i], slice);
      if (!cut) continue;
      const bool selected = int(i) == in.selectedSeed;
      const ImVec2 at = screen(cut->centerPixel);
      const ImVec2 r(cut->radiusPixels.x / float(f.width) * s.x * v.zoom,
                     cut->radiusPixels.y / float(f.height) * s.y * v.zoom);
      ImVec2 ring[48];
      for (int k = 0; k < 48; ++k) {
        const float t = float(k) * 6.2831853f / 48.0f;
        ring[k] = ImVec2(at.x + r.x * std::cos(t), at.y + r.y * std::sin(t));
      }
      dl->AddPolyline(ring, 48, kSeed, ImDrawFlags_Closed, selected ? 2.0f : 1.0f);
      dl->AddCircleFilled(at, selected ? 3.0f : 2.0f, kSeed);
    }
  const float pad = 3.0f, th = ImGui::GetTextLineHeight(), cw = ImGui::CalcTextSize("M").x;
  letter(dl, f.labels.left, ImVec2(v.min.x + pad, v.min.y + 0.5f * (s.y - th)));
  letter(dl, f.labels.right, ImVec2(max.x - pad - cw, v.min.y + 0.5f * (s.y - th)));
  letter(dl, f.labels.top, ImVec2(v.min.x + 0.5f * (s.x - cw), v.min.y + pad));
  letter(dl, f.labels.bottom, ImVec2(v.min.x + 0.5f * (s.x - cw), max.y - pad - th));
  dl->PopClipRect();
  if (hovered && !active) {
    const glm::ivec3 voxel = voxelAtPixel(f, slice, pixelUnder(io.MousePos));
    const glm::dvec3 ras = rasFromVoxel(vol.geometry(), glm::dvec3(voxel));
    ImGui::SetTooltip(
        "%s (0-based index)\nRAS (%.1f, %.1f, %.1f) mm\nvalue %.5g\n"
        "left: crosshair and seed (shift: a new seed)\nwheel: slice, right-drag: window/level\n"
        "ctrl+wheel: zoom, middle-drag: pan",
        voxelText(voxel).c_str(), ras.x, ras.y, ras.z, vol.at(voxel.x, voxel.y, voxel.z));
  }
  ImGui::PopID();
  ImGui::EndGroup();
  return click;
}

std::optional<SliceClick> SliceViews::draw(ImVec2 size, const SliceViewInput& in) {
  if (!in.volume) return std::nullopt;
  const Volume& vol = *in.volume;
  if (volume_ != in.volume) reset(vol);
  // Selecting another seed, or moving it elsewhere (undo, the matte panel), brings the crosshair to it.
  if (in.seeds && in.selectedSeed >= 0 && in.selectedSeed < int(in.seeds->size())) {
    const glm::vec3 p = (*in.seeds)[size_t(in.selectedSeed)].positionVoxel;
    if (in.selectedSeed != followedSeed_ || p != followedPosition_)
      crosshair = glm::clamp(glm::ivec3(glm::round(p)), glm::ivec3(0), vol.dims() - 1);
    followedPosition_ = p;
  }
  followedSeed_ = in.selectedSeed;
  const float w = std::min(size.x, ImGui::GetContentRegionAvail().x);
  ui::editWindowLevel("slices wl", wl, windowPresets(vol.histogram()), vol.maxValue() - vol.minValue(),
                      std::max(100.0f, w - ImGui::CalcTextSize("seedlings").x - 40.0f));
  ImGui::SameLine();
  ImGui::Checkbox("seedlings", &showSeedlings);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("seedling voxels tinted in their colours on the slices");
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float gap = ImGui::GetStyle().ItemSpacing.x;
  const bool row = avail.x >= avail.y;
  const ImVec2 cell = row ? ImVec2((avail.x - 2 * gap) / 3, avail.y) : ImVec2(avail.x, (avail.y - 2 * gap) / 3);
  std::optional<SliceClick> click;
  for (const SliceAxis a : kSliceAxes) {
    if (a != kSliceAxes[0] && row) ImGui::SameLine();
    ImGui::BeginChild(sliceAxisName(a), cell, false, ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
    if (std::optional<SliceClick> c = drawView(a, ImGui::GetContentRegionAvail(), in)) click = c;
    ImGui::EndChild();
  }
  return click;
}

void GuiApp::drawSlices(ImVec2 size) {
  const SliceViewInput in{wb_->loaded().volume.get(), &edit_.seeds, selectedSeed_, &edit_.seedlings,
                          wb_->seedlingMembers()};
  slices_.syncWindow(edit_.sliceWindow);
  const std::optional<SliceClick> click = slices_.draw(size, in);
  slices_.syncWindow(edit_.sliceWindow);  // a drag or preset of this frame reaches the session (and undo)
  if (click) placeSeed(click->voxel, click->newSeed);
}

void GuiApp::placeSeed(glm::ivec3 voxel, bool newSeed) {
  if (newSeed || selectedSeed_ < 0 || selectedSeed_ >= int(edit_.seeds.size())) return plantSeed(glm::vec3(voxel));
  edit_.seeds[size_t(selectedSeed_)].positionVoxel = glm::vec3(voxel);
  const std::string seed = "seed " + std::to_string(selectedSeed_) + " moved to " + voxelText(voxel);
  // As plantSeed: the seed is the selected seedling's seed.
  if (Seedling* sl = selectedSeedling()) {
    sl->growth.seedVoxel = voxel;
    status_ = seed + ": seedling " + std::to_string(selectedSeedling_) + " grows from it (press grow)";
  } else {
    status_ = seed + ": add seedling to grow from it";
  }
}

}  // namespace seed::gui
