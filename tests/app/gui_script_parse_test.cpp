// SPDX-License-Identifier: MIT
// The workbench script parser (app/gui_script_parse.cpp): pure, so it runs without a display.
#include <gtest/gtest.h>

#include <string>
#include <utility>

#include "app/gui_script.h"

namespace seed::gui {
namespace {

TEST(GuiScriptParse, SplitsWordsAndDropsCommentsAndBlankLines) {
  const auto r = parseScript("wait-idle 60\n\n  # a comment\ngrow 1500   # to 1500 voxels\r\nquit", "s.txt");
  ASSERT_TRUE(r.ok()) << r.error().reason;
  const std::vector<ScriptLine> want = {{1, {"wait-idle", "60"}}, {4, {"grow", "1500"}}, {5, {"quit"}}};
  EXPECT_EQ(*r, want);
}

TEST(GuiScriptParse, UnknownCommandsAndWrongArgumentCountsNameTheLine) {
  auto r = parseScript("wait-idle\nfly 3\n", "s.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "s.txt");
  EXPECT_EQ(r.error().field, "line 2");
  EXPECT_NE(r.error().reason.find("unknown command 'fly'"), std::string::npos) << r.error().reason;
  r = parseScript("grow\n", "s.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().field, "line 1");
  EXPECT_NE(r.error().reason.find("takes 1 arguments, got 0"), std::string::npos) << r.error().reason;
  r = parseScript("wait-idle 1 2\n", "s.txt");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("0 to 1"), std::string::npos) << r.error().reason;
}

TEST(GuiScriptParse, ArgumentsAreCheckedByKindBeforeAnythingRuns) {
  // Each bad argument is refused naming the line, the argument and why (it used to run as 0).
  const std::pair<const char*, const char*> bad[] = {
      {"grow abc", "argument 1: 'abc' is not a finite number"},
      {"grow -5", "not a count"},
      {"grow 1.5", "not a count"},
      {"grow 1e12", "not a count"},
      {"wait-idle nan", "not a finite number"},
      {"wait-idle inf", "not a finite number"},
      {"click-slice 0.5 1e999", "argument 2: '1e999' is not a finite number"},
      {"slice-depth 0.5x", "not a finite number"},
      {"mode volume", "'volume' is not a render mode (composite, mip, side-by-side)"},
      {"bench-grow 60 -1", "argument 2"},
      {"slice-crosshair 1 2 -3", "argument 3"},
      {"slice-window 100", "2 arguments"},
  };
  for (const auto& [text, why] : bad) {
    const auto r = parseScript(std::string("wait-frames 1\n") + text + "\n", "s.txt");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_EQ(r.error().field, "line 2") << text;
    EXPECT_NE(r.error().reason.find(why), std::string::npos) << text << ": " << r.error().reason;
  }
  const auto good = parseScript(
      "grow 0\ngrow 2147483647\nwait-idle 0.25\nclick-slice -0.1 1e-3\nmode side-by-side\nset /a 1e999\n"
      "slice-crosshair 1 2 3\nslice-window 80 -20.5\n",
      "s.txt");
  EXPECT_TRUE(good.ok()) << good.error().message();  // a `set` value is JSON text, checked when it runs
}

TEST(GuiScriptParse, AnyBytesGiveAScriptOrAnError) {
  // A small property run over arbitrary bytes (the fuzz target's contract): never a crash.
  uint32_t state = 12345;
  for (int n = 0; n < 2000; ++n) {
    std::string text;
    for (int i = 0; i < n % 64; ++i) {
      state = state * 1664525u + 1013904223u;
      text += char(state >> 24);
    }
    const auto r = parseScript(text, "fuzz");
    if (r.ok()) {
      for (const ScriptLine& l : *r) EXPECT_FALSE(l.words.empty());
    }
  }
}

TEST(GuiScriptParse, TheBenchScriptParses) { EXPECT_GT(benchScript().size(), 10u); }

}  // namespace
}  // namespace seed::gui
