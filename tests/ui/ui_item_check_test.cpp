// SPDX-License-Identifier: MIT
// The duplicate-ID check (ui/item_record.h) over every panel, and real mouse input on the
// playback controls whose shared ID aborted the workbench (issue 10 item 1).
#include <gtest/gtest.h>
#include <imgui.h>
#include <imgui_internal.h>

#include "tests/ui/headless.h"
#include "ui/camera_panel.h"
#include "ui/matte_panel.h"
#include "ui/playback_panel.h"
#include "ui/priority_panel.h"
#include "ui/seedling_list_panel.h"
#include "ui/session_panel.h"
#include "ui/stats_panel.h"
#include "ui/transfer_function_panel.h"
#include "ui/widgets.h"

namespace seed::ui {
namespace {

TEST_F(Headless, TheCheckCatchesTwoItemsWithOneId) {
  ImGui::NewFrame();
  ImGui::Begin("w");
  ImGui::Button("step");
  static float x = 0;
  static int v = 0;
  ImGui::SliderFloat("x", &x, 0, 1);    // other IDs are fine
  ImGui::SliderInt("step", &v, 0, 10);  // the bug of issue 10: same label, same ID
  ImGui::End();
  ImGui::Render();
  const std::vector<std::string> dup = takeDuplicateItems();
  ASSERT_EQ(dup.size(), 1u);
  EXPECT_NE(dup[0].find("'step' and 'step'"), std::string::npos) << dup[0];
  EXPECT_TRUE(takeDuplicateItems().empty());  // taken
}

TEST_F(Headless, EveryPanelSubmitsUniqueIds) {
  TransferFunction tf;
  tf.opacity = {{0.0f, 0.0f}, {50.0f, 0.2f}, {100.0f, 0.8f}};
  tf.color = {{0.0f, glm::vec3(1.0f)}, {100.0f, glm::vec3(1.0f, 0.0f, 0.0f)}};
  Histogram hist;
  hist.minValue = 0;
  hist.maxValue = 100;
  hist.counts.assign(64, 10);
  TfEditorState tfState;
  TransparentRange transparent;
  std::vector<Seed> seeds(2);
  int selectedSeed = 1;
  std::vector<Seedling> seedlings(3);
  int selectedSeedling = 1;
  GrowthSettings growth;
  growth.weights.position = 0.5f;  // shows the falloff slider too
  SeedlingMatte matte;
  PlaybackControls playback;
  PlaybackView pv;
  pv.canGrow = true;
  pv.timelineSteps = 1000;
  pv.shownStep = 400;
  pv.recordStatus = "recording growth.mp4";
  SessionPanelState session;
  CameraPose camera;
  camera.projection = Projection::Perspective;  // shows fov
  CacheStats stats;
  float range = 12.0f;
  mouse(ImVec2(-100, -100), false);
  for (bool building : {false, true}) {
    SessionPanelView sv;
    sv.building = building;
    sv.rebuildNeeded = true;
    for (int i = 0; i < 2; ++i)  // the second frame sees the first one's layout
      frame([&] {
        bool cameraChanged = false;
        editSession("session", session, camera, cameraChanged, sv);
        chooseTfPreset("presets", tf, 0, 100);
        editTransferFunction("tf", tf, hist, tfState);
        editTransparentRange("transparent", transparent, 0, 100);
        editMattes(seeds, selectedSeed, 40.0f, &matte, 1, range, 30.0f);
        editGrowthSettings("priority", growth, 0, 100, true);
        editPlayback("playback", playback, pv);
        editSeedlingList("seedlings", seedlings, selectedSeedling, {1, 2, 3}, Seedling{});
        showCacheStats(&stats, StageTimings{});
        return true;
      });
  }
  // The record saw the panels' items (so the check above had something to check).
  EXPECT_GT(lastFrameItems().size(), 40u);
  item("timeline##scrub");
  item("step");
  item("add seedling");
}

class Playback : public Headless {
 protected:
  PlaybackControls c;
  PlaybackView v;
  PlaybackAction last = PlaybackAction::None;
  void SetUp() override {
    Headless::SetUp();
    v.canGrow = true;
    v.timelineSteps = 14046;
    v.shownStep = 10200;
    c.scrubStep = v.shownStep;
    mouse(ImVec2(-100, -100), false);
    draw();
    draw();
  }
  PlaybackAction draw() {
    frame([&] {
      last = editPlayback("playback", c, v);
      return true;
    });
    if (last == PlaybackAction::Scrub) v.shownStep = c.scrubStep;  // what the app shows
    return last;
  }
};

TEST_F(Playback, ClickingAndDraggingTheTimelineScrubs) {
  const ItemRecord slider = item("timeline##scrub");
  // The item's rectangle holds the frame and the label right of it; the grab (its width
  // aside) maps the frame's x linearly to [0, timeline].
  const float frameX1 = slider.x1 - ImGui::CalcTextSize("timeline").x - ImGui::GetStyle().ItemInnerSpacing.x;
  ASSERT_GT(frameX1 - slider.x0, 50.0f);
  const float y = 0.5f * (slider.y0 + slider.y1);
  auto at = [&](float f) { return ImVec2(slider.x0 + f * (frameX1 - slider.x0), y); };
  mouse(at(0.25f), false);
  draw();
  mouse(at(0.25f), true);  // before the fix: ButtonBehavior asserted here (abort)
  EXPECT_EQ(draw(), PlaybackAction::Scrub);
  EXPECT_NEAR(double(c.scrubStep), 0.25 * 14046, 0.05 * 14046);
  std::vector<int64_t> seen;
  for (float f : {0.4f, 0.6f, 0.9f}) {
    mouse(at(f), true);
    draw();
    seen.push_back(v.shownStep);
  }
  mouse(at(0.9f), false);
  draw();
  EXPECT_LT(seen[0], seen[1]);
  EXPECT_LT(seen[1], seen[2]);
  EXPECT_NEAR(double(v.shownStep), 0.9 * 14046, 0.05 * 14046);
  EXPECT_EQ(v.timelineSteps, 14046);  // scrubbing never shortens the timeline
}

TEST_F(Playback, CtrlClickOnTheTimelineEntersAValue) {
  const ImVec2 p = centre(item("timeline##scrub"));
  ImGui::GetIO().KeyCtrl = true;
  mouse(p, false);
  draw();
  mouse(p, true);
  draw();
  ImGui::GetIO().KeyCtrl = false;
  mouse(p, false);
  draw();
  draw();
  // The slider became a text field (ImGui's temp input): the active item has the slider's ID.
  EXPECT_EQ(ImGui::GetActiveID(), item("timeline##scrub").id);
  EXPECT_EQ(v.shownStep, 10200);  // nothing moved yet
}

TEST_F(Playback, TheStepButtonMovesOneBatchAlongTheTimeline) {
  // Issue 10 item 2: from 10,200 of 14,046 voxels a click on "step" showed 3,728 (the slider took
  // the mouse's x) and growing from there dropped the rest of the timeline.
  c.voxelsPerFrame = 200;
  const ImVec2 p = centre(item("step"));
  mouse(p, false);
  draw();
  mouse(p, true);
  EXPECT_EQ(draw(), PlaybackAction::None);  // a button fires on release, the slider stays put
  EXPECT_EQ(v.shownStep, 10200);
  mouse(p, false);
  EXPECT_EQ(draw(), PlaybackAction::Scrub);  // behind the end: replay, do not grow
  EXPECT_EQ(v.shownStep, 10400);
  EXPECT_EQ(v.timelineSteps, 14046);
  v.shownStep = v.timelineSteps;  // at the end: a step grows one batch
  mouse(p, true);
  draw();
  mouse(p, false);
  EXPECT_EQ(draw(), PlaybackAction::Step);
}

// Issue 10 item 7: at the columns' default widths (left 400 px, right 360 px, less padding and a
// scrollbar) no item reaches past the panel's right edge, so no label is cut.
TEST_F(Headless, LabelsFitThePanelsAtTheirDefaultWidths) {
  TransferFunction tf;
  tf.opacity = {{0.0f, 0.0f}, {50.0f, 0.2f}, {100.0f, 0.8f}};
  tf.color = {{0.0f, glm::vec3(1.0f)}, {100.0f, glm::vec3(1.0f, 0.0f, 0.0f)}};
  Histogram hist;
  hist.minValue = 0;
  hist.maxValue = 100;
  hist.counts.assign(64, 10);
  TfEditorState tfState;
  tfState.selected = 1;  // shows the numeric entry
  TransparentRange transparent;
  transparent.enabled = true;
  std::vector<Seed> seeds(2);
  int selectedSeed = 0, selectedSeedling = 0;
  std::vector<Seedling> seedlings(2);
  GrowthSettings growth;
  growth.weights.position = 0.5f;
  PlaybackControls playback;
  PlaybackView pv;
  pv.canGrow = true;
  pv.timelineSteps = 14046;
  pv.shownStep = 10200;
  SessionPanelState session;
  session.openPath = "assets/sessions/phantom.json";
  CameraPose camera;
  camera.projection = Projection::Perspective;
  IsosurfaceSettings iso;
  float depth = 0.5f;
  float range = 12.0f;
  mouse(ImVec2(-100, -100), false);
  auto noCut = [&](const char* panel) {
    for (const ItemRecord& r : lastFrameItems())
      EXPECT_FALSE(r.cutRight) << panel << ": '" << r.label << "' is cut at x " << r.x1;
  };
  const float left = 400 - 2 * 8 - 14, right = 360 - 2 * 8 - 14;  // child padding, scrollbar
  for (int i = 0; i < 2; ++i)
    frame(
        [&] {
          bool cameraChanged = false;
          editSession("session", session, camera, cameraChanged, SessionPanelView{});
          chooseTfPreset("presets", tf, 0, 100);
          editTransferFunction("tf", tf, hist, tfState);
          editTransparentRange("transparent", transparent, 0, 100);
          SeedlingMatte m;
          return editMattes(seeds, selectedSeed, 40.0f, &m, 0, range, 12.0f);
        },
        left + 16);
  noCut("left column");
  for (int i = 0; i < 2; ++i)
    frame(
        [&] {
          editGrowthSettings("priority", growth, 0, 100, true);
          editPlayback("playback", playback, pv);
          editSeedlingList("seedlings", seedlings, selectedSeedling, {10200, 0}, Seedling{});
          return true;
        },
        right + 16);
  noCut("right column");
  for (int i = 0; i < 2; ++i)
    frame(
        [&] {
          bool isoChanged = false;
          return editPickerControls("picker", 300, iso, 0, 100, depth, isoChanged);
        },
        300 + 16);
  noCut("picker");
}

}  // namespace
}  // namespace seed::ui

