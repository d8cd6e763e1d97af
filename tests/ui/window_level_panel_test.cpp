// SPDX-License-Identifier: MIT
// The slice views' window/level row in the headless frame loop: a preset chosen from the combo
// becomes the value, a drag on "window" widens it by the drag times valueRange / 400.
#include <gtest/gtest.h>
#include <imgui.h>

#include "tests/ui/headless.h"
#include "ui/window_level_panel.h"

namespace seed::ui {
namespace {

std::vector<NamedWindow> presets() {
  return {{"full range", {1000.0, 500.0}}, {"auto (1-99%)", {800.0, 450.0}}, {"5-95%", {400.0, 300.0}}};
}

TEST_F(Headless, ChoosingAPresetSetsTheWindowLevel) {
  WindowLevel wl{800.0, 450.0};
  const std::vector<NamedWindow> p = presets();
  auto draw = [&] { return editWindowLevel("wl", wl, p, 1000.0, 500.0f); };
  mouse(ImVec2(-100, -100), false);
  EXPECT_FALSE(frame(draw));
  const ImVec2 combo = centre(item("W/L"));
  mouse(combo, false);
  frame(draw);
  mouse(combo, true);
  frame(draw);
  mouse(combo, false);
  frame(draw);
  frame(draw);  // the popup lays out
  const ImVec2 entry = centre(item("5-95%"));
  mouse(entry, false);
  frame(draw);
  mouse(entry, true);
  frame(draw);
  mouse(entry, false);
  bool changed = frame(draw);
  changed |= frame(draw);
  EXPECT_TRUE(changed);
  EXPECT_EQ(wl, (WindowLevel{400.0, 300.0}));
}

TEST_F(Headless, DraggingTheWindowFieldWidensIt) {
  WindowLevel wl{100.0, 50.0};
  const std::vector<NamedWindow> p = presets();
  auto draw = [&] { return editWindowLevel("wl", wl, p, 400.0, 500.0f); };  // 1 value unit per pixel
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 at = centre(item("window"));
  mouse(at, false);
  frame(draw);
  mouse(at, true);
  frame(draw);
  bool changed = false;
  for (int dx = 10; dx <= 40; dx += 10) {
    mouse(ImVec2(at.x + float(dx), at.y), true);
    changed |= frame(draw);
  }
  mouse(ImVec2(at.x + 40, at.y), false);
  frame(draw);
  EXPECT_TRUE(changed);
  // ImGui starts a drag past a 3 px threshold: the first few pixels may not count.
  EXPECT_GE(wl.window, 100.0 + 40 - 10);
  EXPECT_LE(wl.window, 100.0 + 40 + 1e-9);
  EXPECT_EQ(wl.level, 50.0);
}

TEST_F(Headless, TheWindowNeverFallsBelowItsMinimum) {
  WindowLevel wl{1.0, 50.0};
  const std::vector<NamedWindow> p = presets();
  auto draw = [&] { return editWindowLevel("wl", wl, p, 400.0, 500.0f); };
  mouse(ImVec2(-100, -100), false);
  frame(draw);
  const ImVec2 at = centre(item("window"));
  mouse(at, false);
  frame(draw);
  mouse(at, true);
  frame(draw);
  for (int dx = 10; dx <= 200; dx += 10) {
    mouse(ImVec2(at.x - float(dx), at.y), true);
    frame(draw);
  }
  mouse(ImVec2(at.x - 200, at.y), false);
  frame(draw);
  EXPECT_DOUBLE_EQ(wl.window, kMinWindowFraction * 400.0);
}

}  // namespace
}  // namespace seed::ui
