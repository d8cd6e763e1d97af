// SPDX-License-Identifier: MIT
#pragma once
// Overlap of a grown voxel set with a ground-truth mask: Dice, precision, recall. Both are
// per-voxel flags on the same grid (nonzero = inside); the incremental form scores a growth as
// it happens in O(1) per added voxel.
#include <cstdint>
#include <vector>

namespace seed {

struct OverlapScores {
  int64_t grown = 0, truth = 0, truePositive = 0;
  double dice = 0;       // 2 TP / (grown + truth); 1 when both are empty
  double precision = 0;  // TP / grown; 1 when nothing was grown
  double recall = 0;     // TP / truth; 1 when the truth is empty
  bool operator==(const OverlapScores&) const = default;
};
OverlapScores overlapScores(int64_t grown, int64_t truth, int64_t truePositive);

// SEED_CHECKs equal sizes. Cost O(voxels).
OverlapScores scoreMasks(const std::vector<uint8_t>& grown, const std::vector<uint8_t>& truth);

// Scores a set that only grows: add() each new voxel's linear index once. Borrows the truth
// mask, which must outlive it.
class IncrementalOverlap {
 public:
  explicit IncrementalOverlap(const std::vector<uint8_t>& truth);
  void add(uint32_t index) {
    ++grown_;
    truePositive_ += (*truth_)[index] != 0;
  }
  OverlapScores scores() const { return overlapScores(grown_, truthCount_, truePositive_); }

 private:
  const std::vector<uint8_t>* truth_;
  int64_t truthCount_ = 0, grown_ = 0, truePositive_ = 0;
};

}  // namespace seed
