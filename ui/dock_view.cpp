// SPDX-License-Identifier: MIT
#include "ui/dock_view.h"

#include <algorithm>

#include <imgui_internal.h>  // BeginDragDropTargetCustom: drop zones that are not items

namespace seed::ui {
namespace {

constexpr const char* kPayload = "SEEDLINGS_PANEL";
constexpr float kEdgeBand = 40;  // px: the centre's edges that take a panel into that side's column

void dragSource(const std::string& panel) {
  // No hold-to-open: hovering a header or tab while dragging would open or select it.
  if (!ImGui::BeginDragDropSource(ImGuiDragDropFlags_SourceNoHoldToOpenOthers)) return;
  ImGui::SetDragDropPayload(kPayload, panel.data(), panel.size());
  ImGui::Text("%s", panel.c_str());
  ImGui::TextDisabled("drop above, below or onto a panel");
  ImGui::EndDragDropSource();
}

// A zone [min, max] doing `drop`; hovered with a panel, [markMin, markMax] is highlighted and
// labelled with `what`, unless the drop would change nothing.
void dropZone(const DockLayout& dock, DockFrame& frame, const std::string& id, ImVec2 min, ImVec2 max, ImVec2 markMin,
              ImVec2 markMax, const DockDrop& drop, const std::string& what) {
  if (!frame.dragging || max.x - min.x < 2 || max.y - min.y < 2) return;
  if (!ImGui::BeginDragDropTargetCustom(ImRect(min, max), ImGui::GetID(id.c_str()))) return;
  const ImGuiDragDropFlags flags = ImGuiDragDropFlags_AcceptBeforeDelivery | ImGuiDragDropFlags_AcceptNoDrawDefaultRect;
  if (const ImGuiPayload* p = ImGui::AcceptDragDropPayload(kPayload, flags)) {
    DockDrop d = drop;
    d.panel.assign(static_cast<const char*>(p->Data), size_t(p->DataSize));
    DockLayout trial = dock;
    if (applyDockDrop(trial, d)) {
      ImDrawList* dl = ImGui::GetForegroundDrawList();
      dl->AddRectFilled(markMin, markMax, IM_COL32(70, 140, 255, 90));
      dl->AddRect(markMin, markMax, IM_COL32(110, 170, 255, 255), 0, 0, 2.0f);
      const std::string text = d.panel + ": " + what;
      const ImVec2 ts = ImGui::CalcTextSize(text.c_str());
      const ImVec2 at(std::max(markMin.x + 4, 0.5f * (markMin.x + markMax.x - ts.x)), markMin.y + 2);
      dl->AddRectFilled(ImVec2(at.x - 3, at.y - 1), ImVec2(at.x + ts.x + 3, at.y + ts.y + 1),
                        IM_COL32(20, 30, 60, 230));
      dl->AddText(at, IM_COL32(255, 255, 255, 255), text.c_str());
      if (p->IsDelivery()) frame.drop = d;
    }
  }
  ImGui::EndDragDropTarget();
}

}  // namespace

bool applyDockDrop(DockLayout& dock, const DockDrop& d) {
  switch (d.kind) {
    case DockDrop::Above:
      return dockBeside(dock, d.panel, d.target, DockSide::Above);
    case DockDrop::Below:
      return dockBeside(dock, d.panel, d.target, DockSide::Below);
    case DockDrop::Tab:
      return dockAsTab(dock, d.panel, d.target);
    case DockDrop::Column:
      return dockInColumn(dock, d.panel, d.column, -1);
  }
  return false;
}

DockFrame beginDockFrame() {
  DockFrame f;
  const ImGuiPayload* p = ImGui::GetDragDropPayload();
  f.dragging = p && p->IsDataType(kPayload);
  return f;
}

void drawDockColumn(const DockLayout& dock, int column, DockFrame& frame,
                    const std::function<void(const std::string&)>& drawPanel) {
  const std::vector<DockStack>& stacks = dock.columns[column];
  const float spacing = ImGui::GetStyle().ItemSpacing.y;
  const float x0 = ImGui::GetCursorScreenPos().x, x1 = x0 + ImGui::GetContentRegionAvail().x;
  float bottom = ImGui::GetCursorScreenPos().y - spacing;
  for (const DockStack& stack : stacks) {
    const std::vector<std::string> shown = shownPanels(dock, stack);
    if (shown.empty()) continue;
    const int active = shownActive(dock, stack);
    const float top = ImGui::GetCursorScreenPos().y;
    if (shown.size() == 1) {
      ImGui::PushID(shown[0].c_str());
      const bool open = ImGui::CollapsingHeader(shown[0].c_str(), ImGuiTreeNodeFlags_DefaultOpen);
      dragSource(shown[0]);
      if (open) drawPanel(shown[0]);
      ImGui::PopID();
    } else if (ImGui::BeginTabBar(("##tabs " + shown[0]).c_str(), ImGuiTabBarFlags_FittingPolicyResizeDown)) {
      for (int i = 0; i < int(shown.size()); ++i) {
        ImGui::PushID(shown[i].c_str());
        // The model says which tab is shown (ImGui's own choice would not survive a restart).
        const bool open =
            ImGui::BeginTabItem(shown[i].c_str(), nullptr, i == active ? ImGuiTabItemFlags_SetSelected : 0);
        if (ImGui::IsItemClicked()) frame.tabClicked = shown[i];
        dragSource(shown[i]);
        if (open) {
          drawPanel(shown[i]);
          ImGui::EndTabItem();
        }
        ImGui::PopID();
      }
      ImGui::EndTabBar();
    }
    bottom = ImGui::GetCursorScreenPos().y - spacing;
    if (!frame.dragging) continue;
    // Zones: the top third (at most 28 px) above, the bottom one below, the middle as a tab of
    // the panel shown there. Adjacent stacks share the gap between them half and half.
    const float band = std::min((bottom - top) / 3, 28.0f);
    const std::string& target = shown[std::max(active, 0)];
    const std::string id = "##drop " + target;
    dropZone(dock, frame, id + " above", ImVec2(x0, top - 0.5f * spacing), ImVec2(x1, top + band), ImVec2(x0, top - 3),
             ImVec2(x1, top + 3), DockDrop{DockDrop::Above, "", target}, "above " + target);
    dropZone(dock, frame, id + " tab", ImVec2(x0, top + band), ImVec2(x1, bottom - band), ImVec2(x0, top),
             ImVec2(x1, bottom), DockDrop{DockDrop::Tab, "", target}, "a tab beside " + target);
    dropZone(dock, frame, id + " below", ImVec2(x0, bottom - band), ImVec2(x1, bottom + 0.5f * spacing),
             ImVec2(x0, bottom - 3), ImVec2(x1, bottom + 3), DockDrop{DockDrop::Below, "", target}, "below " + target);
  }
  if (!frame.dragging) return;
  // The column's empty end, down to the window's bottom edge.
  const float end = ImGui::GetWindowPos().y + ImGui::GetWindowSize().y - ImGui::GetStyle().WindowPadding.y;
  const std::string name = dockColumnName(column);
  dropZone(dock, frame, "##drop end " + name, ImVec2(x0, bottom + 0.5f * spacing), ImVec2(x1, end),
           ImVec2(x0, bottom + 0.5f * spacing), ImVec2(x1, end), DockDrop{DockDrop::Column, "", "", column},
           "the end of the " + name + " column");
}

void drawDockEdges(const DockLayout& dock, ImVec2 c0, ImVec2 c1, DockFrame& frame) {
  if (!frame.dragging) return;
  ImDrawList* dl = ImGui::GetForegroundDrawList();  // where the edges are, while a panel is dragged
  dl->AddRectFilled(c0, ImVec2(c0.x + kEdgeBand, c1.y), IM_COL32(70, 140, 255, 30));
  dl->AddRectFilled(ImVec2(c1.x - kEdgeBand, c0.y), c1, IM_COL32(70, 140, 255, 30));
  for (int c = 0; c < kDockColumns; ++c) {
    const bool left = c == 0;
    const ImVec2 a = left ? c0 : ImVec2(c1.x - kEdgeBand, c0.y), b = left ? ImVec2(c0.x + kEdgeBand, c1.y) : c1;
    const std::string name = dockColumnName(c);
    dropZone(dock, frame, "##drop edge " + name, a, b, a, b, DockDrop{DockDrop::Column, "", "", c},
             (columnShown(dock, c) ? "the end of the " : "a new ") + name + " column");
  }
}

bool endDockFrame(DockLayout& dock, const DockFrame& frame) {
  bool changed = !frame.tabClicked.empty() && setActiveTab(dock, frame.tabClicked);
  if (frame.drop) changed |= applyDockDrop(dock, *frame.drop);
  return changed;
}

}  // namespace seed::ui
