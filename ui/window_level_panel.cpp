// SPDX-License-Identifier: MIT
#include "ui/window_level_panel.h"

#include <algorithm>

#include <imgui.h>

namespace seed::ui {

bool editWindowLevel(const char* id, WindowLevel& wl, const std::vector<NamedWindow>& presets, double valueRange,
                     float width) {
  ImGui::PushID(id);
  const WindowLevel before = wl;
  const ImGuiStyle& st = ImGui::GetStyle();
  const char* labels[] = {"W/L", "window", "level"};
  const auto labelW = [&](const char* l) {
    return ImGui::CalcTextSize(l).x + st.ItemInnerSpacing.x + st.ItemSpacing.x;
  };
  // One row when there is room for 120 px fields, else the combo above the two fields.
  const bool oneRow = width - labelW(labels[0]) - labelW(labels[1]) - labelW(labels[2]) >= 3 * 120.0f;
  const float comboW = oneRow ? (width - labelW(labels[0]) - labelW(labels[1]) - labelW(labels[2])) / 3
                              : std::max(60.0f, width - labelW(labels[0]));
  const float fieldW = oneRow ? comboW : std::max(40.0f, 0.5f * (width - labelW(labels[1]) - labelW(labels[2])));
  // The preview names the preset the value equals, else "custom".
  const char* shown = "custom";
  for (const NamedWindow& p : presets)
    if (p.wl == wl) shown = p.name.c_str();
  ImGui::SetNextItemWidth(comboW);
  if (ImGui::BeginCombo(labels[0], shown)) {
    for (const NamedWindow& p : presets)
      if (ImGui::Selectable(p.name.c_str(), p.wl == wl)) wl = p.wl;
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("window/level presets; right-drag on a slice: horizontal = window, vertical = level");
  const double speed = std::max(valueRange, 1e-6) / kDragPixelsPerRange;
  const double minWindow = valueRange > 0 ? kMinWindowFraction * valueRange : 1e-6, maxWindow = 1e30;
  if (oneRow) ImGui::SameLine();
  ImGui::SetNextItemWidth(fieldW);
  ImGui::DragScalar(labels[1], ImGuiDataType_Double, &wl.window, float(speed), &minWindow, &maxWindow, "%.4g",
                    ImGuiSliderFlags_AlwaysClamp);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(fieldW);
  ImGui::DragScalar(labels[2], ImGuiDataType_Double, &wl.level, float(speed), nullptr, nullptr, "%.4g");
  wl.window = std::max(wl.window, minWindow);  // a typed value too
  ImGui::PopID();
  return !(wl == before);
}

}  // namespace seed::ui
