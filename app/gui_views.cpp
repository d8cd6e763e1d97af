// SPDX-License-Identifier: MIT
// The workbench's views: the seed picker and the live image, laid out side by side or stacked
// (whichever shows a square image larger), each scaled to fill its panel; the slice strip
// (app/gui_slices.cpp) below or beside them, whichever shows its three views larger.
#include <algorithm>
#include <cmath>

#include "app/gui_app.h"
#include "engine/io/world_frame.h"
#include "engine/render/orientation_labels.h"
#include "ui/widgets.h"

namespace seed::gui {
namespace {

constexpr RenderMode kModes[] = {RenderMode::Composite, RenderMode::Mip, RenderMode::SideBySide};
const char* modeName(RenderMode m) {
  switch (m) {
    case RenderMode::Composite:
      return "composite";
    case RenderMode::Mip:
      return "mip (maximum intensity)";
    case RenderMode::SideBySide:
      return "side-by-side (composite | mip)";
  }
  return "?";
}

}  // namespace

void GuiApp::drawCenter(float w, float h) {
  if (!layout_.show[kSlicesPanel]) return drawViews(w, h);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse;
  const float f = layout_.slicesFraction;
  // Below: each slice view gets min((w - 12) / 3, f h); beside: min(f w, (h - 12) / 3).
  if (std::min((w - 12) / 3, f * h) >= std::min(f * w, (h - 12) / 3)) {
    const float viewsH = std::max(50.0f, (h - 6) * (1 - f));
    ImGui::BeginGroup();
    drawViews(w, viewsH);
    ImGui::EndGroup();
    float vh = viewsH;
    ImGui::SetCursorPosY(ImGui::GetCursorPosY() - ImGui::GetStyle().ItemSpacing.y);
    ui::splitterRow("##split-slices", w, vh, 50, h - 50);
    layout_.slicesFraction = std::clamp(1 - vh / std::max(1.0f, h - 6), 0.1f, 0.9f);
    ImGui::SetCursorPosY(ImGui::GetCursorPosY() - ImGui::GetStyle().ItemSpacing.y);
    const float slicesH = std::max(50.0f, h - viewsH - 6);
    ImGui::BeginChild("slices", ImVec2(w, slicesH), true, flags);
    drawSlices(ImVec2(w, slicesH));
    ImGui::EndChild();
    return;
  }
  const float viewsW = std::max(50.0f, (w - 6) * (1 - f));
  ImGui::BeginGroup();
  drawViews(viewsW, h);
  ImGui::EndGroup();
  float vw = viewsW;
  ui::splitter("##split-slices", h, vw, +1, 50, w - 50);
  layout_.slicesFraction = std::clamp(1 - vw / std::max(1.0f, w - 6), 0.1f, 0.9f);
  ImGui::BeginChild("slices", ImVec2(std::max(50.0f, w - 6 - viewsW), h), true, flags);
  drawSlices(ImVec2(w - 6 - viewsW, h));
  ImGui::EndChild();
}

void GuiApp::drawViews(float w, float h) {
  // Side by side gives each view min((w - 6) / 2, h); stacked gives min(w, (h - 6) / 2).
  const bool stacked = std::min(w, 0.5f * (h - 6)) > std::min(0.5f * (w - 6), h);
  const ImGuiWindowFlags flags = ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse;
  if (!stacked) {
    const float pickerW = std::max(50.0f, (w - 6) * layout_.pickerFraction);
    ImGui::BeginChild("picker", ImVec2(pickerW, h), true, flags);
    drawPicker(ImVec2(pickerW, h));
    ImGui::EndChild();
    float pw = pickerW;
    ui::splitter("##split-center", h, pw, +1, 50, w - 50);
    layout_.pickerFraction = std::clamp(pw / std::max(1.0f, w - 6), 0.1f, 0.9f);
    ImGui::BeginChild("live", ImVec2(w - 6 - pickerW, h), true, flags);
    drawLive(ImVec2(w - 6 - pickerW, h));
    ImGui::EndChild();
    return;
  }
  ImGui::BeginGroup();
  const float pickerH = std::max(50.0f, (h - 6) * layout_.pickerFraction);
  ImGui::BeginChild("picker", ImVec2(w, pickerH), true, flags);
  drawPicker(ImVec2(w, pickerH));
  ImGui::EndChild();
  float ph = pickerH;
  ImGui::SetCursorPosY(ImGui::GetCursorPosY() - ImGui::GetStyle().ItemSpacing.y);
  ui::splitterRow("##split-center-row", w, ph, 50, h - 50);
  layout_.pickerFraction = std::clamp(ph / std::max(1.0f, h - 6), 0.1f, 0.9f);
  ImGui::SetCursorPosY(ImGui::GetCursorPosY() - ImGui::GetStyle().ItemSpacing.y);
  const float liveH = std::max(50.0f, h - pickerH - 6);
  ImGui::BeginChild("live", ImVec2(w, liveH), true, flags);
  drawLive(ImVec2(w, liveH));
  ImGui::EndChild();
  ImGui::EndGroup();
}

void GuiApp::drawPicker(ImVec2 size) {
  const Volume& vol = *wb_->loaded().volume;
  bool isoChanged = false;
  ui::editPickerControls("picker controls", ImGui::GetContentRegionAvail().x, iso_, float(vol.minValue()),
                         float(vol.maxValue()), picker_.slice.depth, isoChanged);
  if (isoChanged) isoWorker_->request(iso_);
  const WorkerStatus st = wb_->status();
  uint64_t meshVersion = 0;
  const std::shared_ptr<const Mesh> mesh = isoWorker_->mesh(&meshVersion);
  PickerInput in;
  in.sampler = &wb_->sampler();
  in.renderView = st.view ? &*st.view : nullptr;
  in.seeds = &edit_.seeds;
  in.seedlingVoxels = &seedlingMarkers_;
  slices_.syncWindow(edit_.sliceWindow);  // also when the slice views are hidden
  in.window = &slices_.wl;
  in.crosshair = slices_.crosshair;
  if (selectedSeed_ >= 0 && selectedSeed_ < int(edit_.seeds.size())) in.cutSeed = selectedSeed_;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const std::optional<SlicePick> pick =
      picker_.draw("picker", ImVec2(avail.x, avail.y - 4), in, mesh.get(), meshVersion);
  if (const std::optional<glm::vec3> n = picker_.takeCutNormal(); n && in.cutSeed >= 0)
    edit_.seeds[in.cutSeed].cutNormalMm = *n;  // a fixed plane from now on, kept as the camera turns
  if (pick) {
    plantSeed(pick->voxel);
    slices_.crosshair = glm::clamp(glm::ivec3(glm::round(pick->voxel)), glm::ivec3(0), vol.dims() - 1);
  }
}

void GuiApp::drawLive(ImVec2 size) {
  const WorkerStatus st = wb_->status();
  // The render mode is the live view's, apart from the matte editor.
  int mode = 0;
  for (int i = 0; i < int(std::size(kModes)); ++i)
    if (kModes[i] == edit_.renderMode) mode = i;
  ImGui::SetNextItemWidth(std::min(220.0f, 0.45f * size.x));
  if (ImGui::BeginCombo("render mode", modeName(edit_.renderMode))) {
    for (int i = 0; i < int(std::size(kModes)); ++i)
      if (ImGui::Selectable(modeName(kModes[i]), i == mode)) edit_.renderMode = kModes[i];
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  bool nearest = liveFilter_ == LiveFilter::Nearest;
  if (ImGui::Checkbox("nearest pixels", &nearest)) liveFilter_ = nearest ? LiveFilter::Nearest : LiveFilter::Linear;
  live_.setNearest(liveFilter_ == LiveFilter::Nearest);
  ImGui::SameLine();
  ImGui::Checkbox("letters", &orientationLetters_);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("orientation letters (R/L/A/P/S/I, patient directions) at the edges");
  if (!live_.id()) {
    ImGui::Text(st.building ? "%s... %.0f%%" : "no image yet", st.task.c_str(), 100.0 * st.buildFraction);
    return;
  }
  // Fit the panel, aspect kept, centred; one text line stays below for the status.
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float textH = ImGui::GetTextLineHeightWithSpacing();
  const float aspect = float(live_.width()) / float(std::max(1, live_.height()));
  ImVec2 s(std::max(1.0f, avail.x), std::max(1.0f, avail.x) / aspect);
  if (s.y > avail.y - textH) s = ImVec2(std::max(1.0f, avail.y - textH) * aspect, std::max(1.0f, avail.y - textH));
  const ImVec2 cursor = ImGui::GetCursorPos();
  ImGui::SetCursorPos(ImVec2(cursor.x + 0.5f * (avail.x - s.x), cursor.y + 0.5f * (avail.y - textH - s.y)));
  liveMin_ = ImGui::GetCursorScreenPos();
  liveSize_ = s;
  // A named item, so tests find the image in the widget dump (ImGui::Image takes no ID).
  ImGui::InvisibleButton("live image", s);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddImage(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(live_.id())), liveMin_,
               ImVec2(liveMin_.x + s.x, liveMin_.y + s.y));
  const glm::vec3 spacing = wb_->sampler().spacingMm();
  const float scale = s.x / float(std::max(1, live_.width()));
  if (!st.view || uploadedPreviewRows_ > 0) {  // a new view's rows: the overlays wait for its cache
    ImGui::Text("%dx%d  preview: %s %.0f%%", live_.width(), live_.height(),
                st.building ? st.task.c_str() : "the cache is rebuilt when the camera stops", 100.0 * st.buildFraction);
    return;
  }
  auto screen = [&](glm::vec3 voxel) {
    const glm::vec3 q = st.view->project(voxel * spacing);
    return ImVec2(liveMin_.x + q.x * scale, liveMin_.y + q.y * scale);
  };
  for (const Seed& seed : edit_.seeds)
    dl->AddCircle(screen(seed.positionVoxel), 7.0f, IM_COL32(60, 255, 120, 255), 16, 2.0f);
  crosshairMarker(dl, screen(glm::vec3(slices_.crosshair)));  // the slice views' crosshair
  if (orientationLetters_) {
    const EdgeLabels l = orientationLabels(*st.view);
    const float pad = 4.0f, th = ImGui::GetTextLineHeight();
    const auto letter = [&](char c, ImVec2 at) {
      const char text[2] = {c, 0};
      dl->AddText(ImVec2(at.x + 1, at.y + 1), IM_COL32(0, 0, 0, 255), text);
      dl->AddText(at, IM_COL32(255, 255, 220, 255), text);
    };
    const float midX = liveMin_.x + 0.5f * s.x, midY = liveMin_.y + 0.5f * s.y - 0.5f * th;
    letter(l.left, ImVec2(liveMin_.x + pad, midY));
    letter(l.right, ImVec2(liveMin_.x + s.x - pad - ImGui::CalcTextSize("M").x, midY));
    letter(l.top, ImVec2(midX, liveMin_.y + pad));
    letter(l.bottom, ImVec2(midX, liveMin_.y + s.y - pad - th));
  }
  hover_.reset();
  if (hovered) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int x = int((m.x - liveMin_.x) / scale), y = int((m.y - liveMin_.y) / scale);
    const Workbench::Probe p = wb_->probe(*st.view, edit_.sampling, edit_.activeTf(), x, y);
    if (p.hit) {
      const glm::dvec3 ras = rasFromVoxel(wb_->loaded().volume->geometry(), glm::dvec3(p.voxel));
      const std::string in = seedlingsHolding(glm::ivec3(glm::round(p.voxel)));
      ImGui::SetTooltip(
          "pixel (%d, %d)\nvoxel (%.1f, %.1f, %.1f) (0-based index)\nRAS (%.1f, %.1f, %.1f) mm\nvalue %.4g\n"
          "depth %.1f mm\naccumulated opacity %.3f (the ray's, without mattes)\n%s",
          x, y, p.voxel.x, p.voxel.y, p.voxel.z, ras.x, ras.y, ras.z, p.value, p.depthMm, p.opacity, in.c_str());
      hover_ = HoverReadout{glm::ivec2(x, y), p.voxel, ras, p.value, p.depthMm, p.opacity, in};
    }
  }
  ImGui::Text("%dx%d shown at %.0f%%  %s", live_.width(), live_.height(), 100.0 * scale,
              st.building ? "rebuilding..." : "");
}

