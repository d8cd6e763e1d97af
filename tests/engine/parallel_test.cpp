// SPDX-License-Identifier: MIT
#include "engine/base/parallel.h"

#include <atomic>
#include <new>
#include <string>
#include <vector>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace seed
