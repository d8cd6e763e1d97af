// SPDX-License-Identifier: MIT
#pragma once
// Progress and cancel for long engine calls. The engine writes `fraction` and polls `cancel`;
// the caller (CLI progress bar, GUI worker) reads and sets them from another thread.
#include <atomic>

namespace seed {

struct Progress {
  std::atomic<double> fraction{0.0};  // 0..1
  std::atomic<bool> cancel{false};
};

// Null-safe helpers for engine code.
inline void reportProgress(Progress* p, double f) {
  if (p) p->fraction.store(f, std::memory_order_relaxed);
}
inline bool cancelled(const Progress* p) { return p && p->cancel.load(std::memory_order_relaxed); }

}  // namespace seed
