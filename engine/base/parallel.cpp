// SPDX-License-Identifier: MIT
#include "engine/base/parallel.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace seed {
namespace {

// The helpers of one calling thread, kept between calls (starting a thread costs 40-80 us, a
// wake-up a few): created by the caller, so they inherit its nice value (the workbench's worker
// runs at nice 5); joined when the caller's thread ends. One call at a time: a parallelFor
// nested inside a body on the same thread finds the pool busy and starts threads of its own.
class HelperPool {
 public:
  ~HelperPool() {
    {
      std::lock_guard lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }
  bool busy() const { return busy_; }
  // Runs job on `helpers` helper threads and on this one; returns when all have returned. Fewer
  // helpers when no more threads can be started (no memory, a thread limit).
  void run(int helpers, const std::function<void()>& job) {
    busy_ = true;
    try {
      while (int(threads_.size()) < helpers) threads_.emplace_back([this, i = int(threads_.size())] { loop(i); });
    } catch (const std::exception&) {
    }
    helpers = std::min(helpers, int(threads_.size()));
    {
      std::lock_guard lock(m_);
      job_ = &job;
      wanted_ = helpers;
      pending_ = helpers;
      ++generation_;
    }
    wake_.notify_all();
    job();
    std::unique_lock lock(m_);
    done_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
    busy_ = false;
  }
  pid_t owner() const { return owner_; }

 private:
  void loop(int index) {
    uint64_t seen = 0;
    std::unique_lock lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      if (index >= wanted_) continue;
      const std::function<void()>* job = job_;
      lock.unlock();
      (*job)();  // noexcept: parallelFor's worker catches everything
      lock.lock();
      if (--pending_ == 0) done_.notify_one();
    }
  }
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void()>* job_ = nullptr;
  uint64_t generation_ = 0;
  int wanted_ = 0, pending_ = 0;
  bool stop_ = false, busy_ = false;
  const pid_t owner_ = ::getpid();
};

// This thread's pool, made on first use. In a forked child the parent's helpers do not exist:
// the copy is left alone (never joined) and the child makes its own.
HelperPool& helperPool() {
  thread_local std::unique_ptr<HelperPool> pool;
  if (pool && pool->owner() != ::getpid()) (void)pool.release();
  if (!pool) pool = std::make_unique<HelperPool>();
  return *pool;
}

}  // namespace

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
  // finishes, then the first exception is rethrown here (a joinable std::thread must never be
  // destroyed: std::terminate, "terminate called without an active exception").
  std::atomic<int64_t> next{0};
  std::mutex failureMutex;
  std::exception_ptr failure;
  const std::function<void()> worker = [&]() noexcept {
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
  HelperPool* pool = nullptr;
  try {
    pool = &helperPool();
  } catch (const std::exception&) {
  }
  if (pool && !pool->busy()) {
    pool->run(threads - 1, worker);
  } else {
    // Nested inside a body on this thread (or no pool): threads for this call only.
    std::vector<std::thread> extra;
    try {
      extra.reserve(threads - 1);
      for (int t = 1; t < threads; ++t) extra.emplace_back(worker);
    } catch (const std::exception&) {
      // No memory or no thread for more workers: the ones started and this thread do all the work.
    }
    worker();
    for (auto& t : extra) t.join();
  }
  if (failure) std::rethrow_exception(failure);
}

}  // namespace seed
