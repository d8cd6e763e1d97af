// SPDX-License-Identifier: MIT
#include "ui/playback_panel.h"

#include <algorithm>

#include <imgui.h>
#include <imgui_stdlib.h>

namespace seed::ui {

PlaybackAction editPlayback(const char* id, PlaybackControls& c, const PlaybackView& v) {
  ImGui::PushID(id);
  PlaybackAction action = PlaybackAction::None;
  if (!v.canGrow) ImGui::BeginDisabled();
  if (v.growing) {
    if (ImGui::Button("pause")) action = PlaybackAction::Pause;
  } else if (ImGui::Button("grow")) {
    action = PlaybackAction::Grow;
  }
  ImGui::SameLine();
  if (ImGui::Button("step")) action = PlaybackAction::Step;
  ImGui::SameLine();
  if (ImGui::Button("reset")) action = PlaybackAction::Reset;
  if (!v.canGrow) ImGui::EndDisabled();
  ImGui::SliderInt("voxels/frame", &c.voxelsPerFrame, 1, 5000, "%d", ImGuiSliderFlags_Logarithmic);
  c.voxelsPerFrame = std::max(1, c.voxelsPerFrame);
  int step = int(std::min<int64_t>(v.growing ? v.shownStep : c.scrubStep, 1 << 30));
  const int steps = int(std::min<int64_t>(v.timelineSteps, 1 << 30));
  if (ImGui::SliderInt("step", &step, 0, std::max(1, steps))) {
    c.scrubStep = std::clamp<int64_t>(step, 0, v.timelineSteps);
    action = PlaybackAction::Scrub;
  }
  if (!v.growing && action != PlaybackAction::Scrub) c.scrubStep = v.shownStep;
  ImGui::Text("shown %lld / %lld voxels  %s", static_cast<long long>(v.shownStep),
              static_cast<long long>(v.timelineSteps), v.status.c_str());
  ImGui::SetNextItemWidth(160);
  ImGui::InputText("##video", &c.videoFile);
  ImGui::SameLine();
  if (v.recording) {
    if (ImGui::Button("stop recording")) action = PlaybackAction::RecordStop;
  } else if (ImGui::Button("record")) {
    action = PlaybackAction::RecordStart;
  }
  if (!v.recordStatus.empty()) ImGui::TextWrapped("%s", v.recordStatus.c_str());
  ImGui::PopID();
  return action;
}

}  // namespace seed::ui
