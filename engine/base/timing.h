// SPDX-License-Identifier: MIT
#pragma once
// Wall-clock helpers for benchmarks and reports: medians, never single times.
#include <algorithm>
#include <chrono>
#include <vector>

namespace seed {

using Clock = std::chrono::steady_clock;

inline double msSince(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

// Median of v (mean of the middle two for an even count); 0 for an empty v.
inline double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Median wall time in ms of `runs` (>= 1) calls of f.
template <typename F>
double medianMs(int runs, F&& f) {
  std::vector<double> times;
  for (int i = 0; i < std::max(1, runs); ++i) {
    const auto start = Clock::now();
    f();
    times.push_back(msSince(start));
  }
  return median(times);
}

}  // namespace seed
