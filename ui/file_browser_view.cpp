// SPDX-License-Identifier: MIT
// The file browser's modal dialog (the model is ui/file_browser.cpp).
#include <algorithm>
#include <string>

#include <imgui.h>
#include <imgui_stdlib.h>

#include "ui/file_browser.h"

namespace seed::ui {
namespace {

bool pressed(ImGuiKey key) { return ImGui::IsKeyPressed(ImGui::GetKeyIndex(key)); }

void drawEntries(FileBrowserState& s, BrowserAction& action, float footer) {
  const ImGuiTableFlags flags = ImGuiTableFlags_Sortable | ImGuiTableFlags_ScrollY | ImGuiTableFlags_RowBg |
                                ImGuiTableFlags_BordersOuter | ImGuiTableFlags_Resizable;
  if (!ImGui::BeginTable("##entries", 3, flags, ImVec2(0, -footer))) return;
  ImGui::TableSetupScrollFreeze(0, 1);
  ImGui::TableSetupColumn("name", ImGuiTableColumnFlags_DefaultSort | ImGuiTableColumnFlags_WidthStretch);
  ImGui::TableSetupColumn("size", ImGuiTableColumnFlags_WidthFixed, 80);
  ImGui::TableSetupColumn("modified", ImGuiTableColumnFlags_WidthFixed, 130);
  ImGui::TableHeadersRow();
  if (ImGuiTableSortSpecs* sort = ImGui::TableGetSortSpecs(); sort && sort->SpecsDirty) {
    if (sort->SpecsCount > 0) {
      const ImGuiTableColumnSortSpecs& c = sort->Specs[0];
      s.sortBy = c.ColumnIndex == 1 ? SortBy::Size : c.ColumnIndex == 2 ? SortBy::Modified : SortBy::Name;
      s.ascending = c.SortDirection != ImGuiSortDirection_Descending;
      refresh(s);
    }
    sort->SpecsDirty = false;
  }
  for (int i = 0; i < int(s.entries.size()); ++i) {
    const FileEntry e = s.entries[i];  // a copy: activate() may replace the listing
    ImGui::TableNextRow();
    ImGui::TableNextColumn();
    ImGui::PushID(i);
    // The label is the name as shown (tests find rows by it); the ID is the row index.
    const std::string label = displayName(e.name) + (e.folder ? "/" : "") + "##row";
    if (e.unreadable) ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(0.6f, 0.6f, 0.6f, 1));
    bool entered = false;
    if (ImGui::Selectable(label.c_str(), s.selected == i,
                          ImGuiSelectableFlags_SpanAllColumns | ImGuiSelectableFlags_AllowDoubleClick)) {
      select(s, i);
      if (ImGui::IsMouseDoubleClicked(0)) {
        const std::filesystem::path before = s.dir;
        action = activate(s, i);
        entered = s.dir != before;
      }
    }
    if (e.unreadable) ImGui::PopStyleColor();
    ImGui::PopID();
    if (entered) break;  // a folder was entered: its rows come next frame
    ImGui::TableNextColumn();
    if (!e.folder) ImGui::TextUnformatted(sizeText(e.sizeBytes).c_str());
    ImGui::TableNextColumn();
    ImGui::TextUnformatted(modifiedText(e.modifiedS).c_str());
  }
  if (s.scrollToSelected && s.selected >= 0) {
    // Keyboard moves keep the selection in view (row height times index, minus half the view).
    const float row = ImGui::GetTextLineHeightWithSpacing() + 2 * ImGui::GetStyle().CellPadding.y - 2;
    const float y = row * float(s.selected);
    if (y < ImGui::GetScrollY() || y > ImGui::GetScrollY() + ImGui::GetWindowHeight() - 3 * row)
      ImGui::SetScrollY(y - 0.5f * ImGui::GetWindowHeight());
    s.scrollToSelected = false;
  }
  ImGui::EndTable();
}

void keys(FileBrowserState& s, BrowserAction& action) {
  if (ImGui::GetIO().WantTextInput || !ImGui::IsWindowFocused(ImGuiFocusedFlags_RootAndChildWindows)) return;
  const int n = int(s.entries.size());
  if (pressed(ImGuiKey_DownArrow) && n > 0) {
    select(s, s.selected < 0 ? 0 : std::min(n - 1, s.selected + 1));
    s.scrollToSelected = true;
  }
  if (pressed(ImGuiKey_UpArrow) && n > 0) {
    select(s, s.selected <= 0 ? 0 : s.selected - 1);
    s.scrollToSelected = true;
  }
  if ((pressed(ImGuiKey_Enter) || pressed(ImGuiKey_KeyPadEnter)) && s.selected >= 0) action = activate(s, s.selected);
  if (pressed(ImGuiKey_Backspace)) goParent(s);
  if (pressed(ImGuiKey_Escape)) action = BrowserAction::Cancelled;
}

}  // namespace

