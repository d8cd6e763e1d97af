// SPDX-License-Identifier: MIT
#include "engine/studies/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/base/atomic_file.h"

namespace seed {
namespace {

// A colour-blind-safe palette (Okabe-Ito), BGR.
const cv::Scalar kPalette[] = {{178, 114, 0},   {0, 159, 230},  {115, 158, 0},  {0, 94, 213},
                               {167, 121, 204}, {233, 180, 86}, {66, 228, 240}, {0, 0, 0}};

std::string tickLabel(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

// About five "nice" ticks (1, 2, 5 x 10^k) over [lo, hi].
std::vector<double> ticks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * mag >= raw) {
      step = f * mag;
      break;
    }
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) out.push_back(t);
  return out;
}

}  // namespace

Status writeLinePlot(const LinePlot& plot, const std::filesystem::path& file) {
  double xLo = plot.xLo, xHi = plot.xHi, yLo = plot.yLo, yHi = plot.yHi;
  const bool fitX = !(xHi > xLo), fitY = !(yHi > yLo);
  if (fitX) xLo = INFINITY, xHi = -INFINITY;
  if (fitY) yLo = INFINITY, yHi = -INFINITY;
  for (const PlotSeries& s : plot.series)
    for (glm::dvec2 p : s.points) {
      if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
      if (fitX) xLo = std::min(xLo, p.x), xHi = std::max(xHi, p.x);
      if (fitY) yLo = std::min(yLo, p.y), yHi = std::max(yHi, p.y);
    }
  if (!(xHi > xLo)) xLo = std::isfinite(xLo) ? xLo - 1 : 0, xHi = xLo + 2;
  if (!(yHi > yLo)) yLo = std::isfinite(yLo) ? yLo - 1 : 0, yHi = yLo + 2;
  // Fitted ranges get a 4% margin so that extreme points and rings are not cut by the frame.
  if (fitX) {
    const double m = 0.04 * (xHi - xLo);
    xLo -= m, xHi += m;
  }
  if (fitY) {
    const double m = 0.04 * (yHi - yLo);
    yLo -= m, yHi += m;
  }

  const int w = std::max(200, plot.widthPx), h = std::max(150, plot.heightPx);
  const int left = 80, right = 20, top = 58, bottom = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  auto px = [&](glm::dvec2 p) {
    return cv::Point(int(std::lround(left + (p.x - xLo) / (xHi - xLo) * (w - left - right))),
                     int(std::lround(h - bottom - (p.y - yLo) / (yHi - yLo) * (h - top - bottom))));
  };
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  for (double t : ticks(xLo, xHi)) {
    const cv::Point a = px({t, yLo}), b = px({t, yHi});
    cv::line(img, a, b, grid, 1);
    const std::string s = tickLabel(t);
    cv::putText(img, s, {a.x - 4 * int(s.size()), a.y + 18}, font, 0.4, black, 1, cv::LINE_AA);
  }
  for (double t : ticks(yLo, yHi)) {
    const cv::Point a = px({xLo, t}), b = px({xHi, t});
    cv::line(img, a, b, grid, 1);
    const std::string s = tickLabel(t);
    cv::putText(img, s, {a.x - 8 - 8 * int(s.size()), a.y + 4}, font, 0.4, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, px({xLo, yHi}), px({xHi, yLo}), black, 1);
  cv::putText(img, plot.title, {left, 22}, font, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img, plot.xLabel, {w / 2 - 4 * int(plot.xLabel.size()), h - 15}, font, 0.5, black, 1, cv::LINE_AA);
  cv::putText(img, plot.yLabel, {5, top - 8}, font, 0.5, black, 1, cv::LINE_AA);

  for (size_t i = 0; i < plot.series.size(); ++i) {
    const cv::Scalar color = kPalette[i % std::size(kPalette)];
    std::vector<cv::Point> pts;
    for (glm::dvec2 p : plot.series[i].points)
      if (std::isfinite(p.x) && std::isfinite(p.y)) pts.push_back(px(p));
    if (plot.series[i].markersOnly) {
      for (const cv::Point& q : pts) cv::circle(img, q, 7, color, 2, cv::LINE_AA);
    } else if (pts.size() >= 2) {
      cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
      for (const cv::Point& q : pts) cv::circle(img, q, 2, color, -1, cv::LINE_AA);
    } else if (pts.size() == 1) {
      cv::circle(img, pts[0], 3, color, -1, cv::LINE_AA);
    }
    // Legend in the lower right, where rising curves leave room.
    const int ly = h - bottom - 12 - 18 * int(plot.series.size() - 1 - i);
    const int lx = w - right - 440;
    cv::line(img, {lx, ly - 4}, {lx + 25, ly - 4}, color, 2, cv::LINE_AA);
    cv::putText(img, plot.series[i].label, {lx + 32, ly}, font, 0.4, black, 1, cv::LINE_AA);
  }

  std::vector<uchar> encoded;
  try {
    if (!cv::imencode(".png", img, encoded)) return Error{file.string(), "", "PNG encoding failed"};
  } catch (const std::exception& e) {
    return Error{file.string(), "", std::string("PNG encoding failed: ") + e.what()};
  }
  return writeFileAtomic(file, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace seed
