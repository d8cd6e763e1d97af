// SPDX-License-Identifier: MIT
#pragma once
// Progress and cancel for long engine calls. The engine writes `fraction` and polls `cancel`;
// the caller (CLI progress bar, GUI worker) reads and sets them from another thread.
#include <atomic>

namespace seed {

struct Progress {
  std::atomic<double> fraction{0.0};  // 0..1
  std::atomic<bool> cancel{false};
  // A part of a bigger job: each report f also moves `parent` to lo + f * (hi - lo), and the
  // parent's cancel cancels this one. Set by the constructor below; the parent must outlive it.
  Progress* parent = nullptr;
  double lo = 0.0, hi = 1.0;

  Progress() = default;
  Progress(Progress* parentProgress, double from, double to) : parent(parentProgress), lo(from), hi(to) {}
};

// Null-safe helpers for engine code.
inline void reportProgress(Progress* p, double f) {
  for (; p; f = p->lo + f * (p->hi - p->lo), p = p->parent) p->fraction.store(f, std::memory_order_relaxed);
}
inline bool cancelled(const Progress* p) {
  for (; p; p = p->parent)
    if (p->cancel.load(std::memory_order_relaxed)) return true;
  return false;
}

}  // namespace seed
