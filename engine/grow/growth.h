// SPDX-License-Identifier: MIT
#pragma once
// Seedling growth (paper section 4) as a reversible timeline: a priority queue over the 26
// neighbours grows a voxel set from a seed, highest priority first; the order is recorded so the
// caller can scrub back to any step and continue from there with other settings.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/grow/priority.h"
#include "engine/render/matte.h"
#include "engine/render/sampler.h"

namespace seed {

struct GrowthSettings {
  glm::ivec3 seedVoxel{0};          // 0-based voxel index inside the volume, else Growth::create errs
  PriorityWeights weights;          // >= 0, finite, sum > 0
  TargetMaterial material;          // for the classification term
  float positionFalloffMm = 50.0f;  // position term max(0, 1 - d / falloff); > 0 if weighted
  float eligibility = 0.5f;         // a voxel is queued only if its priority >= this (paper)
  bool useValueRange = false;       // ... and, if set, its value lies in [rangeLo, rangeHi]
  float rangeLo = 0, rangeHi = 0;
  int64_t maxVoxels = 0;       // timeline length budget; 0 = no limit
  float priorityFloor = 0.0f;  // stop when the best queued priority is below this
  // A session's "seedRas" (RAS mm) until the volume is known: resolveRasPositions
  // (engine/scene/session.h) rounds it to seedVoxel and clears it.
  std::optional<glm::vec3> seedRas;
  bool operator==(const GrowthSettings&) const = default;
};

// Settings a seedling grew with before its current ones: used until the timeline held
// untilVoxels voxels (ascending over a seedling's history).
struct GrowthSegment {
  int64_t untilVoxels = 0;
  GrowthSettings growth;
  bool operator==(const GrowthSegment&) const = default;
};

// One seedling of a session: how it grows, how its matte shows it (engine/render/matte.h) and
// where its timeline stands. Re-growing history then `growth` up to shownVoxels gives the same
// voxels in the same order (growth is deterministic), so a saved session re-opens to its image.
// A label map (NIfTI or NRRD, e.g. a Slicer or ITK-SNAP segmentation export) whose voxels become
// a seedling's first timeline steps, matched to the volume in world space (engine/io/mask_io.h).
// JSON "fromMask": {"file", "label"}; a relative file resolves against the session's folder.
struct SeedlingImport {
  std::string file;
  int label = -1;  // >= 0: only voxels of this value; -1: every voxel > 0.5
  bool operator==(const SeedlingImport&) const = default;
};

struct Seedling {
  GrowthSettings growth;  // the current settings: growing on uses them
  SeedlingMatte matte;
  // Imported voxels come first on the timeline and are always shown (shownVoxels >= their count
  // once a Scene has read them). With matte mn 1, mx 0 the seedling is a mask cut-away.
  std::optional<SeedlingImport> fromMask;
  int64_t shownVoxels = 0;             // timeline position: voxels grown and shown, >= 0
  std::vector<GrowthSegment> history;  // earlier settings, oldest first
  bool operator==(const Seedling&) const = default;
};

struct GrownVoxel {
  uint32_t index = 0;  // linear voxel index (x fastest)
  float priority = 0;  // in [0, 1]
  bool operator==(const GrownVoxel&) const = default;
};

enum class GrowthStop : uint8_t {
  None,        // can still grow
  Exhausted,   // the queue is empty
  Budget,      // size() == maxVoxels
  BelowFloor,  // the best queued voxel is below priorityFloor
};
const char* growthStopName(GrowthStop s);

// Move-only owner of the visited flags (1 byte per voxel of the grid padded by one voxel, so the
// 26-neighbour loop has no bounds checks), the heap (8 bytes per queued voxel; each voxel is
// queued at most once, so <= 8 bytes * voxels) and the timeline (8 bytes per grown voxel).
// Order: highest priority first; equal priorities -> smaller linear index first. Priorities are
// a pure function of the voxel, so the order is fully deterministic. Borrows the sampler and
// vesselness field, which must outlive it. Not thread-safe: one thread drives it.
class Growth {
 public:
  // Errors: seed outside the volume, bad weights/falloff, volume over 2^32 voxels, vesselness
  // weighted but missing or on another grid.
  static Result<Growth> create(const Sampler& sampler, const PriorityField* vesselness, const GrowthSettings& settings);
  Growth(Growth&&) = default;
  Growth& operator=(Growth&&) = default;
  Growth(const Growth&) = delete;

  // Grows up to n more voxels (n >= 0) and returns them in order. Stops early at a stop
  // condition (see stop()). Cost ~O(26 log Q) per voxel; no per-voxel allocation.
  std::vector<GrownVoxel> advance(int64_t n);
  GrowthStop stop() const { return stop_; }
  bool finished() const { return stop_ != GrowthStop::None; }

  int64_t size() const { return int64_t(timeline_.size()); }
  GrownVoxel voxelAt(int64_t step) const;  // 0 <= step < size()
  glm::ivec3 voxelOf(uint32_t index) const;
  const std::vector<GrownVoxel>& timeline() const { return timeline_; }
  int64_t queueSize() const { return int64_t(heap_.size()); }
  const GrowthSettings& settings() const { return settings_; }

  // An imported grown set (a label map, engine/io/mask_io.h): on an empty timeline (SEED_CHECK),
  // the voxels (linear indices, each < voxel count, no repeats) become its first steps with
  // priority 1, in the order given; growing on continues from their neighbours. O(voxels).
  void adopt(const std::vector<uint32_t>& indices);
  // Rewind: keeps the first `step` voxels (0 <= step <= size()) and rebuilds the queue from them.
  void truncate(int64_t step);
  // New settings from the current timeline on (same validation as create; on Error nothing
  // changes). A different seed adds it to the queue if it is eligible and not grown.
  Status setSettings(const GrowthSettings& settings);
  // Rebuilding the queue costs O(voxels) to clear the flags (a memset) + O(26 size()) evaluations.

  size_t bytes() const;  // current heap memory of flags, heap and timeline

 private:
  Growth(const Sampler& sampler, const PriorityField* vesselness, const GrowthSettings& settings);
  void rebuildQueue();
  void visitNeighbours(uint32_t index);
  void consider(int64_t padded, int64_t index, glm::ivec3 voxel);

  const Sampler* sampler_;
  const PriorityField* vesselness_;
  GrowthSettings settings_;
  PriorityFunction priority_;
  glm::ivec3 dims_;
  glm::ivec3 paddedDims_;
  bool checkFinite_ = false;  // the volume has NaN/Inf voxels: they are never eligible
  int64_t paddedOffsets_[26];
  int64_t offsets_[26];
  glm::ivec3 steps_[26];
  std::vector<uint8_t> state_;  // padded grid: kUnseen, kQueued, kGrown, kRejected
  struct Entry {
    float priority;
    uint32_t index;
  };
  std::vector<Entry> heap_;
  std::vector<GrownVoxel> timeline_;
  GrowthStop stop_ = GrowthStop::None;
};

}  // namespace seed
