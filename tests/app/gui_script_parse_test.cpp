// SPDX-License-Identifier: MIT
// The workbench script parser (app/gui_script_parse.cpp): pure, so it runs without a display.
#include <gtest/gtest.h>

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
    if (r.ok())
      for (const ScriptLine& l : *r) EXPECT_FALSE(l.words.empty());
  }
}

TEST(GuiScriptParse, TheBenchScriptParses) { EXPECT_GT(benchScript().size(), 10u); }

}  // namespace
}  // namespace seed::gui