BrowserAction drawFileBrowser(const char* id, FileBrowserState& s) {
  ImGui::PushID(id);
  const std::string popup = s.title + "###file browser";
  if (s.openRequested) {
    ImGui::OpenPopup(popup.c_str());
    s.openRequested = false;
  }
  BrowserAction action = BrowserAction::None;
  const ImVec2 display = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowSize(ImVec2(std::min(760.0f, display.x - 40), std::min(520.0f, display.y - 40)),
                           ImGuiCond_Appearing);
  bool keepOpen = true;
  s.isOpen = ImGui::BeginPopupModal(popup.c_str(), &keepOpen);
  if (s.isOpen) {
    if (ImGui::Button("parent")) goParent(s);
    ImGui::SameLine();
    if (ImGui::Button("home")) goHome(s);
    ImGui::SameLine();
    if (ImGui::Button("refresh")) refresh(s);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(-1);
    // A click selects the whole field, so what is typed replaces it.
    const ImGuiInputTextFlags fieldFlags = ImGuiInputTextFlags_EnterReturnsTrue | ImGuiInputTextFlags_AutoSelectAll;
    if (ImGui::InputTextWithHint("##folder", "folder or file path, Enter", &s.pathField, fieldFlags))
      action = submitPath(s, s.pathField);
    ImGui::SetNextItemWidth(300);
    if (ImGui::BeginCombo("##filter", fileFilterName(s.filter))) {
      for (FileFilter f : s.filters)
        if (ImGui::Selectable(fileFilterName(f), f == s.filter)) {
          s.filter = f;
          refresh(s);
        }
      ImGui::EndCombo();
    }
    ImGui::SameLine();
    if (ImGui::Checkbox("hidden files", &s.showHidden)) refresh(s);
    const float line = ImGui::GetFrameHeightWithSpacing();
    const float footer = line * (s.mode == BrowserMode::Save ? 2.0f : 1.0f) + (s.error.empty() ? 0.0f : line) + 4;
    drawEntries(s, action, footer);
    if (s.mode == BrowserMode::Save) {
      ImGui::AlignTextToFramePadding();
      ImGui::TextUnformatted("file name");
      ImGui::SameLine();
      ImGui::SetNextItemWidth(-1);
      if (ImGui::InputText("##name", &s.nameField, fieldFlags)) action = submitPath(s, s.nameField);
    }
    if (!s.error.empty()) ImGui::TextColored(ImVec4(1, 0.45f, 0.35f, 1), "%s", s.error.c_str());
    if (s.mode == BrowserMode::Open) {
      // A selected file opens, a selected folder is entered (DICOM: the next button).
      if (ImGui::Button("open")) action = s.selected >= 0 ? activate(s, s.selected) : BrowserAction::None;
      ImGui::SameLine();
      if (ImGui::Button("open as DICOM series")) action = chooseFolder(s);
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("reads the selected folder (or this one, when none is selected) as a DICOM series");
      ImGui::SameLine();
      ImGui::TextDisabled(s.dicomHere ? "DICOM files here" : "");
    } else if (ImGui::Button("save")) {
      action = submitPath(s, s.nameField);
    }
    ImGui::SameLine();
    if (ImGui::Button("cancel")) action = BrowserAction::Cancelled;
    if (!s.confirmOverwrite) keys(s, action);

    if (s.confirmOverwrite && !ImGui::IsPopupOpen("Overwrite?")) ImGui::OpenPopup("Overwrite?");
    if (ImGui::BeginPopupModal("Overwrite?", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
      ImGui::Text("%s exists.", displayName(s.chosen.string()).c_str());
      if (ImGui::Button("overwrite")) {
        action = confirmOverwrite(s, true);
        ImGui::CloseCurrentPopup();
      }
      ImGui::SameLine();
      if (ImGui::Button("keep it")) {
        confirmOverwrite(s, false);
        ImGui::CloseCurrentPopup();
      }
      ImGui::EndPopup();
    }
    if (action != BrowserAction::None) ImGui::CloseCurrentPopup();
    ImGui::EndPopup();
  }
  if (!keepOpen) action = BrowserAction::Cancelled;  // the title bar's close button
  if (action != BrowserAction::None) s.isOpen = false;
  ImGui::PopID();
  return action;
}

}  // namespace seed::ui
