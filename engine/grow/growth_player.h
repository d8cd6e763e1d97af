// SPDX-License-Identifier: MIT
#pragma once
// Plays a seedling's growth timeline into one distance channel of a SampleCache: forward steps
// apply only the new voxels (Z-buffer-like min), backward jumps restore the nearest checkpoint
// at or before the target and re-apply from there, so any step k shows exactly the distances of
// the first k voxels. Data flow: Growth timeline -> DistanceUpdates -> cache -> DirtyRays.
#include <cstdint>
#include <vector>

#include "engine/grow/growth.h"
#include "engine/render/sample_cache.h"

namespace seed {

class GrowthPlayer {
 public:
  // checkpointEvery: steps between stored snapshots of the channel (each costs one byte per
  // kept sample); 0 = no checkpoints (backward jumps replay from step 0).
  GrowthPlayer(int channel, int64_t checkpointEvery = 2000) : channel_(channel), every_(checkpointEvery) {}

  // Brings the cache's channel to step `step` of `timeline` (clamped to [0, timeline.size()]),
  // `growth`'s timeline. Updates pass each voxel's neighbours (DistanceUpdates::neighbours), so a
  // dense seedling costs what changes on its surface.
  // Returns the rays whose samples changed. Cost: forward O(samples near the new voxels), or a
  // restore when a checkpoint lies on the way; backward O(kept samples) for the restore + the
  // replay of at most checkpointEvery voxels.
  DirtyRays seek(SampleCache& cache, const std::vector<GrownVoxel>& timeline, const Growth& growth, int64_t step,
                 int threads = 0);
  int64_t step() const { return step_; }
  // Forgets checkpoints past `step` (after Growth::truncate); the channel is left as it is.
  void invalidateAfter(int64_t step);
  size_t checkpointBytes() const;

 private:
  int channel_;
  int64_t every_;
  int64_t step_ = 0;
  struct Checkpoint {
    int64_t step;
    std::vector<uint8_t> channel;
  };
  std::vector<Checkpoint> checkpoints_;  // ascending steps
};

}  // namespace seed
