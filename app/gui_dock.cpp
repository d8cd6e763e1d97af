// SPDX-License-Identifier: MIT
// The panels' columns and their docking (the model is ui/dock_layout.h): each panel's title (a
// collapsing header, or a tab) is a drag source; while one is dragged, the drop zones are above,
// onto (as a tab) and below every stack, a column's empty end, and the centre's left and right
// edges (which bring back a column that had emptied). The zone under the mouse is highlighted
// with what the drop would do; drops that would change nothing are not offered. Also the View
// menu and the layout file (<config>/layout.json), saved whenever the layout changes.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <imgui_internal.h>  // BeginDragDropTargetCustom: drop zones that are not items
#include <nlohmann/json.hpp>

#include "app/gui_app.h"
#include "engine/base/atomic_file.h"
#include "engine/base/check.h"
#include "ui/widgets.h"

namespace seed::gui {
namespace {

const char* kPanelNames[kPanelCount] = {"Session",           "Transfer function", "Matte",      "Priority",
                                        "Seedling playback", "Cache statistics",  "Slice views"};
constexpr Panel kColumnPanels = kSlicesPanel;  // panels before it dock; the slice views stay in the centre
constexpr const char* kPayload = "SEEDLINGS_PANEL";
constexpr float kEdgeBand = 40;  // px: the centre's edges that take a panel into that side's column

float number(const nlohmann::json& j, const char* key, float fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<float>() : fallback;
}

bool moved(float a, float b, float tolerance) { return std::abs(a - b) > tolerance; }

}  // namespace

const char* panelName(Panel p) { return p >= 0 && p < kPanelCount ? kPanelNames[p] : "?"; }

Panel panelNamed(const std::string& name) {
  for (int p = 0; p < kPanelCount; ++p)
    if (name == kPanelNames[p]) return Panel(p);
  return kPanelCount;
}

ui::DockLayout defaultDock() {
  return ui::makeDock({kPanelNames[kSessionPanel], kPanelNames[kTfPanel], kPanelNames[kMattePanel]},
                      {kPanelNames[kPriorityPanel], kPanelNames[kPlaybackPanel], kPanelNames[kStatsPanel]});
}

Layout loadLayout(const std::filesystem::path& file) {
  Layout l;
  std::ifstream in(file);
  if (!in) return l;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object()) return l;
    l.leftWidth = std::clamp(number(j, "leftWidth", l.leftWidth), 200.0f, 4000.0f);
    l.rightWidth = std::clamp(number(j, "rightWidth", l.rightWidth), 200.0f, 4000.0f);
    l.pickerFraction = std::clamp(number(j, "pickerFraction", l.pickerFraction), 0.1f, 0.9f);
    l.slicesFraction = std::clamp(number(j, "slicesFraction", l.slicesFraction), 0.1f, 0.9f);
    const auto show = j.find("show");
    if (show != j.end() && show->is_object())
      for (int p = 0; p < kPanelCount; ++p)
        if (const auto s = show->find(kPanelNames[p]); s != show->end() && s->is_boolean()) l.show[p] = s->get<bool>();
    if (const auto dock = j.find("dock"); dock != j.end()) {
      l.dock = ui::dockFromJson(*dock, defaultDock());
    } else {  // a file from before docking: the default places, hidden as "show" says
      for (int p = 0; p < kColumnPanels; ++p) ui::setShown(l.dock, kPanelNames[p], l.show[p]);
    }
    for (int p = 0; p < kColumnPanels; ++p) l.show[p] = ui::isShown(l.dock, kPanelNames[p]);
  } catch (const std::exception&) {
    return Layout{};
  }
  return l;
}

void saveLayout(const Layout& l, const std::filesystem::path& file) {
  nlohmann::json j = {{"leftWidth", l.leftWidth}, {"rightWidth", l.rightWidth}, {"pickerFraction", l.pickerFraction}};
  j["slicesFraction"] = l.slicesFraction;
  for (int p = 0; p < kPanelCount; ++p) j["show"][kPanelNames[p]] = l.show[p];  // still read by older builds
  j["dock"] = ui::dockToJson(l.dock);
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  // The layout is a preference, not user data: a failed save is not worth a message.
  [[maybe_unused]] const Status saved = writeFileAtomic(file, j.dump(2) + "\n");
}

bool layoutChanged(const Layout& a, const Layout& b) {
  // The fractions are recomputed from pixel sizes each frame: changes below a pixel are noise.
  return !(a.dock == b.dock) || a.show != b.show || moved(a.leftWidth, b.leftWidth, 0.5f) ||
         moved(a.rightWidth, b.rightWidth, 0.5f) || moved(a.pickerFraction, b.pickerFraction, 1e-3f) ||
         moved(a.slicesFraction, b.slicesFraction, 1e-3f);
}

void GuiApp::setLayoutFile(const std::filesystem::path& file) {
  layoutFile_ = file;
  savedLayout_ = layout_;
}

void GuiApp::saveLayoutIfChanged() {
  if (layoutFile_.empty() || ImGui::IsAnyItemActive() || !layoutChanged(layout_, savedLayout_)) return;
  saveLayout(layout_, layoutFile_);
  savedLayout_ = layout_;
}

