// SPDX-License-Identifier: MIT
#pragma once
// Synchronous data-parallel loop: blocks until done. Its helper threads are kept per calling
// thread between calls (and joined when that thread ends). Work is handed out
// in fixed chunks; every index is processed exactly once, so results that depend only on the
// index are bit-identical for any thread count.
#include <cstdint>
#include <functional>

namespace seed {

// Threads to use when the caller says 0: std::thread::hardware_concurrency(), at least 1.
int defaultThreadCount();

// Calls body(begin, end) on disjoint chunks [begin, end) covering [0, count), chunk <= grain.
// threads <= 0 means defaultThreadCount(). body must be thread-safe across chunks.
void parallelFor(int64_t count, int threads, int64_t grain,
                 const std::function<void(int64_t begin, int64_t end)>& body);

}  // namespace seed
