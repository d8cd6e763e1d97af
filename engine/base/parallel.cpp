// SPDX-License-Identifier: MIT
#include "engine/base/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace seed {

int defaultThreadCount() { return std::max(1u, std::thread::hardware_concurrency()); }

void parallelFor(int64_t count, int threads, int64_t grain, const std::function<void(int64_t, int64_t)>& body) {
  if (count <= 0) return;
  grain = std::max<int64_t>(1, grain);
  if (threads <= 0) threads = defaultThreadCount();
  const int64_t chunks = (count + grain - 1) / grain;
  threads = static_cast<int>(std::min<int64_t>(threads, chunks));
  if (threads <= 1) {
    for (int64_t c = 0; c < chunks; ++c) body(c * grain, std::min(count, (c + 1) * grain));
    return;
  }
  // An exception in any chunk (bad_alloc under a memory limit) stops the hand-out, every thread
  // is joined, then the first exception is rethrown here: a joinable std::thread must never be
  // destroyed (std::terminate, "terminate called without an active exception").
  std::atomic<int64_t> next{0};
  std::mutex failureMutex;
  std::exception_ptr failure;
  auto worker = [&]() noexcept {
    try {
      for (;;) {
        const int64_t c = next.fetch_add(1, std::memory_order_relaxed);
        if (c >= chunks) return;
        body(c * grain, std::min(count, (c + 1) * grain));
      }
    } catch (...) {
      next.store(chunks, std::memory_order_relaxed);
      std::lock_guard lock(failureMutex);
      if (!failure) failure = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  try {
    pool.reserve(threads - 1);
    for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  } catch (const std::exception&) {
    // No memory or no thread for more workers: the ones started and this thread do all the work.
  }
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace seed
