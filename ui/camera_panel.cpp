// SPDX-License-Identifier: MIT
#include "ui/camera_panel.h"

#include <algorithm>

#include <imgui.h>

#include "ui/widgets.h"

namespace seed::ui {

bool editCamera(const char* id, CameraPose& pose) {
  ImGui::PushID(id);
  pushLabelColumn({"image size", "elevation"});
  bool changed =
      ImGui::SliderFloat("azimuth", &pose.azimuthDeg, -180.0f, 180.0f, "%.1f deg", ImGuiSliderFlags_AlwaysClamp);
  changed |=
      ImGui::SliderFloat("elevation", &pose.elevationDeg, -90.0f, 90.0f, "%.1f deg", ImGuiSliderFlags_AlwaysClamp);
  // Slicer's named views: the eye on that side of the patient (engine/render/camera.h).
  static const char* const kViews[] = {"anterior", "posterior", "left", "right", "superior", "inferior"};
  static const char* const kShort[] = {"A", "P", "L", "R", "S", "I"};
  for (int i = 0; i < 6; ++i) {
    if (i > 0) ImGui::SameLine();
    if (ImGui::SmallButton(kShort[i])) {
      const NamedView v = *namedView(kViews[i]);
      pose.azimuthDeg = v.azimuthDeg;
      pose.elevationDeg = v.elevationDeg;
      changed = true;
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s view", kViews[i]);
  }
  ImGui::SameLine();
  ImGui::TextUnformatted("view");
  changed |= ImGui::SliderFloat("zoom", &pose.zoom, 0.25f, 8.0f, "%.2f",
                                ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  int size[2] = {pose.width, pose.height};
  if (ImGui::InputInt2("image size", size)) {
    pose.width = std::clamp(size[0], 1, 4096);
    pose.height = std::clamp(size[1], 1, 4096);
    changed = true;
  }
  bool persp = pose.projection == Projection::Perspective;
  if (ImGui::Checkbox("perspective", &persp)) {
    pose.projection = persp ? Projection::Perspective : Projection::Orthographic;
    changed = true;
  }
  if (persp) changed |= ImGui::SliderFloat("fov", &pose.fovDeg, 5.0f, 120.0f, "%.0f deg", ImGuiSliderFlags_AlwaysClamp);
  ImGui::PopItemWidth();
  ImGui::PopID();
  return changed;
}

}  // namespace seed::ui