void GuiApp::drawModals() {
  if (askQuit_) {
    ImGui::OpenPopup("Unsaved changes");
    askQuit_ = false;
  }
  if (askOverwrite_) {
    ImGui::OpenPopup("Overwrite the recording?");
    askOverwrite_ = false;
  }
  if (ImGui::BeginPopupModal("Unsaved changes", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    std::error_code ec;
    ImGui::Text("The session has changes that are not saved to %s.", ui::displayPath(sessionPanel_.savePath).c_str());
    if (ImGui::Button("save and quit")) {
      if (save(sessionPanel_.savePath)) quit_ = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("quit without saving")) {
      quit_ = true;
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("cancel##quit")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (ImGui::BeginPopupModal("Overwrite the recording?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::Text("%s exists.", overwriteFile_.string().c_str());
    if (ImGui::Button("overwrite")) {
      startRecording(overwriteFile_);
      ImGui::CloseCurrentPopup();
    }
    ImGui::SameLine();
    if (ImGui::Button("cancel##record")) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
}

void GuiApp::drawStats(const WorkerStatus& st) {
  ui::StageTimings t;
  t.castMs = st.castMs;
  t.distanceMs = st.distanceMs;
  t.compositeMs = st.compositeMs;
  t.raysTouched = st.raysTouched;
  std::vector<double> recent(frameMs_.begin(), frameMs_.end());
  t.frameMs = recent.empty() ? 0 : recent.back();
  std::sort(recent.begin(), recent.end());
  t.frameMedianMs = recent.empty() ? 0 : recent[recent.size() / 2];
  t.frameP95Ms = recent.empty() ? 0 : recent[std::min(recent.size() - 1, size_t(0.95 * double(recent.size())))];
  ui::showCacheStats(st.stats ? &*st.stats : nullptr, t);
  uint64_t mv = 0;
  double ms = 0;
  auto mesh = isoWorker_->mesh(&mv, &ms);
  ImGui::Text("isosurface %zu triangles, %.1f ms%s", mesh ? mesh->triangleCount() : size_t(0), ms,
              isoWorker_->busy() ? " (extracting)" : "");
  // The engine's stages, then what the workbench holds itself: the picker's mesh (on the CPU; the
  // GPU holds the same again) and the GL textures and targets.
  std::vector<NamedBytes> rows = st.memory;
  if (mesh)
    rows.push_back({"isosurface", mesh->positionsMm.size() * sizeof(glm::vec3) +
                                      mesh->normals.size() * sizeof(glm::vec3) + mesh->indices.size() * 4});
  rows.push_back({"textures (GPU)",
                  uint64_t(live_.width()) * uint64_t(live_.height()) * 4 + picker_.gpuBytes() + slices_.gpuBytes()});
  ui::showMemory(rows, edit_.memoryBudgetBytes);
  shownMemory_ = std::move(rows);
}

std::string GuiApp::seedlingsHolding(glm::ivec3 voxel) const {
  const glm::ivec3 d = wb_->loaded().volume->dims();
  if (glm::any(glm::lessThan(voxel, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(voxel, d)))
    return "outside the volume";
  const uint32_t index = uint32_t((int64_t(voxel.z) * d.y + voxel.y) * d.x + voxel.x);
  const SeedlingMembers m = wb_->seedlingMembers();
  std::string out;
  for (size_t i = 0; m.voxels && i < m.voxels->size(); ++i) {
    const std::vector<uint32_t>& v = (*m.voxels)[i];
    if (std::find(v.begin(), v.end(), index) != v.end()) out += (out.empty() ? "" : ", ") + std::to_string(i);
  }
  return out.empty() ? "in no seedling" : "in seedling " + out;
}

}  // namespace seed::gui