namespace seed::ui {
namespace {

// Found by the monkey test: ctrl+click turns a slider into a text field, and a typed value
// ignored the slider's range (weights of 7, a slice depth of 7, a mesh resolution below the
// extractor's minimum). Every slider now clamps what is typed.
TEST_F(Headless, ValuesTypedIntoASliderStayInItsRange) {
  ImGuiIO& io = ImGui::GetIO();
  io.KeyMap[ImGuiKey_Enter] = 13;
  GrowthSettings g;
  mouse(ImVec2(-100, -100), false);
  auto draw = [&] { return editGrowthSettings("priority", g, 0, 100, true); };
  frame(draw);
  frame(draw);
  const ImVec2 p = centre(item("eligibility"));
  io.KeyCtrl = true;
  mouse(p, false);
  frame(draw);
  mouse(p, true);
  frame(draw);
  io.KeyCtrl = false;
  mouse(p, false);
  frame(draw);
  ASSERT_EQ(ImGui::GetActiveID(), item("eligibility").id);  // a text field now, its text selected
  io.AddInputCharacter('7');
  frame(draw);
  io.KeysDown[13] = true;
  frame(draw);
  io.KeysDown[13] = false;
  frame(draw);
  EXPECT_EQ(g.eligibility, 1.0f);  // typed 7, kept in [0, 1]
}

}  // namespace
}  // namespace seed::ui
