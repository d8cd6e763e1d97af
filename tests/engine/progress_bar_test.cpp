// SPDX-License-Identifier: MIT
#include "engine/base/progress_bar.h"

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(ProgressBar, BarAndPercent) {
  EXPECT_EQ(formatProgressBar("load", 0.5, 10), "load [#####     ] 50%");
  EXPECT_EQ(formatProgressBar("load", 2.0, 4), "load [####] 100%");  // clamped
}

// ETA = elapsed * (1 - f) / f: 10 s for 25% leaves 30 s.
TEST(ProgressBar, EtaExtrapolatesTheMeanRate) {
  EXPECT_EQ(formatProgressBar("x", 0.25, 4, 10.0), "x [#   ] 25%  ETA 30 s");
  EXPECT_EQ(formatProgressBar("x", 0.5, 4, 75.0), "x [##  ] 50%  ETA 1 min 15 s");
  EXPECT_EQ(formatProgressBar("x", 0.0, 4, 10.0), "x [    ] 0%  ETA ...");  // nothing to extrapolate yet
  EXPECT_EQ(formatProgressBar("x", 0.5, 4, 0.5), "x [##  ] 50%  ETA ...");  // too early to tell
  EXPECT_EQ(formatProgressBar("x", 1.0, 4, 42.4, true), "x [####] 100%  in 42 s");
}

TEST(ProgressBar, DurationText) {
  EXPECT_EQ(durationText(0.4), "0 s");
  EXPECT_EQ(durationText(59.4), "59 s");
  EXPECT_EQ(durationText(125), "2 min 05 s");
  EXPECT_EQ(durationText(3720), "1 h 02 min");
}

// A part of a job maps its fraction into the parent's range, through any depth; cancel flows down.
TEST(Progress, SubRangesMoveTheirParents) {
  Progress top;
  Progress part(&top, 0.5, 1.0);
  Progress sub(&part, 0.0, 0.5);  // [0.5, 0.75] of top
  reportProgress(&sub, 0.5);
  EXPECT_DOUBLE_EQ(sub.fraction.load(), 0.5);
  EXPECT_DOUBLE_EQ(part.fraction.load(), 0.25);
  EXPECT_DOUBLE_EQ(top.fraction.load(), 0.625);
  reportProgress(&part, 1.0);
  EXPECT_DOUBLE_EQ(top.fraction.load(), 1.0);
  EXPECT_FALSE(cancelled(&sub));
  top.cancel = true;
  EXPECT_TRUE(cancelled(&sub));
  reportProgress(nullptr, 0.3);  // null-safe
  EXPECT_FALSE(cancelled(nullptr));
}

}  // namespace
}  // namespace seed
