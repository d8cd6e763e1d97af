// SPDX-License-Identifier: MIT
#include "engine/render/window_level.h"

#include <algorithm>
#include <cmath>

namespace seed {
namespace {

double minWindow(double valueRange) { return valueRange > 0 ? kMinWindowFraction * valueRange : 1e-6; }

}  // namespace

uint8_t windowedGrey(double value, const WindowLevel& wl) {
  if (!std::isfinite(value)) return 0;
  const double t = (value - wl.lowest()) / wl.window;
  if (!(t > 0)) return 0;  // also a NaN from a zero or non-finite window
  if (t >= 1) return 255;
  return uint8_t(std::lround(t * 255.0));
}

double histogramPercentile(const Histogram& h, double fraction) {
  fraction = std::clamp(std::isfinite(fraction) ? fraction : 0.0, 0.0, 1.0);
  uint64_t total = 0;
  for (const uint64_t c : h.counts) total += c;
  if (total == 0 || h.counts.empty()) return h.minValue;
  const double binWidth = (h.maxValue - h.minValue) / double(h.counts.size());
  const double target = fraction * double(total);
  double below = 0;
  for (size_t b = 0; b < h.counts.size(); ++b) {
    const double c = double(h.counts[b]);
    if (c > 0 && below + c >= target) {
      const double inBin = std::clamp((target - below) / c, 0.0, 1.0);
      return std::clamp(h.minValue + binWidth * (double(b) + inBin), h.minValue, h.maxValue);
    }
    below += c;
  }
  return h.maxValue;
}

WindowLevel percentileWindow(const Histogram& h, double lo, double hi) {
  const double a = histogramPercentile(h, lo), b = histogramPercentile(h, hi);
  WindowLevel wl;
  wl.window = std::max(b - a, minWindow(h.maxValue - h.minValue));
  wl.level = 0.5 * (a + b);
  return wl;
}

WindowLevel fullRangeWindow(const Histogram& h) { return percentileWindow(h, 0.0, 1.0); }

WindowLevel autoWindow(const Histogram& h) { return percentileWindow(h, 0.01, 0.99); }

std::vector<NamedWindow> windowPresets(const Histogram& h) {
  return {{"full range", fullRangeWindow(h)},
          {"auto (1-99%)", autoWindow(h)},
          {"0.1-99.9%", percentileWindow(h, 0.001, 0.999)},
          {"5-95%", percentileWindow(h, 0.05, 0.95)}};
}

WindowLevel dragWindowLevel(const WindowLevel& wl, double dx, double dy, double valueRange) {
  const double perPixel = std::max(valueRange, 1e-6) / kDragPixelsPerRange;
  WindowLevel out;
  out.window = std::max(wl.window + dx * perPixel, minWindow(valueRange));
  out.level = wl.level + dy * perPixel;
  return out;
}

}  // namespace seed
