// SPDX-License-Identifier: MIT
#include "engine/grow/growth_player.h"

#include <algorithm>

#include "engine/base/memory_stage.h"

namespace seed {
namespace {

void mergeDirty(DirtyRays& into, const DirtyRays& more) {
  std::vector<uint32_t> merged;
  merged.reserve(into.rays.size() + more.rays.size());
  std::set_union(into.rays.begin(), into.rays.end(), more.rays.begin(), more.rays.end(), std::back_inserter(merged));
  into.rays.swap(merged);
  into.samplesVisited += more.samplesVisited;
  into.samplesChanged += more.samplesChanged;
}

}  // namespace

DirtyRays GrowthPlayer::seek(SampleCache& cache, const std::vector<GrownVoxel>& timeline, const Growth& growth,
                             int64_t step, int threads) {
  MemoryStage stage("checkpoints");  // and the distance updates replayed between them
  step = std::clamp<int64_t>(step, 0, int64_t(timeline.size()));
  DirtyRays dirty;
  if (step < step_) {
    // Back: restore the latest checkpoint at or before `step` (or clear), then replay.
    auto it = std::upper_bound(checkpoints_.begin(), checkpoints_.end(), step,
                               [](int64_t s, const Checkpoint& c) { return s < c.step; });
    if (it == checkpoints_.begin()) {
      dirty = cache.clearDistances(channel_);
      step_ = 0;
    } else {
      --it;
      dirty = cache.restoreDistances(channel_, it->channel);
      step_ = it->step;
    }
  }
  // Far forward over steps seen before: start from the latest checkpoint on the way.
  if (step > step_ && !checkpoints_.empty()) {
    auto it = std::upper_bound(checkpoints_.begin(), checkpoints_.end(), step,
                               [](int64_t s, const Checkpoint& c) { return s < c.step; });
    if (it != checkpoints_.begin() && (--it)->step > step_) {
      DirtyRays restored = cache.restoreDistances(channel_, it->channel);
      mergeDirty(dirty, restored);
      step_ = it->step;
    }
  }
  // Forward in chunks that end on checkpoint boundaries, storing a checkpoint at each.
  while (step_ < step) {
    int64_t next = step;
    if (every_ > 0) next = std::min(step, (step_ / every_ + 1) * every_);
    DistanceUpdates up;
    up.seedling = channel_;
    up.voxels.reserve(size_t(next - step_));
    up.neighbours.reserve(size_t(next - step_));
    // Neighbours among the first `next` voxels clip each update to the voxel's Voronoi cell.
    for (int64_t s = step_; s < next; ++s) {
      const glm::ivec3 v = growth.voxelOf(timeline[s].index);
      uint32_t present = 0;
      for (int n = 0; n < 26; ++n)
        if (growth.grownBefore(v + neighbourOffset(n), next)) present |= uint32_t(1) << n;
      up.voxels.push_back(v);
      up.neighbours.push_back(present);
    }
    mergeDirty(dirty, cache.applyDistances(up, threads));
    step_ = next;
    if (every_ > 0 && step_ % every_ == 0 && (checkpoints_.empty() || checkpoints_.back().step < step_))
      checkpoints_.push_back({step_, cache.distanceChannel(channel_)});
  }
  return dirty;
}

void GrowthPlayer::invalidateAfter(int64_t step) {
  while (!checkpoints_.empty() && checkpoints_.back().step > step) checkpoints_.pop_back();
}

size_t GrowthPlayer::checkpointBytes() const {
  size_t b = 0;
  for (const Checkpoint& c : checkpoints_) b += c.channel.size();
  return b;
}

}  // namespace seed
