// SPDX-License-Identifier: MIT
#include "ui/matte_panel.h"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

#include "ui/widgets.h"

namespace seed::ui {

bool editSeed(const char* id, Seed& seed, float maxRadiusMm) {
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
                int seedlingIndex, float& distanceRangeMm, float cacheRangeMm) {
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
  if (selected >= 0 && selected < int(seeds.size())) changed |= editSeed("seed", seeds[selected], maxSeedRadiusMm);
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