void GuiApp::drawViewMenu() {
  if (!ImGui::BeginMenu("View")) return;
  for (int p = 0; p < kPanelCount; ++p) {
    if (p >= kColumnPanels) {
      ImGui::MenuItem(kPanelNames[p], nullptr, &layout_.show[p]);
      continue;
    }
    bool shown = ui::isShown(layout_.dock, kPanelNames[p]);
    if (ImGui::MenuItem(kPanelNames[p], nullptr, &shown)) ui::setShown(layout_.dock, kPanelNames[p], shown);
  }
  ImGui::Separator();
  if (ImGui::MenuItem("Reset layout")) layout_ = Layout{};
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("every panel back in its place, shown; the default column widths");
  ImGui::EndMenu();
}

void GuiApp::dragSource(const std::string& panel) {
  // No hold-to-open: hovering a header or tab while dragging would open or select it.
  if (!ImGui::BeginDragDropSource(ImGuiDragDropFlags_SourceNoHoldToOpenOthers)) return;
  ImGui::SetDragDropPayload(kPayload, panel.data(), panel.size());
  ImGui::Text("%s", panel.c_str());
  ImGui::TextDisabled("drop above, below or onto a panel");
  ImGui::EndDragDropSource();
}

void GuiApp::dropZone(const std::string& id, ImVec2 min, ImVec2 max, ImVec2 markMin, ImVec2 markMax,
                      const DockDrop& drop, const std::string& what) {
  if (!panelDragged_ || max.x - min.x < 2 || max.y - min.y < 2) return;
  if (!ImGui::BeginDragDropTargetCustom(ImRect(min, max), ImGui::GetID(id.c_str()))) return;
  const ImGuiDragDropFlags flags = ImGuiDragDropFlags_AcceptBeforeDelivery | ImGuiDragDropFlags_AcceptNoDrawDefaultRect;
  if (const ImGuiPayload* p = ImGui::AcceptDragDropPayload(kPayload, flags)) {
    DockDrop d = drop;
    d.panel.assign(static_cast<const char*>(p->Data), size_t(p->DataSize));
    ui::DockLayout trial = layout_.dock;
    if (applyDrop(trial, d)) {  // a drop that would change nothing is not shown as one
      ImDrawList* dl = ImGui::GetForegroundDrawList();
      dl->AddRectFilled(markMin, markMax, IM_COL32(70, 140, 255, 90));
      dl->AddRect(markMin, markMax, IM_COL32(110, 170, 255, 255), 0, 0, 2.0f);
      const std::string text = d.panel + ": " + what;
      const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
      const ImVec2 at(std::max(markMin.x + 4, 0.5f * (markMin.x + markMax.x - ts.x)), markMin.y + 2);
      dl->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + ts.x + 3, at.y + ts.y + 1),
                        IM_COL32(20, 30, 60, 230));
      dl->AddText(at, IM_COL32(255, 255, 255, 255), text.c_str());
      if (p->IsDelivery()) dockDrop_ = d;
    }
  }
  ImGui::EndDragDropTarget();
}

bool GuiApp::applyDrop(ui::DockLayout& dock, const DockDrop& d) {
  switch (d.kind) {
    case DockDrop::Above:
      return ui::dockBeside(dock, d.panel, d.target, ui::DockSide::Above);
    case DockDrop::Below:
      return ui::dockBeside(dock, d.panel, d.target, ui::DockSide::Below);
    case DockDrop::Tab:
      return ui::dockAsTab(dock, d.panel, d.target);
    case DockDrop::Column:
      return ui::dockInColumn(dock, d.panel, d.column, -1);
  }
  return false;
}

