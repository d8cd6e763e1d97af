// SPDX-License-Identifier: MIT
#pragma once
// Session panel: open volume/session, save session, camera, rebuild-cache button with progress.
#include <string>

#include "engine/render/camera.h"

namespace seed::ui {

struct SessionPanelState {
  std::string openPath;
  std::string savePath = "session.json";
};

struct SessionPanelView {
  bool rebuildNeeded = false;  // settings changed map-independent data
  bool building = false;
  float buildFraction = 0;  // 0..1 while building
  std::string status;       // last error or message
};

enum class SessionAction { None, Open, Save, Rebuild, CancelBuild };

// Edits paths and the camera in place (cameraChanged set when it changed).
SessionAction editSession(const char* id, SessionPanelState& state, CameraPose& camera, bool& cameraChanged,
                          const SessionPanelView& view);

// A 4-D dataset's frame: a slider over 0..count-1 and a "time MIP" box (frame = -1, the
// engine's kFrameMip). True once an edit is done (the slider released, the box clicked): the
// caller then re-reads the volume, so dragging does not re-read it at every step.
bool editFrame(const char* id, int& frame, int count);

}  // namespace seed::ui
