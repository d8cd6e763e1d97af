// SPDX-License-Identifier: MIT
#include "engine/studies/plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/base/atomic_file.h"
#include "engine/base/number_text.h"

namespace seed {
namespace {

// A colour-blind-safe palette (Okabe-Ito), BGR.
const cv::Scalar kPalette[] = {{178, 114, 0},   {0, 159, 230},  {115, 158, 0},  {0, 94, 213},
                               {167, 121, 204}, {233, 180, 86}, {66, 228, 240}, {0, 0, 0}};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kLegendScale = 0.4;
constexpr int kLegendRow = 18;

// About five "nice" ticks (1, 2, 5 x 10^k) over [lo, hi].
std::vector<double> linearTicks(double lo, double hi) {
  const double raw = (hi - lo) / 5.0;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double f : {1.0, 2.0, 5.0, 10.0})
    if (f * mag >= raw) {
      step = f * mag;
      break;
    }
  std::vector<double> out;
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step)
    out.push_back(std::abs(t) < 1e-12 * step ? 0.0 : t);
  return out;
}

// Rounds away the float noise of 10^k * f (so 0.1 * 3 labels as 0.3).
double tidyTick(double v) {
  if (v == 0) return 0;
  const double mag = std::pow(10.0, std::floor(std::log10(std::abs(v))) - 6);
  return std::round(v / mag) * mag;
}

}  // namespace

namespace detail {

std::vector<double> plotTicks(double lo, double hi, AxisScale scale) {
  if (scale == AxisScale::Linear) return linearTicks(lo, hi);
  if (!(lo > 0) || !(hi > lo)) return {};
  const double l = std::log10(lo), h = std::log10(hi);
  const int k0 = int(std::floor(l)), k1 = int(std::ceil(h));
  std::vector<double> out;
  // Decades alone when there are three or more in range; else 1, 2, 5 within each decade.
  const bool decadesOnly = int(std::floor(h + 1e-9)) - int(std::ceil(l - 1e-9)) >= 2;
  for (int k = k0; k <= k1; ++k)
    for (double f : decadesOnly ? std::vector<double>{1} : std::vector<double>{1, 2, 5}) {
      const double t = tidyTick(f * std::pow(10.0, k));
      if (t >= lo * (1 - 1e-9) && t <= hi * (1 + 1e-9)) out.push_back(t);
    }
  return out;
}

std::string plotTickLabel(double v, TickUnit unit) {
  auto t = [](double x) { return significantText(x, 6); };  // 6 digits: no float noise in labels
  if (unit == TickUnit::Milliseconds) {
    if (std::abs(v) >= 60000) return t(v / 60000) + " min";
    if (std::abs(v) >= 1000) return t(v / 1000) + " s";
    return t(v) + " ms";
  }
  if (std::abs(v) >= 1e6) return t(v / 1e6) + "M";
  if (std::abs(v) >= 1e4) return t(v / 1e3) + "k";
  return t(v);
}

PlotLayout plotLayout(const LinePlot& plot) {
  PlotLayout l;
  const int w = std::max(200, plot.widthPx), h = std::max(150, plot.heightPx);
  const int left = 80, right = 20, top = 58, bottom = 60;
  int legendText = 0;
  for (const PlotSeries& s : plot.series) {
    int baseline = 0;
    legendText = std::max(legendText, cv::getTextSize(s.label, kFont, kLegendScale, 1, &baseline).width);
  }
  const int legendWidth = plot.series.empty() ? 0 : 32 + legendText + 16;
  l.width = w + legendWidth;
  l.height = h;
  l.frameLeft = left, l.frameTop = top, l.frameRight = w - right, l.frameBottom = h - bottom;
  // Its own column right of the frame, top-aligned: it can never hide a curve.
  l.legendLeft = w;
  l.legendRight = w + legendWidth;
  l.legendTop = top;
  l.legendBottom = top + kLegendRow * int(plot.series.size());
  return l;
}

}  // namespace detail

