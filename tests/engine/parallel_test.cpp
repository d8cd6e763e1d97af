// SPDX-License-Identifier: MIT
#include "engine/base/parallel.h"

#include <atomic>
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

}  // namespace
}  // namespace seed
