// SPDX-License-Identifier: MIT
#pragma once
// Error against run time for every shortcut the renderer takes (issue: evidence behind every
// figure). Ground truth: the reference caster in float, no cache, early termination off, at a
// step 8x finer than the session's. Each knob is varied alone from the session's defaults.
//
// The Pareto choice of the step: errors here fall about as fast as time rises (first order), so
// the front has no knee of its own and the choice needs targets. Walking the error/time front from
// the fastest setting, the next finer one is taken while refining pays:
// - its re-composite with the session's slowest transfer function fits the frame budget
//   (30 frames/s; the current default gets 20% slack, so that timing noise at the budget does
//   not flip the choice from run to run);
// - the current image is still visibly wrong: RMSE above the quantum of an 8-bit display,
//   1/(255 sqrt 12);
// - the error falls by at least a third (first order halves it; less means a floor, e.g. the
//   cache's 8-bit channels, has been reached).
// Where the current default is as good to the eye (no visible error beyond the choice's) and
// within 20% of the choice's time, it stays: near-equal times must not flip it run to run.
// Shortcuts with a threshold (early termination) or a width (quantization bits) are chosen as the
// cheapest whose own error stays under that display quantum.
#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/progress.h"
#include "engine/base/result.h"
#include "engine/scene/session.h"

namespace seed {

struct AccuracyOptions {
  int width = 192, height = 192;  // image size for every measurement (the session's is replaced)
  int repeats = 3;                // timings are medians over this many runs
  int threads = 0;
  double frameBudgetMs = 1000.0 / 30;  // the step's re-composite must fit this (see above)
  Progress* progress = nullptr;        // fraction of the measurements done; cancel stops early
};

// RMSE of rounding to an 8-bit display, 1/(255 sqrt 12): errors below it cannot be seen.
inline constexpr double kDisplayQuantumRmse = 0.0011320593513522075;
inline constexpr double kMinGain = 1.5;             // error ratio a finer step must buy
inline constexpr double kDefaultBudgetSlack = 1.2;  // the current default's frame budget factor

struct AccuracyPoint {
  std::string knob;     // "step (reference)", "step (cache)", "value bits", ...
  std::string setting;  // "0.5", "8", "on", ...
  double x = 0;         // numeric setting (step in voxels, bits, 1/0 for on/off)
  double timeMs = 0;    // median time of what this setting costs interactively
  double rmse = 0, psnrDb = 0, maxAbs = 0;
  bool isDefault = false;
  double worstMs = 0;  // the slowest of the session's transfer functions (0: as timeMs)
};

struct AccuracyReport {
  std::string scene;
  std::vector<AccuracyPoint> points;
  double stepOrderReference = 0;  // fitted convergence order of the reference in the step
  double stepOrderCache = 0;
  std::vector<std::string> notes;  // Pareto statements and caveats, one sentence each
  std::string paretoStep;          // the Pareto choice of the cache step ("0.5"), see above
  std::string paretoEarlyTermination;
};

// Index into `points` of the Pareto choice (rule above) among those with knob == `knob`, or -1
// when there are none. With nothing inside the budget, the fastest setting on the front.
int paretoChoice(const std::vector<AccuracyPoint>& points, const std::string& knob, double frameBudgetMs,
                 double invisibleRmse = kDisplayQuantumRmse);

Result<AccuracyReport> measureAccuracy(const LoadedSession& session, const std::string& scene,
                                       const AccuracyOptions& options = {});

// DIR/accuracy.md, DIR/accuracy.csv, DIR/error_vs_time.png (log-log, one curve per knob, the
// default marked), DIR/error_vs_bits.png. Written to temporary names and renamed.
Status writeAccuracyReport(const AccuracyReport& report, const std::filesystem::path& dir);

}  // namespace seed
