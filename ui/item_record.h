// SPDX-License-Identifier: MIT
#pragma once
// A per-frame record of every ImGui item (ID, label, window, rectangle), for what ImGui 1.86
// lacks: a duplicate-ID check (two items with one ID share hover and active state, so a click on
// one drives the other: issue 10's abort in ButtonBehavior) and a widget dump that GUI tests use
// to find controls. ImGui::ItemAdd, ImGuiWindow::GetID and ImGui::PushID(const char*) are hooked
// with the linker's --wrap
// (seedlings_ui links with it), so every widget of imgui_widgets.cpp is seen without a call per
// widget. The record is process-wide (the wrapped functions are free functions) and belongs to
// one ImGui context; GUI thread only. Off until started: then it costs one branch per item.
#include <string>
#include <vector>

namespace seed::ui {

struct ItemRecord {
  unsigned id = 0;
  std::string label;                     // as passed to the widget ("timeline##scrub"); empty when it took none
  std::string window;                    // the window's name ("Seedlings/right_8A3F2C10" for a child)
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // screen pixels, clipped to the window
  bool visible = false;                  // not clipped away (ItemAdd's answer)
  bool cutRight = false;                 // reaches past its window's right edge: a cut label or frame
};

enum class OnDuplicate { Abort, Collect };

// Starts recording on the current ImGui context (after CreateContext, before its first
// NewFrame). Abort: a duplicate ID prints both labels and aborts (debug builds, tests of the
// app); Collect: duplicates are kept for duplicateItems().
void startItemRecord(OnDuplicate onDuplicate);
void stopItemRecord();  // before DestroyContext
bool itemRecordRunning();

// Items of the last finished frame (after EndFrame/Render), in submission order.
const std::vector<ItemRecord>& lastFrameItems();
// Duplicates seen since the last call (Collect mode), "window: 'label a' and 'label b' (0x...)".
std::vector<std::string> takeDuplicateItems();

// The last frame's items and open windows as one JSON object (for GUI test drivers):
// {"frame":F,"active":ID of the active item (0: none),"items":[{"id","label","window","rect":[x0,y0,x1,y1]}...],
//  "windows":[{"name","rect","popup"}...]}; only visible items, rectangles in screen pixels.
std::string lastFrameJson(long frame);

}  // namespace seed::ui
