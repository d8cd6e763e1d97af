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
      ImGui::SliderFloat("elevation", &pose.elevationDeg, -89.0f, 89.0f, "%.1f deg", ImGuiSliderFlags_AlwaysClamp);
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
