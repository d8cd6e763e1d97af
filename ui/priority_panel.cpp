// SPDX-License-Identifier: MIT
#include "ui/priority_panel.h"

#include <algorithm>

#include <imgui.h>

#include "engine/grow/growth_presets.h"
#include "ui/widgets.h"

namespace seed::ui {

bool editGrowthSettings(const char* id, GrowthSettings& g, float lo, float hi, bool hasVesselness,
                        const Volume* volume) {
  ImGui::PushID(id);
  pushLabelColumn({"classification", "position falloff (mm)", "max voxels (0: none)", "bridge gaps (voxels)"});
  bool changed = false;
  // Presets set weights, eligibility, the wall, bridging and leak control; the seed, material
  // range and budget stay.
  if (ImGui::Button("vessel preset")) {
    g = applyGrowthPreset(GrowthPreset::Vessel, g);
    changed = true;
  }
  ImGui::SameLine();
  bool leak = g.leakAfterVoxels > 0;
  if (ImGui::Checkbox("leak control", &leak)) {
    g.leakAfterVoxels = leak ? applyGrowthPreset(GrowthPreset::Vessel, g).leakAfterVoxels : 0;
    changed = true;
  }
  PriorityWeights& w = g.weights;
  changed |= ImGui::SliderFloat("classification", &w.classification, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderFloat("gradient", &w.gradient, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderFloat("position", &w.position, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (hasVesselness)
    changed |= ImGui::SliderFloat("vesselness", &w.vesselness, 0.0f, 1.0f, "%.2f", ImGuiSliderFlags_AlwaysClamp);
  if (w.sum() <= 0) {
    w.classification = 1;  // the engine needs a positive sum
    changed = true;
  }
  if (w.position > 0)
    changed |= ImGui::SliderFloat("position falloff (mm)", &g.positionFalloffMm, 1.0f, 200.0f, "%.0f",
                                  ImGuiSliderFlags_AlwaysClamp);
  ImGui::Separator();
  ImGui::Text("target material");
  if (volume) {
    ImGui::SameLine();
    const glm::ivec3 d = volume->dims();
    const glm::ivec3 v = g.seedVoxel;
    const bool inside = v.x >= 0 && v.y >= 0 && v.z >= 0 && v.x < d.x && v.y < d.y && v.z < d.z;
    if (!inside) ImGui::BeginDisabled();
    if (ImGui::SmallButton("from seed")) {
      g.material = materialAroundVoxel(*volume, v, g.material);
      changed = true;
    }
    if (!inside) ImGui::EndDisabled();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("the value range of the voxels around the seed (5-95%% of a 5x5x5 block, a tenth wider)");
  }
  float range[2] = {g.material.lo, g.material.hi};
  if (ImGui::DragFloat2("value range", range, (hi - lo) / 1000.0f, lo, hi, "%.4g", ImGuiSliderFlags_AlwaysClamp)) {
    g.material.lo = std::min(range[0], range[1]);
    g.material.hi = std::max(range[0], range[1]);
    changed = true;
  }
  changed |= ImGui::DragFloat("softness", &g.material.softness, (hi - lo) / 1000.0f, 0.0f, hi - lo, "%.4g",
                              ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::Checkbox("wall at half maximum", &g.material.halfMaximum);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("the range's lower edge becomes halfway between the background (median) and the material");
  changed |= ImGui::SliderFloat("eligibility", &g.eligibility, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::SliderInt("bridge gaps (voxels)", &g.gapVoxels, 0, 4, "%d", ImGuiSliderFlags_AlwaysClamp);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("cross up to this many ineligible voxels in a row (a signal dropout); 0 = off");
  if (g.gapVoxels > 0)
    changed |= ImGui::SliderInt("fill lines", &g.gapFillLines, 1, 13, "%d", ImGuiSliderFlags_AlwaysClamp);
  changed |= ImGui::Checkbox("also require value in range", &g.useValueRange);
  if (g.useValueRange) {
    g.rangeLo = g.material.lo;
    g.rangeHi = g.material.hi;
  }
  int maxVoxels = int(std::min<int64_t>(g.maxVoxels, 1 << 30));
  if (ImGui::InputInt("max voxels (0: none)", &maxVoxels, 1000, 100000)) {
    g.maxVoxels = std::max(0, maxVoxels);
    changed = true;
  }
  ImGui::PopItemWidth();
  ImGui::PopID();
  return changed;
}

}  // namespace seed::ui
