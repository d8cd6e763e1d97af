// SPDX-License-Identifier: MIT
// The panels' columns around the centre views, docked (ui/dock_layout.h, ui/dock_view.h): the
// View menu and the layout file (<config>/layout.json), saved whenever the layout changes.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include <nlohmann/json.hpp>

#include "app/gui_app.h"
#include "engine/base/atomic_file.h"
#include "engine/base/check.h"
#include "ui/dock_view.h"
#include "ui/widgets.h"

namespace seed::gui {
namespace {

const char* kPanelNames[kPanelCount] = {"Session",           "Transfer function", "Matte",      "Priority",
                                        "Seedling playback", "Cache statistics",  "Slice views"};
constexpr Panel kColumnPanels = kSlicesPanel;  // panels before it dock; the slice views stay in the centre

float number(const nlohmann::json& j, const char* key, float fallback) {
  const auto it = j.find(key);
  return it != j.end() && it->is_number() ? it->get<float>() : fallback;
}

bool moved(float a, float b, float tolerance) { return std::abs(a - b) > tolerance; }

}  // namespace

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

void GuiApp::drawDocked(float width, float h) {
  ui::DockFrame frame = ui::beginDockFrame();
  const auto panel = [this](const std::string& name) { drawPanel(panelNamed(name)); };
  const bool anyLeft = ui::columnShown(layout_.dock, 0), anyRight = ui::columnShown(layout_.dock, 1);
  if (anyLeft) {
    ImGui::BeginChild("left", ImVec2(layout_.leftWidth, h), true);
    ui::drawDockColumn(layout_.dock, 0, frame, panel);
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
    ui::drawDockColumn(layout_.dock, 1, frame, panel);
    ImGui::EndChild();
  }
  ui::drawDockEdges(layout_.dock, c0, ImVec2(c0.x + centerW, c0.y + h), frame);
  // A drop is never a user error: every panel still placed once is a bug check.
  if (ui::endDockFrame(layout_.dock, frame))
    SEED_CHECK_EQ(ui::dockProblem(layout_.dock, ui::dockPanels(defaultDock())), std::string());
  for (int p = 0; p < kColumnPanels; ++p) layout_.show[p] = ui::isShown(layout_.dock, kPanelNames[p]);
}

}  // namespace seed::gui
