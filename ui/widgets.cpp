// SPDX-License-Identifier: MIT
#include "ui/widgets.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <optional>

namespace seed::ui {

bool splitter(const char* id, float height, float& width, float sign, float lo, float hi) {
  ImGui::SameLine(0, 0);
  ImGui::InvisibleButton(id, ImVec2(6, height));
  const float before = width;
  if (ImGui::IsItemActive()) width = std::clamp(width + sign * ImGui::GetIO().MouseDelta.x, lo, std::max(lo, hi));
  const ImU32 col =
      ImGui::IsItemHovered() || ImGui::IsItemActive() ? IM_COL32(120, 120, 160, 255) : IM_COL32(50, 50, 60, 255);
  ImGui::GetWindowDrawList()->AddRectFilled(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), col);
  if (ImGui::IsItemHovered()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  ImGui::SameLine(0, 0);
  return width != before;
}

bool splitterRow(const char* id, float width, float& height, float lo, float hi) {
  ImGui::InvisibleButton(id, ImVec2(width, 6));
  const float before = height;
  if (ImGui::IsItemActive()) height = std::clamp(height + ImGui::GetIO().MouseDelta.y, lo, std::max(lo, hi));
  const ImU32 col =
      ImGui::IsItemHovered() || ImGui::IsItemActive() ? IM_COL32(120, 120, 160, 255) : IM_COL32(50, 50, 60, 255);
  ImGui::GetWindowDrawList()->AddRectFilled(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), col);
  if (ImGui::IsItemHovered()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeNS);
  return height != before;
}

bool chooseTransferFunction(const char* id, const std::map<std::string, TransferFunction>& tfs, std::string& active) {
  bool changed = false;
  ImGui::SetNextItemWidth(labelColumnWidth({id}));  // a combo's popup is another window: no push
  if (ImGui::BeginCombo(id, active.c_str())) {
    for (const auto& [name, tf] : tfs)
      if (ImGui::Selectable(name.c_str(), name == active) && name != active) {
        active = name;
        changed = true;
      }
    ImGui::EndCombo();
  }
  return changed;
}

bool editPickerControls(const char* id, float width, IsosurfaceSettings& iso, float valueLo, float valueHi,
                        float& sliceDepth, bool& isoChanged) {
  ImGui::PushID(id);
  const ImGuiStyle& st = ImGui::GetStyle();
  const char* labels[] = {"iso", "res", "slice depth"};
  const float share[] = {0.4f, 0.25f, 0.35f};
  float labelsW = 0;
  for (const char* l : labels) labelsW += ImGui::CalcTextSize(l).x + st.ItemInnerSpacing.x + st.ItemSpacing.x;
  const float sliders = std::max(60.0f, width - labelsW);
  ImGui::SetNextItemWidth(share[0] * sliders);
  isoChanged = ImGui::SliderFloat(labels[0], &iso.isoValue, valueLo, valueHi, "%.4g", ImGuiSliderFlags_AlwaysClamp);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(share[1] * sliders);
  isoChanged |= ImGui::SliderInt(labels[1], &iso.resolution, 16, 192, "%d", ImGuiSliderFlags_AlwaysClamp);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(share[2] * sliders);
  const bool slice = ImGui::SliderFloat(labels[2], &sliceDepth, 0.0f, 1.0f, "%.3f", ImGuiSliderFlags_AlwaysClamp);
  ImGui::PopID();
  return isoChanged || slice;
}

float labelColumnWidth(std::initializer_list<const char*> labels) {
  float w = 0;
  for (const char* l : labels) w = std::max(w, ImGui::CalcTextSize(l, nullptr, true).x);
  return -(w + ImGui::GetStyle().ItemInnerSpacing.x + 1.0f);
}

void pushLabelColumn(std::initializer_list<const char*> labels) { ImGui::PushItemWidth(labelColumnWidth(labels)); }

std::string displayPath(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec).lexically_normal();
  if (ec) return path;
  auto under = [&](const fs::path& root) -> std::optional<fs::path> {
    if (root.empty()) return std::nullopt;
    const fs::path rel = abs.lexically_relative(root.lexically_normal());
    if (rel.empty() || *rel.begin() == "..") return std::nullopt;
    return rel;
  };
  if (auto rel = under(fs::current_path(ec))) return (fs::path(".") / *rel).string();
  if (const char* home = std::getenv("HOME"); home && *home)
    if (auto rel = under(fs::path(home))) return (fs::path("~") / *rel).string();
  return abs.string();
}

}  // namespace seed::ui
