// SPDX-License-Identifier: MIT
#pragma once
// Seedling playback: grow, pause, step, scrub over recorded steps, speed, reset, record video
// (the per-seedling list is ui/seedling_list_panel.h). The panel edits controls and reports what
// was asked; the app acts on it. "step" moves one batch forward: along the recorded timeline
// while the shown step is behind its end (a Scrub), past it by growing (a Step), so it never
// drops recorded voxels.
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace seed::ui {

struct PlaybackControls {
  int voxelsPerFrame = 200;  // growth speed, >= 1
  int64_t scrubStep = 0;     // the step to show, [0, timeline steps]
  int playDirection = 0;     // replaying the recorded timeline: +1 forward, -1 back, 0 stopped
  std::string videoFile = "growth.mp4";
  bool operator==(const PlaybackControls&) const = default;
};

// What the app reports back to the panel.
struct PlaybackView {
  int64_t timelineSteps = 0;  // recorded voxels
  int64_t shownStep = 0;      // voxels applied to the image
  bool growing = false;
  bool recording = false;
  bool canGrow = false;      // a seed exists and the cache has a distance channel
  std::string status;        // e.g. "queue empty"
  std::string recordStatus;  // e.g. "recording growth.mp4: 40 frames"
  std::string videoPath;     // the absolute path "record" writes (shown under the file name)
};

enum class PlaybackAction { None, Grow, Pause, Step, Scrub, Reset, RecordStart, RecordStop };

PlaybackAction editPlayback(const char* id, PlaybackControls& controls, const PlaybackView& view);

}  // namespace seed::ui