void GuiApp::drawColumn(int column) {
  const std::vector<ui::DockStack>& stacks = layout_.dock.columns[column];
  const float spacing = ImGui::GetStyle().ItemSpacing.y;
  const float x0 = ImGui::GetCursorScreenPos().x, x1 = x0 + ImGui::GetContentRegionAvail().x;
  float bottom = ImGui::GetCursorScreenPos().y - spacing;
  for (size_t s = 0; s < stacks.size(); ++s) {
    const std::vector<std::string> shown = ui::shownPanels(layout_.dock, stacks[s]);
    if (shown.empty()) continue;
    const int active = ui::shownActive(layout_.dock, stacks[s]);
    const float top = ImGui::GetCursorScreenPos().y;
    if (shown.size() == 1) {
      ImGui::PushID(shown[0].c_str());
      const bool open = ImGui::CollapsingHeader(shown[0].c_str(), ImGuiTreeNodeFlags_DefaultOpen);
      dragSource(shown[0]);
      if (open) drawPanel(panelNamed(shown[0]));
      ImGui::PopID();
    } else if (ImGui::BeginTabBar(("##tabs " + shown[0]).c_str(), ImGuiTabBarFlags_FittingPolicyResizeDown)) {
      for (int i = 0; i < int(shown.size()); ++i) {
        ImGui::PushID(shown[i].c_str());
        // The model says which tab is shown (ImGui's own choice would not survive a restart).
        const bool open =
            ImGui::BeginTabItem(shown[i].c_str(), nullptr, i == active ? ImGuiTabItemFlags_SetSelected : 0);
        if (ImGui::IsItemClicked()) tabClicked_ = shown[i];
        dragSource(shown[i]);
        if (open) {
          drawPanel(panelNamed(shown[i]));
          ImGui::EndTabItem();
        }
        ImGui::PopID();
      }
      ImGui::EndTabBar();
    }
    bottom = ImGui::GetCursorScreenPos().y - spacing;
    if (!panelDragged_) continue;
    // Zones: the top third (at most 28 px) above, the bottom one below, the middle as a tab of
    // the panel shown there. Adjacent stacks share the gap between them half and half.
    const float band = std::min((bottom - top) / 3, 28.0f);
    const std::string& target = shown[std::max(active, 0)];
    const std::string id = "##drop " + target;
    dropZone(id + " above", ImVec2(x0, top - 0.5f * spacing), ImVec2(x1, top + band), ImVec2(x0, top - 3),
             ImVec2(x1, top + 3), DockDrop{DockDrop::Above, "", target}, "above " + target);
    dropZone(id + " tab", ImVec2(x0, top + band), ImVec2(x1, bottom - band), ImVec2(x0, top), ImVec2(x1, bottom),
             DockDrop{DockDrop::Tab, "", target}, "a tab beside " + target);
    dropZone(id + " below", ImVec2(x0, bottom - band), ImVec2(x1, bottom + 0.5f * spacing), ImVec2(x0, bottom - 3),
             ImVec2(x1, bottom + 3), DockDrop{DockDrop::Below, "", target}, "below " + target);
  }
  if (!panelDragged_) return;
  // The column's empty end, down to the window's bottom edge.
  const float end = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y - ImGui::GetStyle().WindowPadding.y;
  const std::string name = ui::dockColumnName(column);
  dropZone("##drop end " + name, ImVec2(x0, bottom + 0.5f * spacing), ImVec2(x1, end),
           ImVec2(x0, bottom + 0.5f * spacing), ImVec2(x1, end), DockDrop{DockDrop::Column, "", "", column},
           "the end of the " + name + " column");
}

void GuiApp::drawDocked(float width, float h) {
  tabClicked_.clear();
  dockDrop_.reset();
  const ImGuiPayload* payload = ImGui::GetDragDropPayload();
  panelDragged_ = payload && payload->IsDataType(kPayload);  // else no zone is set up (no IDs made)
  const bool anyLeft = ui::columnShown(layout_.dock, 0), anyRight = ui::columnShown(layout_.dock, 1);
  if (anyLeft) {
    ImGui::BeginChild("left", ImVec2(layout_.leftWidth, h), true);
    drawColumn(0);
    ImGui::EndChild();
    ui::splitter("##split-left", h, layout_.leftWidth, +1, 200, width * 0.5f);
  }
  const float rightW = anyRight ? layout_.rightWidth + 6 : 0;
  const float centerW = std::max(100.0f, ImGui::GetContentRegionAvail().x - rightW);
  const ImVec2 c0 = ImGui::GetCursorScreenPos();
  drawCenter(centerW, h);
  if (anyRight) {
    ui::splitter("##split-right", h, layout_.rightWidth, -1, 200, width * 0.5f);
    ImGui::BeginChild("right", ImVec2(0, h), true);
    drawColumn(1);
    ImGui::EndChild();
  }
  // The centre's edges: into that side's column (its end), which brings back an emptied column.
  const ImVec2 c1(c0.x + centerW, c0.y + h);
  if (panelDragged_) {
    ImDrawList* dl = ImGui::GetForegroundDrawList();  // where the edges are, while a panel is dragged
    dl->AddRectFilled(c0, ImVec2(c0.x + kEdgeBand, c1.y), IM_COL32(70, 140, 255, 30));
    dl->AddRectFilled(ImVec2(c1.x - kEdgeBand, c0.y), c1, IM_COL32(70, 140, 255, 30));
  }
  for (int c = 0; panelDragged_ && c < ui::kDockColumns; ++c) {
    const bool left = c == 0;
    const ImVec2 a = left ? c0 : ImVec2(c1.x - kEdgeBand, c0.y), b = left ? ImVec2(c0.x + kEdgeBand, c1.y) : c1;
    const std::string name = ui::dockColumnName(c);
    dropZone("##drop edge " + name, a, b, a, b, DockDrop{DockDrop::Column, "", "", c},
             (ui::columnShown(layout_.dock, c) ? "the end of the " : "a new ") + name + " column");
  }
  if (!tabClicked_.empty()) ui::setActiveTab(layout_.dock, tabClicked_);
  if (dockDrop_) {
    applyDrop(layout_.dock, *dockDrop_);
    // Every panel still placed once: a drop is never a user error, so this is a bug check.
    SEED_CHECK_EQ(ui::dockProblem(layout_.dock, ui::dockPanels(defaultDock())), std::string());
  }
  for (int p = 0; p < kColumnPanels; ++p) layout_.show[p] = ui::isShown(layout_.dock, kPanelNames[p]);
}

}  // namespace seed::gui
