// SPDX-License-Identifier: MIT
#pragma once
// The ImGui side of docking (the model is ui/dock_layout.h): a column's stacks drawn as
// collapsing headers or tab bars, every title an ImGui drag source, and while a panel is dragged
// the drop zones (above, onto as a tab, below each stack; a column's empty end; the centre's
// edges) with a highlight saying what the drop would do. Drops that would change nothing are
// neither highlighted nor delivered. The zones are rectangles (BeginDragDropTargetCustom), not
// items. GUI thread only; one DockFrame per ImGui frame.
#include <functional>
#include <optional>
#include <string>

#include <imgui.h>

#include "ui/dock_layout.h"

namespace seed::ui {

struct DockDrop {
  enum Kind { Above, Below, Tab, Column } kind = Column;
  std::string panel, target;  // panel: the one dragged; target: Above, Below, Tab
  int column = 0;             // Column: to that column's end
  bool operator==(const DockDrop&) const = default;
};
// Does what the drop says; false when that changed nothing.
bool applyDockDrop(DockLayout& dock, const DockDrop& drop);

// What one frame's columns saw: begun before the first column, applied after the last.
struct DockFrame {
  bool dragging = false;         // a panel title is being dragged (else no zone is set up)
  std::optional<DockDrop> drop;  // delivered this frame
  std::string tabClicked;        // a tab clicked this frame
};
DockFrame beginDockFrame();
// Column `column` of `dock` in the current window (a child the column's width); `drawPanel`
// draws a panel's contents, under an ImGui ID of the panel's name.
void drawDockColumn(const DockLayout& dock, int column, DockFrame& frame,
                    const std::function<void(const std::string& panel)>& drawPanel);
// Zones 40 px wide at the left and right edges of [min, max] (the centre views, screen px), into
// that side's column: how a column that emptied comes back. Call in the window that holds them.
void drawDockEdges(const DockLayout& dock, ImVec2 min, ImVec2 max, DockFrame& frame);
// Applies the frame's tab click and drop; true when `dock` changed.
bool endDockFrame(DockLayout& dock, const DockFrame& frame);

}  // namespace seed::ui
