// SPDX-License-Identifier: MIT
#include "ui/matte_panel.h"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

#include "engine/io/world_frame.h"
#include "ui/widgets.h"

namespace seed::ui {

namespace {

// The plane of a cut-away: facing the viewer (no normal) or fixed in the patient.
bool editCutPlane(Seed& seed, const CutPlaneFrame& frame) {
  bool changed = false;
  int fixed = seed.cutNormalMm != glm::vec3(0.0f) ? 1 : 0;
  const char* kinds[] = {"faces the viewer", "fixed in the patient"};
  if (ImGui::Combo("plane", &fixed, kinds, 2)) {
    // Fixing starts from the plane as it is now: the image does not jump.
    seed.cutNormalMm = fixed ? frame.towardEyeMm : glm::vec3(0.0f);
    changed = true;
  }
  if (!fixed) {
    ImGui::TextDisabled("drag the yellow handle in the picker to tilt it");
    return changed;
  }
  const VolumeGeometry* g = frame.geometry;
  // Without a world frame the normal is shown and typed along the volume's axes.
  const auto toMm = [&](glm::vec3 ras) { return g ? volumeMmFromRasDirection(*g, ras) : ras; };
  glm::vec3 shown = g ? rasFromVolumeMmDirection(*g, seed.cutNormalMm) : seed.cutNormalMm;
  const float len = glm::length(shown);
  if (len > 0) shown /= len;
  if (ImGui::DragFloat3(g ? "normal (RAS)" : "normal (i, j, k)", &shown.x, 0.01f, -1.0f, 1.0f, "%.3f")) {
    if (glm::length(shown) > 1e-3f) {
      shown = glm::normalize(shown);
      seed.cutNormalMm = toMm(shown);
      changed = true;
    }
  }
  // Axial cuts along S, coronal along A, sagittal along R (patient axes when the world is known).
  const struct {
    const char* label;
    glm::vec3 ras;
  } presets[] = {{"axial", {0, 0, 1}}, {"coronal", {0, 1, 0}}, {"sagittal", {1, 0, 0}}};
  for (const auto& p : presets) {
    if (ImGui::SmallButton(p.label)) {
      seed.cutNormalMm = toMm(p.ras);
      changed = true;
    }
    ImGui::SameLine();
  }
  if (ImGui::SmallButton("to view")) {
    seed.cutNormalMm = frame.towardEyeMm;
    changed = true;
  }
  return changed;
}

}  // namespace

bool editSeed(const char* id, Seed& seed, float maxRadiusMm, const CutPlaneFrame& frame) {
  ImGui::PushID(id);
  pushLabelColumn({"cut-away", "r (mm)"});
  bool changed = ImGui::Checkbox("enabled", &seed.enabled);
  changed |= ImGui::SliderFloat("mn", &seed.mn, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderFloat("mx", &seed.mx, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderFloat("r (mm)", &seed.radiusMm, 0.0f, maxRadiusMm, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  int cut = int(seed.cut);
  const char* cuts[] = {"no cut-away", "cut away the front", "cut away the back"};
  if (ImGui::Combo("cut-away", &cut, cuts, 3)) {
    seed.cut = CutSide(cut);
    changed = true;
  }
  if (seed.cut != CutSide::None) changed |= editCutPlane(seed, frame);
  ImGui::Text("at voxel (%.1f, %.1f, %.1f)", seed.positionVoxel.x, seed.positionVoxel.y, seed.positionVoxel.z);
  ImGui::PopItemWidth();
  ImGui::PopID();
  return changed;
}

bool editSeedlingMatte(const char* id, SeedlingMatte& m, float maxRadiusMm) {
  ImGui::PushID(id);
  pushLabelColumn({"strength", "r (mm)"});
  bool changed = ImGui::Checkbox("enabled", &m.enabled);
  changed |= ImGui::SliderFloat("mn", &m.mn, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderFloat("mx", &m.mx, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  // Not limited to the cache's distance range: the range follows r (re-encoding distances only).
  changed |= ImGui::SliderFloat("r (mm)", &m.radiusMm, 0.0f, std::max(maxRadiusMm, m.radiusMm), "%.2f",
                                ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::ColorEdit3("tint", &m.tint.x, ImGuiColorEditFlags_NoInputs);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(100);
  changed |= ImGui::SliderFloat("strength", &m.tintStrength, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  ImGui::PopItemWidth();
  ImGui::PopID();
  return changed;
}

bool editMattes(std::vector<Seed>& seeds, int& selected, float maxSeedRadiusMm, SeedlingMatte* seedling,
                int seedlingIndex, float& distanceRangeMm, float cacheRangeMm, const CutPlaneFrame& frame) {
  bool changed = false;
  ImGui::Text("seeds (sphere mattes)");
  if (seeds.empty()) ImGui::TextDisabled("no seeds: click the slice in the picker to plant one");
  for (int i = 0; i < int(seeds.size()); ++i) {
    ImGui::PushID(i);
    char label[64];
    std::snprintf(label, sizeof label, "seed %d%s", i, seeds[i].enabled ? "" : " (off)");
    if (ImGui::Selectable(label, i == selected, 0, ImVec2(120, 0))) selected = i;
    ImGui::SameLine();
    if (ImGui::SmallButton("delete")) {
      seeds.erase(seeds.begin() + i);
      selected = std::min(selected, int(seeds.size()) - 1);
      changed = true;
      ImGui::PopID();
      break;
    }
    ImGui::PopID();
  }
  if (selected >= 0 && selected < int(seeds.size()))
    changed |= editSeed("seed", seeds[selected], maxSeedRadiusMm, frame);
  ImGui::Separator();
  if (seedling) {
    ImGui::Text("seedling %d matte (shown once it has grown)", seedlingIndex);
    changed |= editSeedlingMatte("seedling", *seedling, maxSeedRadiusMm);
    ImGui::SetNextItemWidth(120);
    changed |= ImGui::DragFloat("distance range (mm)", &distanceRangeMm, 0.25f, 1.0f, 1000.0f, "%.1f",
                                ImGuiSliderFlags_AlwaysClamp);
    const float held = cacheRangeMm > 0 ? cacheRangeMm : distanceRangeMm;
    ImGui::TextDisabled("cache holds %.1f mm (%.3f mm steps)", held, held / 254.0f);
    ImGui::TextDisabled("a larger r widens it: no re-cast");
  } else {
    ImGui::TextDisabled("no seedling selected");
  }
  return changed;
}

}  // namespace seed::ui
