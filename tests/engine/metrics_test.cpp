// SPDX-License-Identifier: MIT
#include "engine/grow/metrics.h"

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(Metrics, HandMadeMasks) {
  // truth {0,1,2,3}, grown {2,3,4}: TP 2, Dice 2*2/(3+4) = 4/7, precision 2/3, recall 2/4.
  const std::vector<uint8_t> truth = {1, 1, 1, 1, 0, 0, 0, 0};
  const std::vector<uint8_t> grown = {0, 0, 1, 1, 3, 0, 0, 0};  // any nonzero label counts
  const OverlapScores s = scoreMasks(grown, truth);
  EXPECT_EQ(s.grown, 3);
  EXPECT_EQ(s.truth, 4);
  EXPECT_EQ(s.truePositive, 2);
  EXPECT_DOUBLE_EQ(s.dice, 4.0 / 7.0);
  EXPECT_DOUBLE_EQ(s.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(s.recall, 0.5);
}

TEST(Metrics, IdenticalDisjointAndEmpty) {
  const std::vector<uint8_t> a = {1, 0, 1, 0}, b = {0, 1, 0, 1}, none(4, 0);
  EXPECT_DOUBLE_EQ(scoreMasks(a, a).dice, 1.0);
  EXPECT_DOUBLE_EQ(scoreMasks(a, b).dice, 0.0);
  EXPECT_DOUBLE_EQ(scoreMasks(a, b).precision, 0.0);
  EXPECT_DOUBLE_EQ(scoreMasks(none, none).dice, 1.0) << "nothing to find, nothing found";
  EXPECT_DOUBLE_EQ(scoreMasks(none, a).precision, 1.0);
  EXPECT_DOUBLE_EQ(scoreMasks(none, a).recall, 0.0);
}

TEST(Metrics, IncrementalEqualsFromScratchAfterEachVoxel) {
  std::vector<uint8_t> truth(64);
  for (size_t i = 0; i < truth.size(); ++i) truth[i] = (i * 7 + 3) % 5 < 2;
  IncrementalOverlap inc(truth);
  std::vector<uint8_t> grown(64, 0);
  for (uint32_t k = 0; k < 40; ++k) {
    const uint32_t index = (k * 13) % 64;  // 13 is coprime with 64: no repeats
    inc.add(index);
    grown[index] = 1;
    ASSERT_EQ(inc.scores(), scoreMasks(grown, truth)) << "after " << k + 1 << " voxels";
  }
}

}  // namespace
}  // namespace seed
