// SPDX-License-Identifier: MIT
#include "ui/seedling_list_panel.h"

#include <algorithm>
#include <cstdio>

#include <imgui.h>

namespace seed::ui {

glm::vec3 seedlingTint(int index) {
  static const glm::vec3 kPalette[] = {{1.0f, 0.85f, 0.3f}, {0.3f, 0.8f, 1.0f},  {0.5f, 1.0f, 0.4f},
                                       {1.0f, 0.45f, 0.9f}, {1.0f, 0.55f, 0.2f}, {0.7f, 0.6f, 1.0f}};
  const int n = int(sizeof kPalette / sizeof kPalette[0]);
  return kPalette[((index % n) + n) % n];
}

SeedlingListAction editSeedlingList(const char* id, std::vector<Seedling>& seedlings, int& selected,
                                    const std::vector<int64_t>& voxels, const Seedling& prototype) {
  ImGui::PushID(id);
  SeedlingListAction action;
  if (ImGui::Button("add seedling")) {
    seedlings.push_back(prototype);
    selected = int(seedlings.size()) - 1;
    action = {SeedlingListAction::Add, selected};
  }
  ImGui::SameLine();
  const bool canRemove = selected >= 0 && selected < int(seedlings.size());
  if (!canRemove) ImGui::BeginDisabled();
  if (ImGui::Button("remove") && canRemove && action.kind == SeedlingListAction::None) {
    action = {SeedlingListAction::Remove, selected};
    seedlings.erase(seedlings.begin() + selected);
  }
  if (!canRemove) ImGui::EndDisabled();
  if (seedlings.empty()) ImGui::TextDisabled("no seedlings: plant a seed, then add one");
  for (int i = 0; i < int(seedlings.size()); ++i) {
    ImGui::PushID(i);
    const glm::vec3 c = seedlings[i].matte.tint;
    ImGui::ColorButton("##tint", ImVec4(c.r, c.g, c.b, 1), ImGuiColorEditFlags_NoTooltip, ImVec2(12, 12));
    ImGui::SameLine();
    const glm::ivec3 s = seedlings[i].growth.seedVoxel;
    char label[96];
    std::snprintf(label, sizeof label, "seedling %d at (%d, %d, %d): %lld voxels###row", i, s.x, s.y, s.z,
                  static_cast<long long>(i < int(voxels.size()) ? voxels[i] : 0));
    if (ImGui::Selectable(label, i == selected) && action.kind == SeedlingListAction::None) {
      selected = i;
      action = {SeedlingListAction::Select, i};
    }
    ImGui::PopID();
  }
  selected = seedlings.empty() ? -1 : std::clamp(selected, 0, int(seedlings.size()) - 1);
  ImGui::PopID();
  return action;
}

}  // namespace seed::ui
