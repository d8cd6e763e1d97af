// SPDX-License-Identifier: MIT
#include "engine/grow/metrics.h"

#include "engine/base/check.h"

namespace seed {

OverlapScores overlapScores(int64_t grown, int64_t truth, int64_t truePositive) {
  OverlapScores s;
  s.grown = grown;
  s.truth = truth;
  s.truePositive = truePositive;
  s.dice = grown + truth == 0 ? 1.0 : 2.0 * double(truePositive) / double(grown + truth);
  s.precision = grown == 0 ? 1.0 : double(truePositive) / double(grown);
  s.recall = truth == 0 ? 1.0 : double(truePositive) / double(truth);
  return s;
}

OverlapScores scoreMasks(const std::vector<uint8_t>& grown, const std::vector<uint8_t>& truth) {
  SEED_CHECK_EQ(grown.size(), truth.size());
  int64_t g = 0, t = 0, tp = 0;
  for (size_t i = 0; i < grown.size(); ++i) {
    const bool a = grown[i] != 0, b = truth[i] != 0;
    g += a;
    t += b;
    tp += a && b;
  }
  return overlapScores(g, t, tp);
}

IncrementalOverlap::IncrementalOverlap(const std::vector<uint8_t>& truth) : truth_(&truth) {
  for (uint8_t v : truth) truthCount_ += v != 0;
}

}  // namespace seed
