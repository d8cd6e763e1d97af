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

struct LinePlot {
  std::string title, xLabel, yLabel;
  std::vector<PlotSeries> series;
  // Axis ranges; when lo == hi the range is fitted to the data.
  double xLo = 0, xHi = 0, yLo = 0, yHi = 0;
  int widthPx = 900, heightPx = 560;
};

Status writeLinePlot(const LinePlot& plot, const std::filesystem::path& file);

}  // namespace seed
