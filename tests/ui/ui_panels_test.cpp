// SPDX-License-Identifier: MIT
// Panels in a headless ImGui frame loop (no backend): mouse input is written to ImGuiIO and the
// tests assert how the engine value structs change.
#include <cstdlib>
#include <filesystem>
#include <functional>

#include <gtest/gtest.h>
#include <imgui.h>

#include "tests/ui/headless.h"
#include "ui/camera_panel.h"
#include "ui/matte_panel.h"
#include "ui/playback_panel.h"
#include "ui/priority_panel.h"
#include "ui/seedling_list_panel.h"
#include "ui/stats_panel.h"
#include "ui/transfer_function_panel.h"
#include "ui/widgets.h"

namespace seed::ui {
namespace {

TransferFunction ramp() {
  TransferFunction tf;
  tf.opacity = {{0.0f, 0.0f}, {50.0f, 0.2f}, {100.0f, 0.8f}};
  tf.color = {{0.0f, glm::vec3(1.0f)}, {100.0f, glm::vec3(1.0f, 0.0f, 0.0f)}};
  return tf;
}

Histogram hist() {
  Histogram h;
  h.minValue = 0;
  h.maxValue = 100;
  h.counts.assign(64, 10);
  return h;
}

TEST(DisplayPath, RelativeInTheWorkingFolderTildeUnderHomeElseAbsolute) {
  namespace fs = std::filesystem;
  const fs::path cwd = fs::current_path();
  EXPECT_EQ(displayPath("growth.mp4"), "./growth.mp4");
  EXPECT_EQ(displayPath((cwd / "out" / ".." / "g.mp4").string()), "./g.mp4");  // normalised
  const char* home = std::getenv("HOME");
  const std::string saved = home ? home : "";
  setenv("HOME", "/nonexistent-home-for-test", 1);
  EXPECT_EQ(displayPath("/nonexistent-home-for-test/v/g.mp4"), "~/v/g.mp4");
  EXPECT_EQ(displayPath("/nonexistent-home-for-testX/g.mp4"),
            "/nonexistent-home-for-testX/g.mp4");  // not a prefix match
  EXPECT_EQ(displayPath("/"), "/");
  if (home) setenv("HOME", saved.c_str(), 1);
}

TEST(MemoryTable, CacheRowsFoldIntoOneWhereTheFirstWasAndEverythingSums) {
  const std::vector<NamedBytes> rows = {{"volume", 100},       {"sampler", 400},          {"cache value", 10},
                                        {"cache normal", 20},  {"growth, seedling 0", 7}, {"cache runs and rays", 5},
                                        {"textures (GPU)", 64}};
  const MemoryTable t = memoryTable(rows);
  EXPECT_EQ(t.total, 606u);
  ASSERT_EQ(t.rows.size(), 5u);
  EXPECT_EQ(t.cacheAt, 2);
  EXPECT_EQ(t.rows[2], (NamedBytes{"sample cache", 35}));
  EXPECT_EQ(t.rows[3], (NamedBytes{"growth, seedling 0", 7}));
  ASSERT_EQ(t.cache.size(), 3u);
  EXPECT_EQ(t.cache[2], (NamedBytes{"runs and rays", 5}));
  EXPECT_EQ(memoryTable({{"volume", 1}}).cacheAt, -1);
}

TEST_F(Headless, MemoryPanelShowsTheCacheAsATreeNode) {
  const std::vector<NamedBytes> rows = {{"volume", 1 << 20}, {"cache value", 1 << 10}};
  frame([&] {
    showMemory(rows, 1 << 30);
    return true;
  });
  bool node = false;
  for (const auto& it : lastFrameItems())
    node = node || it.label.find("sample cache") != std::string::npos || it.label == "memory-cache";
  EXPECT_TRUE(node);
}

TEST_F(Headless, DraggingATfPointChangesItsOpacity) {
  TransferFunction tf = ramp();
  const Histogram h = hist();
  TfEditorState st;
  auto draw = [&] { return editTransferFunction("tf", tf, h, st); };
  mouse(ImVec2(-100, -100), false);
  EXPECT_FALSE(frame(draw));
  EXPECT_FALSE(frame(draw));
  const ImVec2 p = tfCanvasPos(st, 50.0f, 0.2f);
  const float canvasH = st.canvasMax.y - st.canvasMin.y;
  ASSERT_GT(canvasH, 50.0f);
  mouse(p, false);
  frame(draw);
  mouse(p, true);  // press on the point: selects it
  frame(draw);
  EXPECT_EQ(st.selected, 1);
  // Drag up by 30% of the canvas: opacity 0.2 -> 0.5, value unchanged.
  mouse(ImVec2(p.x, p.y - 0.3f * canvasH), true);
  EXPECT_TRUE(frame(draw));
  mouse(ImVec2(p.x, p.y - 0.3f * canvasH), false);
  frame(draw);
  ASSERT_EQ(tf.opacity.size(), 3u);
  EXPECT_NEAR(tf.opacity[1].opacity, 0.5f, 0.02f);
  EXPECT_NEAR(tf.opacity[1].value, 50.0f, 1.0f);
  EXPECT_EQ(tf.opacity[0], (OpacityPoint{0.0f, 0.0f}));
  EXPECT_EQ(tf.opacity[2], (OpacityPoint{100.0f, 0.8f}));
}

TEST_F(Headless, DragStopsAtTheNeighboursSoPointsStaySorted) {
  TransferFunction tf = ramp();
  const Histogram h = hist();
  TfEditorState st;
  auto draw = [&] { return editTransferFunction("tf", tf, h, st); };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 p = tfCanvasPos(st, 50.0f, 0.2f);
  mouse(p, false);
  frame(draw);
  mouse(p, true);
  frame(draw);
  mouse(tfCanvasPos(st, 95.0f, 0.2f), true);  // past nothing: fine
  frame(draw);
  mouse(ImVec2(st.canvasMax.x + 200, p.y), true);  // beyond the right neighbour
  frame(draw);
  mouse(ImVec2(st.canvasMax.x + 200, p.y), false);
  frame(draw);
  ASSERT_EQ(tf.opacity.size(), 3u);
  EXPECT_LE(tf.opacity[1].value, tf.opacity[2].value);
  EXPECT_NEAR(tf.opacity[1].value, 100.0f, 1e-3f);
}

TEST_F(Headless, ClickingEmptyCanvasAddsASortedPoint) {
  TransferFunction tf = ramp();
  const Histogram h = hist();
  TfEditorState st;
  auto draw = [&] { return editTransferFunction("tf", tf, h, st); };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 p = tfCanvasPos(st, 75.0f, 0.9f);
  mouse(p, false);
  frame(draw);
  mouse(p, true);
  EXPECT_TRUE(frame(draw));
  mouse(p, false);
  frame(draw);
  ASSERT_EQ(tf.opacity.size(), 4u);
  EXPECT_EQ(st.selected, 2);
  EXPECT_NEAR(tf.opacity[2].value, 75.0f, 1.0f);
  EXPECT_NEAR(tf.opacity[2].opacity, 0.9f, 0.02f);
  for (size_t i = 1; i < tf.opacity.size(); ++i) EXPECT_LE(tf.opacity[i - 1].value, tf.opacity[i].value);
}

TEST_F(Headless, RightClickDeletesAPoint) {
  TransferFunction tf = ramp();
  const Histogram h = hist();
  TfEditorState st;
  auto draw = [&] { return editTransferFunction("tf", tf, h, st); };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 p = tfCanvasPos(st, 100.0f, 0.8f);
  mouse(ImVec2(p.x - 2, p.y), false);
  frame(draw);
  mouse(ImVec2(p.x - 2, p.y), false, true);
  EXPECT_TRUE(frame(draw));
  mouse(ImVec2(p.x - 2, p.y), false, false);
  frame(draw);
  ASSERT_EQ(tf.opacity.size(), 2u);
  EXPECT_EQ(tf.opacity[1], (OpacityPoint{50.0f, 0.2f}));
}

TEST_F(Headless, LogOpacityAxisGivesFineControlNearZero) {
  TfEditorState st;
  st.canvasMin = ImVec2(0, 0);
  st.canvasMax = ImVec2(100, 100);
  st.valueLo = 0;
  st.valueHi = 1;
  st.logOpacity = true;
  // Half the height is opacity 10^-2 on a 4-decade axis; linear would be 0.5.
  float v, a;
  tfCanvasValue(st, ImVec2(50, 50), v, a);
  EXPECT_NEAR(a, 1e-2f, 1e-4f);
  EXPECT_NEAR(tfCanvasPos(st, 0.5f, 1e-3f).y, 75.0f, 1e-3f);
  st.logOpacity = false;
  tfCanvasValue(st, ImVec2(50, 50), v, a);
  EXPECT_NEAR(a, 0.5f, 1e-6f);
}

TEST_F(Headless, PresetReplacesTheTransferFunction) {
  TransferFunction tf = ramp();
  TransferFunction expected;
  ASSERT_TRUE(presetTransferFunction("ct-bone", 0.0f, 100.0f, expected));
  // Open the combo by clicking it, then click the entry of "ct-bone".
  const std::vector<std::string> names = presetNames();
  const int index = int(std::find(names.begin(), names.end(), "ct-bone") - names.begin());
  ASSERT_LT(index, int(names.size()));
  ImVec2 comboPos;
  auto draw = [&] {
    comboPos = ImGui::GetCursorScreenPos();
    return chooseTfPreset("presets", tf, 0.0f, 100.0f);
  };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 click(comboPos.x + 20, comboPos.y + 8);
  mouse(click, false);
  frame(draw);
  mouse(click, true);
  frame(draw);
  mouse(click, false);
  frame(draw);
  frame(draw);  // the popup lays out
  const float itemH = ImGui::GetTextLineHeightWithSpacing();
  const float popupTop = comboPos.y + ImGui::GetFrameHeight();
  const ImVec2 item(comboPos.x + 20, popupTop + ImGui::GetStyle().WindowPadding.y + (float(index) + 0.5f) * itemH);
  mouse(item, false);
  frame(draw);
  mouse(item, true);
  frame(draw);
  mouse(item, false);
  bool changed = frame(draw);
  changed |= frame(draw);
  EXPECT_TRUE(changed);
  EXPECT_EQ(tf, expected);
}

// Issue 12: a seedling radius over the cache's distance range is kept (the range follows it),
// never cut down in silence; the range is a field of its own.
TEST_F(Headless, SeedlingRadiusIsNotCutToTheCacheRange) {
  std::vector<Seed> seeds(1);
  seeds[0].radiusMm = 5.0f;
  int selected = 0;
  SeedlingMatte sm;
  sm.radiusMm = 30.0f;  // over the session's 12 mm range
  float range = 12.0f;
  mouse(ImVec2(-100, -100), false);
  EXPECT_FALSE(frame([&] { return editMattes(seeds, selected, 40.0f, &sm, 0, range, 30.0f); }));
  EXPECT_FLOAT_EQ(sm.radiusMm, 30.0f);
  EXPECT_FLOAT_EQ(range, 12.0f);
  EXPECT_FLOAT_EQ(seeds[0].radiusMm, 5.0f);
  item("distance range (mm)");  // the range field is there to edit
}

TEST_F(Headless, PlaybackButtonsReportActions) {
  PlaybackControls c;
  PlaybackView v;
  v.canGrow = true;
  ImVec2 start;
  auto draw = [&] {
    start = ImGui::GetCursorScreenPos();
    return editPlayback("pb", c, v) == PlaybackAction::Grow;
  };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 grow(start.x + 10, start.y + 8);
  mouse(grow, false);
  frame(draw);
  mouse(grow, true);
  frame(draw);
  mouse(grow, false);
  EXPECT_TRUE(frame(draw));  // a button fires on release
  v.canGrow = false;         // disabled: no action
  mouse(grow, true);
  frame(draw);
  mouse(grow, false);
  EXPECT_FALSE(frame(draw));
}

TEST_F(Headless, PlaybackReplaysForwardAndBackwardAtTheChosenRate) {
  PlaybackControls c;
  c.voxelsPerFrame = 300;
  PlaybackView v;
  v.canGrow = true;
  v.timelineSteps = 1000;
  v.shownStep = 100;
  PlaybackAction action = PlaybackAction::None;
  auto draw = [&] {
    action = editPlayback("pb", c, v);
    return true;
  };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  EXPECT_EQ(action, PlaybackAction::None);  // stopped: nothing happens by itself
  c.playDirection = +1;                     // what "play >>" sets
  std::vector<int64_t> shown;
  for (int i = 0; i < 6; ++i) {
    frame(draw);
    if (action == PlaybackAction::Scrub) v.shownStep = c.scrubStep;  // the app shows it
    shown.push_back(v.shownStep);
  }
  EXPECT_EQ(shown, (std::vector<int64_t>{400, 700, 1000, 1000, 1000, 1000}));
  EXPECT_EQ(c.playDirection, 0);  // stopped at the end
  c.playDirection = -1;
  frame(draw);
  EXPECT_EQ(action, PlaybackAction::Scrub);
  EXPECT_EQ(c.scrubStep, 700);
  v.growing = true;  // growing takes over: replay stops
  frame(draw);
  EXPECT_EQ(c.playDirection, 0);
}

// Clicks at `pos` over three frames (hover, press, release: ImGui buttons fire on release) and
// returns the action reported by the release frame.
template <typename Draw>
auto clickAt(Draw draw, ImVec2 pos, const std::function<void(ImVec2, bool)>& mouse) {
  mouse(pos, false);
  draw();
  mouse(pos, true);
  draw();
  mouse(pos, false);
  return draw();
}

class SeedlingList : public Headless {
 protected:
  std::vector<Seedling> seedlings;
  int selected = -1;
  std::vector<int64_t> voxels;
  Seedling proto;
  ImVec2 start;
  SeedlingListAction last;
  SeedlingListAction draw() {
    frame([&] {
      start = ImGui::GetCursorScreenPos();
      last = editSeedlingList("list", seedlings, selected, voxels, proto);
      return last.kind != SeedlingListAction::None;
    });
    return last;
  }
  SeedlingListAction click(ImVec2 pos) {
    return clickAt([&] { return draw(); }, pos, [&](ImVec2 p, bool l) { mouse(p, l); });
  }
  ImVec2 addButton() const { return ImVec2(start.x + 10, start.y + 8); }
  ImVec2 removeButton() const {
    const ImGuiStyle& st = ImGui::GetStyle();
    return ImVec2(start.x + ImGui::CalcTextSize("add seedling").x + 2 * st.FramePadding.x + st.ItemSpacing.x + 10,
                  start.y + 8);
  }
  ImVec2 row(int i) const {
    return ImVec2(start.x + 120, start.y + ImGui::GetFrameHeightWithSpacing() +
                                     (float(i) + 0.5f) * ImGui::GetTextLineHeightWithSpacing());
  }
};

TEST_F(SeedlingList, AddAppendsThePrototypeAndSelectsIt) {
  proto.growth.seedVoxel = glm::ivec3(3, 4, 5);
  proto.matte.tint = seedlingTint(0);
  mouse(ImVec2(-100, -100), false);
  draw();
  SeedlingListAction a = click(addButton());
  ASSERT_EQ(a.kind, SeedlingListAction::Add);
  EXPECT_EQ(a.index, 0);
  ASSERT_EQ(seedlings.size(), 1u);
  EXPECT_EQ(seedlings[0], proto);
  EXPECT_EQ(selected, 0);
  proto.growth.seedVoxel = glm::ivec3(7, 8, 9);
  a = click(addButton());
  EXPECT_EQ(a.kind, SeedlingListAction::Add);
  EXPECT_EQ(a.index, 1);
  ASSERT_EQ(seedlings.size(), 2u);
  EXPECT_EQ(seedlings[1].growth.seedVoxel, glm::ivec3(7, 8, 9));
  EXPECT_EQ(selected, 1);
}

TEST_F(SeedlingList, ClickingARowSelectsItAndRemoveErasesTheSelectedOne) {
  for (int i = 0; i < 3; ++i) {
    Seedling s;
    s.growth.seedVoxel = glm::ivec3(i, 0, 0);
    s.matte.tint = seedlingTint(i);
    seedlings.push_back(s);
  }
  voxels = {10, 20, 30};
  selected = 2;
  mouse(ImVec2(-100, -100), false);
  draw();
  SeedlingListAction a = click(row(1));
  EXPECT_EQ(a.kind, SeedlingListAction::Select);
  EXPECT_EQ(a.index, 1);
  EXPECT_EQ(selected, 1);
  EXPECT_EQ(seedlings.size(), 3u);  // selecting changes nothing else
  a = click(removeButton());
  ASSERT_EQ(a.kind, SeedlingListAction::Remove);
  EXPECT_EQ(a.index, 1);
  ASSERT_EQ(seedlings.size(), 2u);
  EXPECT_EQ(seedlings[0].growth.seedVoxel.x, 0);
  EXPECT_EQ(seedlings[1].growth.seedVoxel.x, 2);  // the one after the removed one moved up
  EXPECT_EQ(selected, 1);
  // Removing the last one keeps the selection inside the list, then empty leaves -1.
  a = click(removeButton());
  EXPECT_EQ(a.kind, SeedlingListAction::Remove);
  EXPECT_EQ(selected, 0);
  a = click(removeButton());
  EXPECT_EQ(a.kind, SeedlingListAction::Remove);
  EXPECT_TRUE(seedlings.empty());
  EXPECT_EQ(selected, -1);
  a = click(removeButton());  // disabled with nothing selected
  EXPECT_EQ(a.kind, SeedlingListAction::None);
}

TEST(SeedlingTint, NeighboursDiffer) {
  for (int i = 0; i < 12; ++i) EXPECT_NE(seedlingTint(i), seedlingTint(i + 1)) << i;
  EXPECT_EQ(seedlingTint(0), seedlingTint(6));  // a cycle of six
}

TEST_F(Headless, PriorityWeightsNeverAllZero) {
  GrowthSettings g;
  g.weights = PriorityWeights{0, 0, 0, 0};
  mouse(ImVec2(-100, -100), false);
  EXPECT_TRUE(frame([&] { return editGrowthSettings("p", g, 0, 100, true); }));
  EXPECT_GT(g.weights.sum(), 0.0f);
  EXPECT_EQ(g.weights.classification, 1.0f);
}

// The TF panel's preset file row: the path is edited in place, each button reports its action
// (the app does the file work), and the last status is shown.
TEST_F(Headless, TfPresetFileButtonsReportImportAndExport) {
  TfPresetFileState state;
  state.path = "in.json";
  TfPresetAction action = TfPresetAction::None;
  auto draw = [&] {
    action = editTfPresetFile("preset file", state);
    return action != TfPresetAction::None;
  };
  mouse(ImVec2(-100, -100), false);
  EXPECT_FALSE(frame(draw));
  for (auto [label, want] :
       {std::pair{"import", TfPresetAction::Import}, std::pair{"export", TfPresetAction::Export}}) {
    SCOPED_TRACE(label);
    const ImVec2 at = centre(item(label));
    mouse(at, false);
    frame(draw);
    mouse(at, true);
    EXPECT_FALSE(frame(draw));
    mouse(at, false);
    EXPECT_TRUE(frame(draw));  // a button fires on release
    EXPECT_EQ(action, want);
  }
  EXPECT_EQ(state.path, "in.json");
  state.status = "imported \"x\"";
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  EXPECT_GT(item("##path").x1, item("##path").x0 + 50) << "the path field has room";
}

}  // namespace
}  // namespace seed::ui

namespace seed::ui {
namespace {

// The camera panel's named views: clicking S puts the eye superior (elevation 90, azimuth 180,
// anterior up), then A anterior; the elevation slider reaches the poles.
TEST_F(Headless, CameraPanelNamedViewButtons) {
  CameraPose pose;
  pose.azimuthDeg = 33;
  pose.elevationDeg = 12;
  auto draw = [&] { return editCamera("cam", pose); };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  auto click = [&](const char* label) {
    const ImVec2 at = centre(item(label));
    mouse(at, false);
    frame(draw);
    mouse(at, true);
    frame(draw);
    mouse(at, false);
    return frame(draw);
  };
  EXPECT_TRUE(click("S"));
  EXPECT_FLOAT_EQ(pose.elevationDeg, 90.0f);
  EXPECT_FLOAT_EQ(pose.azimuthDeg, 180.0f);
  EXPECT_TRUE(click("L"));
  EXPECT_FLOAT_EQ(pose.elevationDeg, 0.0f);
  EXPECT_FLOAT_EQ(pose.azimuthDeg, -90.0f);
  EXPECT_TRUE(click("A"));
  EXPECT_FLOAT_EQ(pose.azimuthDeg, 0.0f);
}

}  // namespace
}  // namespace seed::ui
