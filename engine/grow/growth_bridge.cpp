// SPDX-License-Identifier: MIT
// Gap bridging (GrowthSettings::gapVoxels > 0): crossing short runs of ineligible voxels, such as
// a signal dropout across a vessel, and filling the voxels the crossing encloses. Beyond the
// paper; off by default. Deterministic: every step visits neighbours in a fixed order.
// Dropout slabs (whole slices without signal, as at the slab boundaries of multi-slab MRA) are
// found once per settings; inside one the fill needs a single enclosing line across the slab.
#include <algorithm>
#include <cmath>

#include "engine/grow/growth.h"

namespace seed {

void Growth::resetBridges() {
  via_.clear();
  pending_.clear();
  pendingHead_ = 0;
  explore_.clear();
  if (settings_.gapVoxels == 0) {
    std::vector<uint8_t>().swap(gapDepth_);
    return;
  }
  // The padding (kRejected) holds depth 1, the least a gap voxel can have: never explored.
  gapDepth_.resize(state_.size());
  for (size_t i = 0; i < state_.size(); ++i) gapDepth_[i] = state_[i] == kRejected ? 1 : 0;
}

void Growth::detectSlabs() {
  slabs_.clear();
  for (auto& a : inSlab_) a.clear();
  if (settings_.gapVoxels == 0) return;
  // Eligible voxels per slice along each axis: one pass over the volume.
  std::vector<int64_t> count[3] = {std::vector<int64_t>(size_t(dims_.x)), std::vector<int64_t>(size_t(dims_.y)),
                                   std::vector<int64_t>(size_t(dims_.z))};
  int64_t index = 0;
  for (int z = 0; z < dims_.z; ++z)
    for (int y = 0; y < dims_.y; ++y)
      for (int x = 0; x < dims_.x; ++x, ++index)
        if (priorityOf(index, {x, y, z}) >= settings_.eligibility) {
          ++count[0][size_t(x)];
          ++count[1][size_t(y)];
          ++count[2][size_t(z)];
        }
  constexpr int64_t kBeside = 8;     // the fewer of the two slices beside a run holds at least this
  constexpr int64_t kDipRatio = 10;  // ... and at least this many times the run's fullest slice
  for (int a = 0; a < 3; ++a) {
    const std::vector<int64_t>& c = count[a];
    const int n = int(c.size());
    inSlab_[a].assign(size_t(n), 0);
    for (int first = 1; first < n - 1; ++first) {
      if (inSlab_[a][size_t(first)]) continue;
      int64_t fullest = 0;
      for (int last = first; last < n - 1 && last - first < settings_.gapVoxels; ++last) {
        fullest = std::max(fullest, c[size_t(last)]);
        const int64_t beside = std::min(c[size_t(first - 1)], c[size_t(last + 1)]);
        if (beside < kBeside || fullest * kDipRatio > beside) continue;
        slabs_.push_back({a, first, last});
        for (int q = first; q <= last; ++q) inSlab_[a][size_t(q)] = 1;
        break;
      }
    }
  }
}

// `index` (padded position `padded`) is ineligible and `depth` ineligible voxels from the grown
// set along a path through `parent`. Its neighbours are explored: an eligible one is queued as a
// bridge target (remembering the way back), an ineligible one is one voxel deeper into the gap
// while that stays within gapVoxels.
void Growth::markGap(int64_t padded, uint32_t index, int depth, uint32_t parent) {
  // NaN/Inf voxels are never grown, so never crossed either.
  auto finite = [&](uint32_t i) { return !checkFinite_ || std::isfinite(sampler_->volume().at(int64_t(i))); };
  if (!finite(index)) return;
  gapDepth_[padded] = uint8_t(depth);
  via_[index] = parent;
  explore_.push_back({index, depth});
  while (!explore_.empty()) {
    const auto [g, d] = explore_.back();
    explore_.pop_back();
    const glm::ivec3 v = voxelOf(g);
    const int64_t p = paddedOf(v);
    if (gapDepth_[p] != d) continue;  // reached by a shorter way since it was stacked
    for (int n = 0; n < 26; ++n) {
      const int64_t q = p + paddedOffsets_[n];
      const uint32_t w = uint32_t(int64_t(g) + offsets_[n]);
      if (state_[q] == kUnseen) {
        consider(q, int64_t(w), v + steps_[n]);
        if (state_[q] == kQueued) {
          via_[w] = g;  // a bridge target: growing it grows the gap voxels back to the seedling
          continue;
        }
      }
      if (d + 1 > settings_.gapVoxels || state_[q] != kRejected) continue;
      if ((gapDepth_[q] != 0 && gapDepth_[q] <= d + 1) || !finite(w)) continue;
      gapDepth_[q] = uint8_t(d + 1);
      via_[w] = g;
      explore_.push_back({w, d + 1});
    }
  }
}

// Called with the queue's next voxel. If it was reached only through a gap (no grown
// neighbour), the gap voxels back to the seedling go to pending_ first, then the voxel itself.
// Gap and filled voxels carry the priority of the voxel that brought them in, so the timeline's
// priorities (and leak control, which follows them) describe the front, not the dropout.
bool Growth::queueBridge(uint32_t index, float priority) {
  const auto it = via_.find(index);
  if (it == via_.end()) return false;
  const glm::ivec3 v = voxelOf(index);
  const int64_t p = paddedOf(v);
  for (int n = 0; n < 26; ++n)
    if (state_[p + paddedOffsets_[n]] == kGrown) return false;  // reachable directly by now
  uint32_t chain[8];
  int length = 0;
  for (uint32_t c = it->second; length < 8;) {
    const int64_t pc = paddedOf(voxelOf(c));
    if (state_[pc] != kRejected) break;  // grown, or already pending
    chain[length++] = c;
    const auto next = via_.find(c);
    if (next == via_.end()) break;
    c = next->second;
  }
  for (int k = length - 1; k >= 0; --k) {
    const glm::ivec3 c = voxelOf(chain[k]);
    state_[paddedOf(c)] = kQueued;
    pending_.push_back({chain[k], priority});
  }
  pending_.push_back({index, priority});
  return true;
}

// Whether the ineligible `voxel` is filled: grown voxels lie on both sides of it, at most
// gapVoxels + 1 steps apart in all, along at least gapFillLines of the 13 lines through it (one
// per pair of opposite neighbour steps), or along one line that crosses a dropout slab holding it.
bool Growth::fillable(glm::ivec3 voxel) const {
  const int reach = settings_.gapVoxels + 1;
  auto inside = [&](glm::ivec3 q) {
    return q.x >= 0 && q.y >= 0 && q.z >= 0 && q.x < dims_.x && q.y < dims_.y && q.z < dims_.z;
  };
  // Steps to the first grown voxel along `step`, 0 if none within reach.
  auto firstGrown = [&](glm::ivec3 step) {
    for (int s = 1; s <= reach; ++s) {
      const glm::ivec3 q = voxel + step * s;
      if (!inside(q)) return 0;
      if (state_[paddedOf(q)] == kGrown) return s;
    }
    return 0;
  };
  bool slab[3] = {false, false, false};
  for (int a = 0; a < 3; ++a) slab[a] = !inSlab_[a].empty() && inSlab_[a][size_t(voxel[a])];
  int lines = 0;
  for (int n = 0; n < 13; ++n) {  // steps_[n] and steps_[25 - n] are opposite
    const int forward = firstGrown(steps_[n]);
    if (forward == 0) continue;
    const int back = firstGrown(steps_[25 - n]);
    if (back == 0 || forward + back > reach + 1) continue;
    const glm::ivec3 d = steps_[n];
    if ((slab[0] && d.x != 0) || (slab[1] && d.y != 0) || (slab[2] && d.z != 0)) return true;
    if (++lines >= settings_.gapFillLines) return true;
  }
  return false;
}

// After `index` grew: the ineligible voxels between it and another grown voxel (at most
// gapVoxels in a row, along any of the 26 directions) are grown next if fillable.
void Growth::fillAround(uint32_t index, float priority) {
  const glm::ivec3 v = voxelOf(index);
  const int reach = settings_.gapVoxels + 1;
  for (int n = 0; n < 26; ++n) {
    int grownAt = 0;
    for (int s = 1; s <= reach; ++s) {
      const glm::ivec3 q = v + steps_[n] * s;
      if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= dims_.x || q.y >= dims_.y || q.z >= dims_.z) break;
      const uint8_t st = state_[paddedOf(q)];
      if (st == kGrown) grownAt = s;
      if (st != kRejected) break;
    }
    for (int s = 1; s < grownAt; ++s) {
      const glm::ivec3 c = v + steps_[n] * s;
      const int64_t pc = paddedOf(c);
      if (state_[pc] != kRejected || !fillable(c)) continue;
      if (checkFinite_ && !std::isfinite(sampler_->volume().at((int64_t(c.z) * dims_.y + c.y) * dims_.x + c.x)))
        continue;  // NaN/Inf voxels are never grown
      state_[pc] = kQueued;
      const int64_t ci = (int64_t(c.z) * dims_.y + c.y) * dims_.x + c.x;
      pending_.push_back({uint32_t(ci), priority});
    }
  }
}

}  // namespace seed
