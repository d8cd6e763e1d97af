// SPDX-License-Identifier: MIT
#pragma once
// Window/level: the grey mapping of the 2-D slice views and the picker's slice. The window is the
// value range shown from black to white, the level its centre, both in the volume's value units.
// Presets and the automatic choice at load come from the volume's 256-bin histogram.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/io/volume.h"

namespace seed {

struct WindowLevel {
  double window = 1.0;  // > 0, value units
  double level = 0.5;   // value units
  bool operator==(const WindowLevel&) const = default;
  double lowest() const { return level - 0.5 * window; }   // shown black, and all below it
  double highest() const { return level + 0.5 * window; }  // shown white, and all above it
};

// Grey 0..255 of `value`: 0 at or below lowest(), 255 at or above highest(), linear between,
// rounded to nearest. A non-finite value is 0. Cheap: one multiply-add per call.
uint8_t windowedGrey(double value, const WindowLevel& wl);

// The value below which `fraction` (clamped to [0, 1]) of the finite voxels lie, from the
// histogram with counts spread evenly across each bin: exact to within one bin width
// ((max - min) / 256). {min, max} for fraction 0 and 1; min when the histogram is empty.
double histogramPercentile(const Histogram& histogram, double fraction);

// The window spanning the values between two percentiles (fractions, lo < hi). A window that
// would be narrower than kMinWindowFraction of the value range (or 1e-6 for a constant volume)
// is widened to it, so the mapping stays defined.
inline constexpr double kMinWindowFraction = 1e-3;
WindowLevel percentileWindow(const Histogram& histogram, double lo, double hi);
// The window spanning the whole finite value range [min, max].
WindowLevel fullRangeWindow(const Histogram& histogram);
// What a volume is shown with when it is opened: percentileWindow 1 % to 99 %.
WindowLevel autoWindow(const Histogram& histogram);

struct NamedWindow {
  std::string name;
  WindowLevel wl;
};
// The presets the slice views offer, in menu order: "full range", "auto (1-99%)",
// "0.1-99.9%", "5-95%".
std::vector<NamedWindow> windowPresets(const Histogram& histogram);

// The right-drag of a slice view (as ITK-SNAP): moving right by dx pixels widens the window by
// dx * valueRange / kDragPixelsPerRange, moving up (dy < 0) lowers the level by the same measure
// (the image brightens). The window never falls below the minimum above. valueRange = max - min.
inline constexpr double kDragPixelsPerRange = 400.0;
WindowLevel dragWindowLevel(const WindowLevel& wl, double dxPixels, double dyPixels, double valueRange);

}  // namespace seed
