// SPDX-License-Identifier: MIT
// Window/level: the grey ramp, percentiles from the histogram (exact to one bin width, as the
// header says), the presets and the right-drag, each against values worked out by hand.
#include "engine/render/window_level.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace seed {
namespace {

Histogram flat(double lo, double hi, std::vector<uint64_t> counts) {
  Histogram h;
  h.minValue = lo;
  h.maxValue = hi;
  h.counts = std::move(counts);
  return h;
}

TEST(WindowLevel, GreyIsALinearRampBetweenTheWindowsEnds) {
  const WindowLevel wl{100.0, 50.0};  // 0 .. 100
  EXPECT_EQ(wl.lowest(), 0.0);
  EXPECT_EQ(wl.highest(), 100.0);
  EXPECT_EQ(windowedGrey(0.0, wl), 0);
  EXPECT_EQ(windowedGrey(-5.0, wl), 0);
  EXPECT_EQ(windowedGrey(100.0, wl), 255);
  EXPECT_EQ(windowedGrey(1e9, wl), 255);
  EXPECT_EQ(windowedGrey(25.0, wl), 64);   // 63.75 rounded
  EXPECT_EQ(windowedGrey(50.0, wl), 128);  // 127.5 rounded away from zero
  EXPECT_EQ(windowedGrey(99.9, wl), 255);  // 254.7
  EXPECT_EQ(windowedGrey(std::numeric_limits<double>::quiet_NaN(), wl), 0);
  EXPECT_EQ(windowedGrey(std::numeric_limits<double>::infinity(), wl), 0);
  // A narrow window is a threshold at the level.
  const WindowLevel narrow{1e-3, 10.0};
  EXPECT_EQ(windowedGrey(9.99, narrow), 0);
  EXPECT_EQ(windowedGrey(10.01, narrow), 255);
}

TEST(WindowLevel, PercentilesInterpolateInsideBins) {
  const Histogram h = flat(0, 4, {1, 1, 1, 1});  // one voxel per unit-wide bin
  EXPECT_DOUBLE_EQ(histogramPercentile(h, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(histogramPercentile(h, 0.25), 1.0);
  EXPECT_DOUBLE_EQ(histogramPercentile(h, 0.375), 1.5);
  EXPECT_DOUBLE_EQ(histogramPercentile(h, 0.5), 2.0);
  EXPECT_DOUBLE_EQ(histogramPercentile(h, 1.0), 4.0);
  EXPECT_DOUBLE_EQ(histogramPercentile(h, 7.0), 4.0);  // clamped
  // Empty bins hold no voxel: the median of {2 in bin 0, 2 in bin 3} is the end of bin 0.
  EXPECT_DOUBLE_EQ(histogramPercentile(flat(0, 4, {2, 0, 0, 2}), 0.5), 1.0);
  EXPECT_DOUBLE_EQ(histogramPercentile(flat(0, 4, {2, 0, 0, 2}), 0.75), 3.5);
  EXPECT_DOUBLE_EQ(histogramPercentile(flat(3, 3, {}), 0.5), 3.0);  // no voxels: the minimum
}

TEST(WindowLevel, AutoWindowLeavesOutliersOutTheFullRangeDoesNot) {
  // 10,000 voxels uniform over [0, 1000) and 10 (0.1%) at 25,600: 256 bins of width 100.
  std::vector<float> values;
  for (int v = 0; v < 1000; ++v)
    for (int k = 0; k < 10; ++k) values.push_back(float(v) + 0.1f * float(k));
  for (int k = 0; k < 10; ++k) values.push_back(25600.0f);
  VolumeGeometry g;
  g.dims = {int(values.size()), 1, 1};
  const Volume v = Volume::fromFloats(g, values, "outliers");
  const double bin = 100.0;
  const WindowLevel full = fullRangeWindow(v.histogram());
  EXPECT_DOUBLE_EQ(full.lowest(), 0.0);
  EXPECT_DOUBLE_EQ(full.highest(), 25600.0);
  // 1% of 10,010 voxels: value ~10; 99%: ~990 (the outliers are the top 0.1%).
  const WindowLevel a = autoWindow(v.histogram());
  EXPECT_NEAR(a.lowest(), 10.0, bin);
  EXPECT_NEAR(a.highest(), 990.0, bin);
  const std::vector<NamedWindow> presets = windowPresets(v.histogram());
  ASSERT_EQ(presets.size(), 4u);
  EXPECT_EQ(presets[0].name, "full range");
  EXPECT_EQ(presets[0].wl, full);
  EXPECT_EQ(presets[1].name, "auto (1-99%)");
  EXPECT_EQ(presets[1].wl, a);
  EXPECT_NEAR(presets[3].wl.lowest(), 50.0, bin);  // 5-95%
  EXPECT_NEAR(presets[3].wl.highest(), 950.0, bin);
}

TEST(WindowLevel, AConstantVolumeStillHasAWindow) {
  const WindowLevel wl = autoWindow(flat(7, 7, {5}));
  EXPECT_GT(wl.window, 0.0);
  EXPECT_DOUBLE_EQ(wl.level, 7.0);
  EXPECT_NEAR(windowedGrey(7.0, wl), 128, 1);  // mid-grey, up to rounding at a 1e-6 window
}

TEST(WindowLevel, RightDragWidensTheWindowAndUpBrightens) {
  const WindowLevel wl{100.0, 50.0};
  const double range = kDragPixelsPerRange;  // one value unit per pixel
  const WindowLevel wider = dragWindowLevel(wl, 20, 0, range);
  EXPECT_DOUBLE_EQ(wider.window, 120.0);
  EXPECT_DOUBLE_EQ(wider.level, 50.0);
  const WindowLevel up = dragWindowLevel(wl, 0, -10, range);  // mouse up: level down
  EXPECT_DOUBLE_EQ(up.window, 100.0);
  EXPECT_DOUBLE_EQ(up.level, 40.0);
  EXPECT_GT(windowedGrey(50.0, up), windowedGrey(50.0, wl));
  // Far left: the window stops at its minimum, a thousandth of the range.
  EXPECT_DOUBLE_EQ(dragWindowLevel(wl, -1e6, 0, range).window, kMinWindowFraction * range);
}

}  // namespace
}  // namespace seed
