// SPDX-License-Identifier: MIT
#pragma once
// Cost as the work grows: cache build, re-composite, distance updates and growth against image
// size, volume size and seedling size on the vessel phantom, with fitted growth exponents and the
// peak resident memory of each configuration (Linux: VmHWM, reset through /proc/self/clear_refs).
#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/progress.h"
#include "engine/base/result.h"

namespace seed {

struct ScalingOptions {
  std::vector<int> imageSizes{128, 256, 512, 1024, 2048};      // at volumeSize
  std::vector<int> volumeSizes{64, 128, 256, 512};             // phantom edge, at imageSize
                                                               // (`scaling --large` adds 1024)
  std::vector<int64_t> seedlingSizes{1000, 2000, 4000, 8000};  // voxels, phantom 128, imageSize
  int imageSize = 512;
  int volumeSize = 128;
  int repeats = 3;
  int threads = 0;
  Progress* progress = nullptr;  // moves by one configuration at a time (may be null)
};

struct ScalingPoint {
  std::string sweep;  // "image", "volume", "seedling"
  double x = 0;       // image edge (px), volume edge (voxels), seedling voxels
  int64_t samplesKept = 0;
  double buildMs = 0;      // sampler + cache build (image, volume sweeps)
  double recomposeMs = 0;  // full re-composite, median
  double growMs = 0;       // seedling sweep: growth to x voxels
  double distanceMs = 0;   // seedling sweep: distance updates for x voxels
  double peakMiB = -1;     // peak resident memory during this configuration; -1 if unknown
  // Image and volume sweeps, per stage (-1 if unknown): the peak while the phantom is made, while
  // the sampler and cache are built (the volume already loaded), and while it re-composites.
  double loadMs = 0;
  double peakLoadMiB = -1, peakBuildMiB = -1, peakCompositeMiB = -1;
};

struct ScalingReport {
  std::vector<ScalingPoint> points;
  std::vector<std::string> fits;  // "recompose ~ image^1.98", ...
};

Result<ScalingReport> measureScaling(const ScalingOptions& options);
// DIR/scaling.md, scaling.csv and one log-log plot per sweep.
Status writeScalingReport(const ScalingReport& report, const std::filesystem::path& dir);

}  // namespace seed
