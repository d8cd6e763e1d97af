// SPDX-License-Identifier: MIT
#include "engine/studies/plot.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/image.h"
#include "tests/test_temp_dir.h"

namespace seed {
namespace {

using detail::plotTickLabel;
using detail::plotTicks;

std::vector<std::string> labels(const std::vector<double>& ticks, TickUnit unit) {
  std::vector<std::string> out;
  for (double t : ticks) out.push_back(plotTickLabel(t, unit));
  return out;
}

TEST(Plot, LogTimeTicksReadAsDurations) {
  // Three decades and more: decades only, in ms then s.
  EXPECT_EQ(labels(plotTicks(5, 3000, AxisScale::Log10), TickUnit::Milliseconds),
            (std::vector<std::string>{"10 ms", "100 ms", "1 s"}));
  // Under two decades: 1, 2, 5 in each.
  EXPECT_EQ(labels(plotTicks(1.5, 60, AxisScale::Log10), TickUnit::Milliseconds),
            (std::vector<std::string>{"2 ms", "5 ms", "10 ms", "20 ms", "50 ms"}));
  EXPECT_EQ(plotTickLabel(0.5, TickUnit::Milliseconds), "0.5 ms");
  EXPECT_EQ(plotTickLabel(120000, TickUnit::Milliseconds), "2 min");
  EXPECT_TRUE(plotTicks(-1, 10, AxisScale::Log10).empty());  // no log axis over <= 0
}

TEST(Plot, PlainTicks) {
  EXPECT_EQ(labels(plotTicks(0, 1, AxisScale::Linear), TickUnit::Plain),
            (std::vector<std::string>{"0", "0.2", "0.4", "0.6", "0.8", "1"}));
  EXPECT_EQ(labels(plotTicks(0.0001, 0.5, AxisScale::Log10), TickUnit::Plain),
            (std::vector<std::string>{"0.0001", "0.001", "0.01", "0.1"}));
  EXPECT_EQ(plotTickLabel(20000, TickUnit::Plain), "20k");
  EXPECT_EQ(plotTickLabel(3e6, TickUnit::Plain), "3M");
}

// The legend has a column of its own: it cannot cover any curve, whatever the data.
TEST(Plot, LegendIsOutsideTheFrame) {
  LinePlot plot;
  plot.series = {{"a long label for the first curve", {{0, 0}, {1, 1}}}, {"b", {{0, 1}, {1, 0}}}};
  const detail::PlotLayout l = detail::plotLayout(plot);
  EXPECT_GE(l.legendLeft, l.frameRight);
  EXPECT_LE(l.legendRight, l.width);
  EXPECT_GT(l.legendRight - l.legendLeft, 32);
  EXPECT_EQ(l.legendBottom - l.legendTop, 2 * 18);

  // And in the PNG: a curve along the frame's right edge keeps its colour where the old in-frame
  // legend (lower right) was drawn.
  const std::filesystem::path file = seed::testing::testTempDir("seedlings_plot_") / "edge.png";
  plot.series = {{"edge", {{1, 0}, {1, 1}}}, {"other", {{0, 0.5}, {0.5, 0.5}}}};
  plot.xLo = 0, plot.xHi = 1, plot.yLo = 0, plot.yHi = 1;
  ASSERT_TRUE(writeLinePlot(plot, file).ok());
  Result<Image> png = readPng(file);
  ASSERT_TRUE(png.ok()) << png.error().message();
  const detail::PlotLayout pl = detail::plotLayout(plot);
  EXPECT_EQ(png->width, pl.width);
  // The first palette colour (Okabe-Ito blue, RGB 0, 114, 178) on the edge near the bottom.
  const glm::vec4 c = png->at(pl.frameRight, pl.frameBottom - 30);
  EXPECT_NEAR(c.r, 0.0, 0.1);
  EXPECT_NEAR(c.g, 114 / 255.0, 0.1);
  EXPECT_NEAR(c.b, 178 / 255.0, 0.1);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace seed