Status writeLinePlot(const LinePlot& plot, const std::filesystem::path& file) {
  const bool logX = plot.xAxis.scale == AxisScale::Log10, logY = plot.yAxis.scale == AxisScale::Log10;
  // Positions are computed in "axis space": log10 of the value on a log axis.
  auto ax = [&](double x) { return logX ? (x > 0 ? std::log10(x) : NAN) : x; };
  auto ay = [&](double y) { return logY ? (y > 0 ? std::log10(y) : NAN) : y; };
  const bool fitX = !(plot.xHi > plot.xLo), fitY = !(plot.yHi > plot.yLo);
  double xLo = fitX ? INFINITY : ax(plot.xLo), xHi = fitX ? -INFINITY : ax(plot.xHi);
  double yLo = fitY ? INFINITY : ay(plot.yLo), yHi = fitY ? -INFINITY : ay(plot.yHi);
  for (const PlotSeries& s : plot.series)
    for (glm::dvec2 p : s.points) {
      const double x = ax(p.x), y = ay(p.y);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      if (fitX) xLo = std::min(xLo, x), xHi = std::max(xHi, x);
      if (fitY) yLo = std::min(yLo, y), yHi = std::max(yHi, y);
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
  // Ticks are chosen in data units.
  auto dataOf = [](double a, bool log) { return log ? std::pow(10.0, a) : a; };
  const std::vector<double> xTicks = detail::plotTicks(dataOf(xLo, logX), dataOf(xHi, logX), plot.xAxis.scale);
  const std::vector<double> yTicks = detail::plotTicks(dataOf(yLo, logY), dataOf(yHi, logY), plot.yAxis.scale);

  const detail::PlotLayout l = detail::plotLayout(plot);
  cv::Mat img(l.height, l.width, CV_8UC3, cv::Scalar(255, 255, 255));
  // p in axis space.
  auto px = [&](glm::dvec2 p) {
    return cv::Point(int(std::lround(l.frameLeft + (p.x - xLo) / (xHi - xLo) * (l.frameRight - l.frameLeft))),
                     int(std::lround(l.frameBottom - (p.y - yLo) / (yHi - yLo) * (l.frameBottom - l.frameTop))));
  };
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225);
  for (double t : xTicks) {
    const cv::Point a = px({ax(t), yLo}), b = px({ax(t), yHi});
    cv::line(img, a, b, grid, 1);
    const std::string s = detail::plotTickLabel(t, plot.xAxis.unit);
    cv::putText(img, s, {a.x - 4 * int(s.size()), a.y + 18}, kFont, 0.4, black, 1, cv::LINE_AA);
  }
  for (double t : yTicks) {
    const cv::Point a = px({xLo, ay(t)}), b = px({xHi, ay(t)});
    cv::line(img, a, b, grid, 1);
    const std::string s = detail::plotTickLabel(t, plot.yAxis.unit);
    cv::putText(img, s, {a.x - 8 - 7 * int(s.size()), a.y + 4}, kFont, 0.4, black, 1, cv::LINE_AA);
  }
  cv::rectangle(img, {l.frameLeft, l.frameTop}, {l.frameRight, l.frameBottom}, black, 1);
  cv::putText(img, plot.title, {l.frameLeft, 22}, kFont, 0.6, black, 1, cv::LINE_AA);
  cv::putText(img, plot.xLabel, {(l.frameLeft + l.frameRight) / 2 - 4 * int(plot.xLabel.size()), l.height - 15}, kFont,
              0.5, black, 1, cv::LINE_AA);
  cv::putText(img, plot.yLabel, {5, l.frameTop - 8}, kFont, 0.5, black, 1, cv::LINE_AA);

  for (size_t i = 0; i < plot.series.size(); ++i) {
    const cv::Scalar color = kPalette[i % std::size(kPalette)];
    std::vector<cv::Point> pts;
    for (glm::dvec2 p : plot.series[i].points) {
      const glm::dvec2 a(ax(p.x), ay(p.y));
      if (std::isfinite(a.x) && std::isfinite(a.y)) pts.push_back(px(a));
    }
    if (plot.series[i].markersOnly) {
      for (const cv::Point& q : pts) cv::circle(img, q, 7, color, 2, cv::LINE_AA);
    } else if (pts.size() >= 2) {
      cv::polylines(img, pts, false, color, 2, cv::LINE_AA);
      for (const cv::Point& q : pts) cv::circle(img, q, 2, color, -1, cv::LINE_AA);
    } else if (pts.size() == 1) {
      cv::circle(img, pts[0], 3, color, -1, cv::LINE_AA);
    }
    const int ly = l.legendTop + kLegendRow * int(i) + 12, lx = l.legendLeft + 8;
    if (plot.series[i].markersOnly)
      cv::circle(img, {lx + 12, ly - 4}, 6, color, 2, cv::LINE_AA);
    else
      cv::line(img, {lx, ly - 4}, {lx + 25, ly - 4}, color, 2, cv::LINE_AA);
    cv::putText(img, plot.series[i].label, {lx + 32, ly}, kFont, kLegendScale, black, 1, cv::LINE_AA);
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
