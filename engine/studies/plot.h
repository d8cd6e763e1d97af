// SPDX-License-Identifier: MIT
#pragma once
// A tiny line-plot PNG writer (OpenCV drawing): axes with tick labels, one polyline per series,
// a legend. For tuning curves (Dice against voxels grown) and accuracy plots; not a plotting
// library. Written to a temporary name and renamed.
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"

namespace seed {

struct PlotSeries {
  std::string label;
  std::vector<glm::dvec2> points;  // (x, y), drawn in the given order; non-finite points skipped
  bool markersOnly = false;        // draw a ring per point instead of a polyline
};

// How an axis is drawn: linear or log10 (data stay in their units; ticks at 1, 2, 5 x 10^k, or
// decades when the range spans 3 or more), and what its tick labels say.
enum class AxisScale { Linear, Log10 };
enum class TickUnit {
  Plain,         // 0.5, 20, 1000, 10k, 2M
  Milliseconds,  // 10 ms, 100 ms, 1 s, 20 s (the value is in ms)
};
struct PlotAxis {
  AxisScale scale = AxisScale::Linear;
  TickUnit unit = TickUnit::Plain;
};

struct LinePlot {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
  // Axis ranges in data units; when lo == hi the range is fitted to the data.
  double xLo = 0, xHi = 0, yLo = 0, yHi = 0;
  PlotAxis xAxis, yAxis;              // on a log axis, points <= 0 are skipped
  int widthPx = 900, heightPx = 560;  // the plot; the legend gets its own column to the right
};

Status writeLinePlot(const LinePlot& plot, const std::filesystem::path& file);

// Pieces of writeLinePlot, exposed for tests.
namespace detail {
// Tick positions (data units) over [lo, hi] for the axis, and their labels.
std::vector<double> plotTicks(double lo, double hi, AxisScale scale);
std::string plotTickLabel(double value, TickUnit unit);
// Where the frame (the data area) and the legend go, in pixels: the legend never overlaps it.
struct PlotLayout {
  int width = 0, height = 0;
  int frameLeft = 0, frameTop = 0, frameRight = 0, frameBottom = 0;
  int legendLeft = 0, legendTop = 0, legendRight = 0, legendBottom = 0;
};
PlotLayout plotLayout(const LinePlot& plot);
}  // namespace detail

}  // namespace seed
