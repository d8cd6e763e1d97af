// SPDX-License-Identifier: MIT
#pragma once
// Where the workbench's panels sit: two columns (left and right of the centre views), each a
// top-to-bottom list of stacks; a stack of one shown panel is drawn as a collapsing header, a
// stack of several as a tab bar with one active tab. Hidden panels keep their place (the View
// menu shows them there again). ImGui 1.86 has no docking branch: this is the model behind
// app/gui_dock.cpp's drag and drop. Pure values, no ImGui; every operation keeps the invariants
// (dockProblem) and returns whether it changed anything.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace seed::ui {

inline constexpr int kDockColumns = 2;   // 0: left of the centre, 1: right of it
const char* dockColumnName(int column);  // "left", "right"

struct DockStack {
  std::vector<std::string> panels;  // tab order; never empty
  int active = 0;                   // the tab shown, an index into panels
  bool operator==(const DockStack&) const = default;
};

struct DockLayout {
  std::array<std::vector<DockStack>, kDockColumns> columns;  // each top to bottom
  std::vector<std::string> hidden;                           // panels placed but not drawn, no duplicates
  bool operator==(const DockLayout&) const = default;
};

// One stack per panel, `left` in the left column and `right` in the right one, all shown.
DockLayout makeDock(const std::vector<std::string>& left, const std::vector<std::string>& right);

// Where a panel is: column, stack within it, index within the stack.
struct DockPlace {
  int column = 0, stack = 0, index = 0;
  bool operator==(const DockPlace&) const = default;
};
std::optional<DockPlace> findPanel(const DockLayout& dock, const std::string& panel);
// Every panel in the layout, left column first, top to bottom, in tab order.
std::vector<std::string> dockPanels(const DockLayout& dock);

// Empty when the invariants hold for the panel set `panels`: each placed exactly once, nothing
// else placed, no empty stack, every active index in range, `hidden` a duplicate-free subset;
// else what is wrong (tests, and a check after loading).
std::string dockProblem(const DockLayout& dock, const std::vector<std::string>& panels);

enum class DockSide { Above, Below };
// `panel` leaves its stack and becomes a stack of its own just above or below `target`'s stack
// (out of a tab bar when target shares it). It is shown afterwards. False (nothing changed) when
// either is not placed or the panel is already there.
bool dockBeside(DockLayout& dock, const std::string& panel, const std::string& target, DockSide side);
// `panel` joins `target`'s stack as the tab after it, and is the active tab and shown.
bool dockAsTab(DockLayout& dock, const std::string& panel, const std::string& target);
// `panel` becomes a stack of its own at `stackIndex` of `column` (clamped: -1 or past the end
// appends), shown. An empty column is created this way.
bool dockInColumn(DockLayout& dock, const std::string& panel, int column, int stackIndex);
// Hides or shows a panel where it is. False for an unknown panel or no change.
bool setShown(DockLayout& dock, const std::string& panel, bool shown);
bool isShown(const DockLayout& dock, const std::string& panel);  // placed and not hidden
// Makes `panel` its stack's active tab (a click on the tab).
bool setActiveTab(DockLayout& dock, const std::string& panel);

// What the workbench draws of a stack: its shown panels in order, and which of them is the
// active tab (the stored one when shown, else the first shown).
std::vector<std::string> shownPanels(const DockLayout& dock, const DockStack& stack);
int shownActive(const DockLayout& dock, const DockStack& stack);  // index into shownPanels, -1: none
bool columnShown(const DockLayout& dock, int column);             // any shown panel: the column is drawn

// {"left": [{"panels": [...], "active": NAME}, ...], "right": [...], "hidden": [...]}.
nlohmann::json dockToJson(const DockLayout& dock);
// Reads what dockToJson wrote, repairing rather than failing: unknown names, duplicates (the
// later copy), malformed stacks or columns are dropped, a bad active tab becomes the first, and
// every panel of `defaults` not placed afterwards goes back to its place in `defaults` (the end
// of its default column, hidden when it is hidden there). Never throws.
DockLayout dockFromJson(const nlohmann::json& j, const DockLayout& defaults);

}  // namespace seed::ui
