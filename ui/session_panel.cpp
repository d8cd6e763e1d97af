// SPDX-License-Identifier: MIT
#include "ui/session_panel.h"

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/camera_panel.h"

namespace seed::ui {

SessionAction editSession(const char* id, SessionPanelState& s, CameraPose& camera, bool& cameraChanged,
                          const SessionPanelView& v) {
  ImGui::PushID(id);
  SessionAction action = SessionAction::None;
  ImGui::SetNextItemWidth(-60);
  ImGui::InputTextWithHint("##open", "SESSION.json, volume or phantom", &s.openPath);
  ImGui::SameLine();
  if (ImGui::Button("open")) action = SessionAction::Open;
  ImGui::SetNextItemWidth(-60);
  ImGui::InputText("##save", &s.savePath);
  ImGui::SameLine();
  if (ImGui::Button("save")) action = SessionAction::Save;
  cameraChanged = editCamera("camera", camera);
  if (v.building) {
    ImGui::ProgressBar(v.buildFraction, ImVec2(-70, 0));
    ImGui::SameLine();
    if (ImGui::Button("cancel")) action = SessionAction::CancelBuild;
  } else {
    if (v.rebuildNeeded)
      ImGui::TextColored(ImVec4(1, 0.7f, 0.2f, 1), "settings changed: the cache is rebuilt when you stop editing");
    if (ImGui::Button("rebuild cache")) action = SessionAction::Rebuild;
  }
  if (!v.status.empty()) ImGui::TextWrapped("%s", v.status.c_str());
  ImGui::PopID();
  return action;
}

bool editFrame(const char* id, int& frame, int count) {
  ImGui::PushID(id);
  bool done = false;
  bool mip = frame < 0;
  if (ImGui::Checkbox("time MIP", &mip)) {
    frame = mip ? -1 : 0;
    done = true;
  }
  if (!mip) {
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-60);
    ImGui::SliderInt("frame", &frame, 0, count - 1, "frame %d", ImGuiSliderFlags_AlwaysClamp);
    done = done || ImGui::IsItemDeactivatedAfterEdit();
  }
  ImGui::PopID();
  return done;
}

}  // namespace seed::ui
