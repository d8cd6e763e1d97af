// SPDX-License-Identifier: MIT
#include "engine/base/parallel.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <mutex>
#include <new>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

// ThreadSanitizer kills a child that starts threads after a multi-threaded fork (its
// die_after_fork), which is what the fork test does.
#if defined(__SANITIZE_THREAD__)
#define SEED_UNDER_TSAN 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define SEED_UNDER_TSAN 1
#endif
#endif

namespace seed {
namespace {

TEST(ParallelFor, VisitsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 3, 8}) {
    for (int64_t count : {0, 1, 7, 1000}) {
      std::vector<std::atomic<int>> hits(count);
      parallelFor(count, threads, 13, [&](int64_t b, int64_t e) {
        ASSERT_LE(e - b, 13);
        for (int64_t i = b; i < e; ++i) hits[i].fetch_add(1);
      });
      for (int64_t i = 0; i < count; ++i) EXPECT_EQ(hits[i].load(), 1) << threads << " " << i;
    }
  }
}

TEST(ParallelFor, NonPositiveGrainAndThreadsAreClamped) {
  std::atomic<int64_t> sum{0};
  parallelFor(100, 0, 0, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i) sum += i;
  });
  EXPECT_EQ(sum.load(), 4950);
}

TEST(ParallelFor, AnExceptionInAnyChunkReachesTheCallerAfterEveryThreadJoined) {
  // Under a memory limit a chunk's allocation throws; before, the pool's joinable threads were
  // destroyed during unwinding and the process died in std::terminate.
  for (int threads : {1, 2, 4}) {
    for (int64_t failing : {int64_t(0), int64_t(57), int64_t(99)}) {
      SCOPED_TRACE(std::to_string(threads) + " threads, failing chunk at " + std::to_string(failing));
      std::atomic<int> running{0};
      EXPECT_THROW(parallelFor(100, threads, 1,
                               [&](int64_t b, int64_t) {
                                 running.fetch_add(1);
                                 if (b == failing) throw std::bad_alloc();
                                 running.fetch_sub(1);
                               }),
                   std::bad_alloc);
      EXPECT_EQ(running.load(), 1);  // only the failed chunk never finished: all others ran to their end
    }
  }
}

TEST(ParallelFor, HelpersAreKeptBetweenCallsOfOneThread) {
  // The same helper threads serve every call from this thread (no thread start per call).
  auto threadsOf = [](int threads) {
    std::mutex m;
    std::set<std::thread::id> ids;
    parallelFor(64, threads, 1, [&](int64_t, int64_t) {
      std::this_thread::sleep_for(std::chrono::microseconds(200));  // every thread gets chunks
      std::lock_guard lock(m);
      ids.insert(std::this_thread::get_id());
    });
    return ids;
  };
  const auto first = threadsOf(3), second = threadsOf(3), fewer = threadsOf(2);
  EXPECT_EQ(first.size(), 3u);
  EXPECT_EQ(first, second);
  for (const auto& id : fewer) EXPECT_TRUE(first.count(id)) << "a call with fewer threads starts none";
}

TEST(ParallelFor, NestedCallsOnEveryThreadFinish) {
  // A body that calls parallelFor itself (on the calling thread, whose pool is busy, and on a
  // helper, which gets a pool of its own) visits every inner index once.
  std::vector<std::atomic<int>> hits(40 * 30);
  parallelFor(40, 3, 1, [&](int64_t b, int64_t e) {
    for (int64_t i = b; i < e; ++i)
      parallelFor(30, 2, 4, [&](int64_t b2, int64_t e2) {
        for (int64_t j = b2; j < e2; ++j) hits[size_t(i * 30 + j)].fetch_add(1);
      });
  });
  for (size_t i = 0; i < hits.size(); ++i) EXPECT_EQ(hits[i].load(), 1) << i;
}

TEST(ParallelFor, AForkedChildStartsItsOwnHelpers) {
  // The parent's helpers do not exist in a child (the volume reader forks): the child's call
  // must not wait for them.
#ifdef SEED_UNDER_TSAN
  GTEST_SKIP() << "ThreadSanitizer's die_after_fork ends a child that starts threads";
#endif
  std::atomic<int64_t> sum{0};
  parallelFor(100, 2, 1, [&](int64_t b, int64_t) { sum += b; });
  ASSERT_EQ(sum.load(), 4950);
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    std::atomic<int64_t> s{0};
    parallelFor(100, 2, 1, [&](int64_t b, int64_t) { s += b; });
    ::_exit(s.load() == 4950 ? 0 : 1);
  }
  int status = 0;
  pid_t reaped = 0;
  for (int waited = 0; waited < 100 && (reaped = ::waitpid(child, &status, WNOHANG)) == 0; ++waited)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (reaped != child) {
    ::kill(child, SIGKILL);
    ::waitpid(child, &status, 0);
    FAIL() << "the child's parallelFor hung for 5 s (waiting for the parent's helpers?)";
  }
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "the child's sum was wrong";
}

TEST(ParallelFor, ThreadsThatEndJoinTheirHelpers) {
  // Many short-lived callers, each with its own pool: no helper outlives its caller.
  auto threadCount = [] {
    int n = 0;
    for (const auto& e : std::filesystem::directory_iterator("/proc/self/task")) n += e.is_directory();
    return n;
  };
  parallelFor(8, 2, 1, [](int64_t, int64_t) {});  // this thread's own helper, kept
  const int before = threadCount();
  std::atomic<int> total{0};
  for (int i = 0; i < 200; ++i) {
    std::thread t([&] { parallelFor(8, 2, 1, [&](int64_t, int64_t) { total.fetch_add(1); }); });
    t.join();
  }
  EXPECT_EQ(total.load(), 1600);
  EXPECT_EQ(threadCount(), before);
}

}  // namespace
}  // namespace seed
