// SPDX-License-Identifier: MIT
#include "ui/dock_layout.h"

#include <algorithm>
#include <set>

#include <nlohmann/json.hpp>

namespace seed::ui {
namespace {

bool contains(const std::vector<std::string>& v, const std::string& s) {
  return std::find(v.begin(), v.end(), s) != v.end();
}

// Takes `panel` out of its stack (the stack goes when it empties; the active tab stays on the
// same panel, or its neighbour when it was the one taken). Returns where it was.
std::optional<DockPlace> takePanel(DockLayout& dock, const std::string& panel) {
  const std::optional<DockPlace> at = findPanel(dock, panel);
  if (!at) return at;
  std::vector<DockStack>& col = dock.columns[at->column];
  DockStack& s = col[at->stack];
  s.panels.erase(s.panels.begin() + at->index);
  if (s.panels.empty()) {
    col.erase(col.begin() + at->stack);
  } else {
    if (at->index < s.active) --s.active;
    s.active = std::clamp(s.active, 0, int(s.panels.size()) - 1);
  }
  return at;
}

void show(DockLayout& dock, const std::string& panel) {
  dock.hidden.erase(std::remove(dock.hidden.begin(), dock.hidden.end(), panel), dock.hidden.end());
}

}  // namespace

const char* dockColumnName(int column) { return column == 0 ? "left" : "right"; }

DockLayout makeDock(const std::vector<std::string>& left, const std::vector<std::string>& right) {
  DockLayout d;
  for (const std::string& p : left) d.columns[0].push_back(DockStack{{p}, 0});
  for (const std::string& p : right) d.columns[1].push_back(DockStack{{p}, 0});
  return d;
}

std::optional<DockPlace> findPanel(const DockLayout& dock, const std::string& panel) {
  for (int c = 0; c < kDockColumns; ++c)
    for (int s = 0; s < int(dock.columns[c].size()); ++s) {
      const std::vector<std::string>& ps = dock.columns[c][s].panels;
      for (int i = 0; i < int(ps.size()); ++i)
        if (ps[i] == panel) return DockPlace{c, s, i};
    }
  return std::nullopt;
}

std::vector<std::string> dockPanels(const DockLayout& dock) {
  std::vector<std::string> out;
  for (const auto& col : dock.columns)
    for (const DockStack& s : col) out.insert(out.end(), s.panels.begin(), s.panels.end());
  return out;
}

std::string dockProblem(const DockLayout& dock, const std::vector<std::string>& panels) {
  std::vector<std::string> placed = dockPanels(dock), want = panels;
  for (int c = 0; c < kDockColumns; ++c)
    for (int s = 0; s < int(dock.columns[c].size()); ++s) {
      const DockStack& st = dock.columns[c][s];
      const std::string where = std::string(dockColumnName(c)) + " stack " + std::to_string(s);
      if (st.panels.empty()) return where + " is empty";
      if (st.active < 0 || st.active >= int(st.panels.size()))
        return where + " has active tab " + std::to_string(st.active) + " of " + std::to_string(st.panels.size());
    }
  std::sort(placed.begin(), placed.end());
  std::sort(want.begin(), want.end());
  if (const auto d = std::adjacent_find(placed.begin(), placed.end()); d != placed.end())
    return "'" + *d + "' is placed twice";
  if (placed != want) {
    for (const std::string& p : want)
      if (!std::binary_search(placed.begin(), placed.end(), p)) return "'" + p + "' is not placed";
    for (const std::string& p : placed)
      if (!std::binary_search(want.begin(), want.end(), p)) return "'" + p + "' is not a panel";
  }
  std::set<std::string> seen;
  for (const std::string& h : dock.hidden) {
    if (!seen.insert(h).second) return "'" + h + "' is hidden twice";
    if (!std::binary_search(want.begin(), want.end(), h)) return "hidden '" + h + "' is not a panel";
  }
  return "";
}

bool dockBeside(DockLayout& dock, const std::string& panel, const std::string& target, DockSide side) {
  if (panel == target || !findPanel(dock, panel) || !findPanel(dock, target)) return false;
  const DockLayout before = dock;
  takePanel(dock, panel);
  const DockPlace t = *findPanel(dock, target);
  std::vector<DockStack>& col = dock.columns[t.column];
  col.insert(col.begin() + t.stack + (side == DockSide::Below ? 1 : 0), DockStack{{panel}, 0});
  show(dock, panel);
  return !(dock == before);
}

bool dockAsTab(DockLayout& dock, const std::string& panel, const std::string& target) {
  if (panel == target || !findPanel(dock, panel) || !findPanel(dock, target)) return false;
  const DockLayout before = dock;
  takePanel(dock, panel);
  const DockPlace t = *findPanel(dock, target);
  DockStack& s = dock.columns[t.column][t.stack];
  s.panels.insert(s.panels.begin() + t.index + 1, panel);
  s.active = t.index + 1;
  show(dock, panel);
  return !(dock == before);
}

bool dockInColumn(DockLayout& dock, const std::string& panel, int column, int stackIndex) {
  if (column < 0 || column >= kDockColumns || !findPanel(dock, panel)) return false;
  const DockLayout before = dock;
  const DockPlace from = *takePanel(dock, panel);
  std::vector<DockStack>& col = dock.columns[column];
  // An index counted before the panel left: a stack of its own above the slot moved up by one.
  if (from.column == column && stackIndex > from.stack && int(before.columns[column][from.stack].panels.size()) == 1)
    --stackIndex;
  if (stackIndex < 0 || stackIndex > int(col.size())) stackIndex = int(col.size());
  col.insert(col.begin() + stackIndex, DockStack{{panel}, 0});
  show(dock, panel);
  return !(dock == before);
}

bool setShown(DockLayout& dock, const std::string& panel, bool shown) {
  if (!findPanel(dock, panel) || isShown(dock, panel) == shown) return false;
  if (shown)
    show(dock, panel);
  else
    dock.hidden.push_back(panel);
  return true;
}

bool isShown(const DockLayout& dock, const std::string& panel) {
  return findPanel(dock, panel) && !contains(dock.hidden, panel);
}

bool setActiveTab(DockLayout& dock, const std::string& panel) {
  const std::optional<DockPlace> at = findPanel(dock, panel);
  if (!at) return false;
  DockStack& s = dock.columns[at->column][at->stack];
  if (s.active == at->index) return false;
  s.active = at->index;
  return true;
}

std::vector<std::string> shownPanels(const DockLayout& dock, const DockStack& stack) {
  std::vector<std::string> out;
  for (const std::string& p : stack.panels)
    if (!contains(dock.hidden, p)) out.push_back(p);
  return out;
}

int shownActive(const DockLayout& dock, const DockStack& stack) {
  const std::vector<std::string> shown = shownPanels(dock, stack);
  if (shown.empty()) return -1;
  if (stack.active >= 0 && stack.active < int(stack.panels.size())) {
    const auto it = std::find(shown.begin(), shown.end(), stack.panels[stack.active]);
    if (it != shown.end()) return int(it - shown.begin());
  }
  return 0;
}

bool columnShown(const DockLayout& dock, int column) {
  for (const DockStack& s : dock.columns[column])
    if (!shownPanels(dock, s).empty()) return true;
  return false;
}

nlohmann::json dockToJson(const DockLayout& dock) {
  nlohmann::json j = nlohmann::json::object();
  for (int c = 0; c < kDockColumns; ++c) {
    nlohmann::json col = nlohmann::json::array();
    for (const DockStack& s : dock.columns[c])
      if (!s.panels.empty())
        col.push_back(
            {{"panels", s.panels}, {"active", s.panels.at(std::clamp(s.active, 0, int(s.panels.size()) - 1))}});
    j[dockColumnName(c)] = col;
  }
  j["hidden"] = dock.hidden;
  return j;
}

DockLayout dockFromJson(const nlohmann::json& j, const DockLayout& defaults) {
  const std::vector<std::string> known = dockPanels(defaults);
  DockLayout d;
  std::set<std::string> placed;
  const bool object = j.is_object();
  for (int c = 0; object && c < kDockColumns; ++c) {
    const auto col = j.find(dockColumnName(c));
    if (col == j.end() || !col->is_array()) continue;
    for (const nlohmann::json& s : *col) {
      const auto ps = s.is_object() ? s.find("panels") : s.end();
      if (ps == s.end() || !ps->is_array()) continue;
      DockStack st;
      for (const nlohmann::json& p : *ps)
        if (p.is_string() && contains(known, p.get<std::string>()) && placed.insert(p.get<std::string>()).second)
          st.panels.push_back(p.get<std::string>());
      if (st.panels.empty()) continue;
      if (const auto a = s.find("active"); a != s.end() && a->is_string()) {
        const auto it = std::find(st.panels.begin(), st.panels.end(), a->get<std::string>());
        if (it != st.panels.end()) st.active = int(it - st.panels.begin());
      }
      d.columns[c].push_back(std::move(st));
    }
  }
  const auto hidden = object ? j.find("hidden") : j.end();
  const bool hiddenRead = object && hidden != j.end() && hidden->is_array();
  if (hiddenRead)
    for (const nlohmann::json& h : *hidden)
      if (h.is_string() && placed.count(h.get<std::string>()) && !contains(d.hidden, h.get<std::string>()))
        d.hidden.push_back(h.get<std::string>());
  for (const std::string& p : known)  // what the file did not place goes back where the defaults have it
    if (!placed.count(p)) {
      d.columns[findPanel(defaults, p)->column].push_back(DockStack{{p}, 0});
      if (contains(defaults.hidden, p)) d.hidden.push_back(p);
    }
  return d;
}

}  // namespace seed::ui
