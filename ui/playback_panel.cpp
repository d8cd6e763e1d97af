// SPDX-License-Identifier: MIT
#include "ui/playback_panel.h"

#include <algorithm>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/widgets.h"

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
  if (ImGui::Button("step")) {
    if (v.shownStep < v.timelineSteps) {
      c.scrubStep = std::min<int64_t>(v.shownStep + c.voxelsPerFrame, v.timelineSteps);
      action = PlaybackAction::Scrub;
    } else {
      action = PlaybackAction::Step;
    }
  }
  ImGui::SameLine();
  if (ImGui::Button("reset")) action = PlaybackAction::Reset;
  if (!v.canGrow) ImGui::EndDisabled();
  pushLabelColumn({"voxels/frame", "timeline"});
  ImGui::SliderInt("voxels/frame", &c.voxelsPerFrame, 1, 5000, "%d",
                   ImGuiSliderFlags_Logarithmic | ImGuiSliderFlags_AlwaysClamp);
  c.voxelsPerFrame = std::max(1, c.voxelsPerFrame);
  int step = int(std::min<int64_t>(v.growing ? v.shownStep : c.scrubStep, 1 << 30));
  const int steps = int(std::min<int64_t>(v.timelineSteps, 1 << 30));
  if (ImGui::SliderInt("timeline##scrub", &step, 0, std::max(1, steps), "%d", ImGuiSliderFlags_AlwaysClamp)) {
    c.scrubStep = std::clamp<int64_t>(step, 0, v.timelineSteps);
    action = PlaybackAction::Scrub;
  }
  ImGui::PopItemWidth();
  // Replay forward or backward through the recorded timeline at voxels/frame, paced by what is
  // shown (scrubs coalesce in the app, so a slow frame does not queue up steps).
  const bool canPlay = !v.growing && v.timelineSteps > 0;
  if (!canPlay) ImGui::BeginDisabled();
  if (ImGui::Button("<< back")) c.playDirection = -1;
  ImGui::SameLine();
  if (ImGui::Button("stop")) c.playDirection = 0;
  ImGui::SameLine();
  if (ImGui::Button("play >>")) c.playDirection = +1;
  if (!canPlay) ImGui::EndDisabled();
  if (!canPlay) c.playDirection = 0;
  if (c.playDirection != 0 && action == PlaybackAction::None) {
    const int64_t next =
        std::clamp<int64_t>(v.shownStep + int64_t(c.playDirection) * c.voxelsPerFrame, 0, v.timelineSteps);
    if (next == v.shownStep) {
      c.playDirection = 0;  // reached an end
    } else {
      c.scrubStep = next;
      action = PlaybackAction::Scrub;
    }
  }
  if (!v.growing && action != PlaybackAction::Scrub) c.scrubStep = v.shownStep;
  ImGui::TextWrapped("shown %lld / %lld voxels  %s", static_cast<long long>(v.shownStep),
                     static_cast<long long>(v.timelineSteps), v.status.c_str());
  const char* recordLabel = v.recording ? "stop recording" : "record";
  ImGui::SetNextItemWidth(
      -(ImGui::CalcTextSize(recordLabel).x + 2 * ImGui::GetStyle().FramePadding.x + ImGui::GetStyle().ItemSpacing.x));
  ImGui::InputText("##video", &c.videoFile);
  ImGui::SameLine();
  if (ImGui::Button(recordLabel)) action = v.recording ? PlaybackAction::RecordStop : PlaybackAction::RecordStart;
  if (!v.videoPath.empty()) {
    ImGui::TextWrapped("writes %s", displayPath(v.videoPath).c_str());
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", v.videoPath.c_str());
  }
  if (!v.recordStatus.empty()) ImGui::TextWrapped("%s", v.recordStatus.c_str());
  ImGui::PopID();
  return action;
}

}  // namespace seed::ui
