// SPDX-License-Identifier: MIT
#pragma once
// Seedling growth (paper section 4) as a reversible timeline: a priority queue over the 26
// neighbours grows a voxel set from a seed, highest priority first; the order is recorded so the
// caller can scrub back to any step and continue from there with other settings.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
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
  // Leak control (beyond the paper), on when leakAfterVoxels > 0: past that many voxels, a front
  // whose priority collapses -- the running mean of grown priorities (over about leakWindow
  // voxels) stays below leakCollapse x its peak for leakPatience voxels -- is a leak: growth
  // stops (GrowthStop::Leak) and prunes the timeline back to where the collapse began. A short
  // dip (a vessel crossing a signal dropout) recovers within the patience and grows on.
  int64_t leakAfterVoxels = 0;
  int64_t leakWindow = 256;     // >= 1
  float leakCollapse = 0.5f;    // (0, 1)
  int64_t leakPatience = 1000;  // >= 1
  // Gap bridging (beyond the paper), on when gapVoxels > 0: growth crosses up to gapVoxels
  // ineligible voxels in a row (a signal dropout across a vessel) when an eligible voxel lies
  // beyond them; the crossed voxels are grown just before it. An ineligible voxel that has grown
  // voxels on both sides, at most gapVoxels + 1 steps apart in all, along at least gapFillLines of
  // the 13 lines through it is grown too (it fills the dropout's cross-section, and noise holes).
  int gapVoxels = 0;     // [0, 4]; 0 = off (the paper)
  int gapFillLines = 3;  // [1, 13]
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
  Leak,        // leak control: the priority collapsed and the leak was pruned
};
const char* growthStopName(GrowthStop s);

// The tie-break shell of a voxel: its distance to the seed in mm over a quarter of the smallest
// spacing, rounded down. Equal priorities grow shell by shell, so growth spreads as a ball.
inline uint32_t growthDistanceKey(glm::ivec3 voxel, glm::ivec3 seed, glm::vec3 spacingMm) {
  const glm::vec3 d = glm::vec3(voxel - seed) * spacingMm;
  const float minSpacing = std::min(spacingMm.x, std::min(spacingMm.y, spacingMm.z));
  return uint32_t(std::sqrt(glm::dot(d, d)) * (4.0f / minSpacing));
}

// Move-only owner of the visited flags (1 byte per voxel of the grid padded by one voxel, so the
// 26-neighbour loop has no bounds checks), the queue (16 bytes per queued voxel in the heap, 4 in a
// shell FIFO; each voxel is queued at most once) and the timeline (8 bytes per grown voxel).
// Order: highest priority first; equal priorities -> nearer the seed first (growthDistanceKey:
// quarter-voxel shells), then first in, first out (queued in the order growth meets them, each
// grown voxel visiting its neighbours in a fixed order). So ties spread out from the seed as a
// ball, and the order is deterministic (any run, any thread count). Priority 1 (the most a voxel
// can have: flat classification-only seedlings) is served from shell buckets in O(1), the rest
// from a binary heap. The seed is always grown first, eligible or not (the paper's queue starts
// with it).
// Borrows the sampler and vesselness field, which must outlive it. Not thread-safe.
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
  int64_t queueSize() const { return int64_t(heap_.size()) + laneCount_; }
  const GrowthSettings& settings() const { return settings_; }
  // Whether `voxel` (any integer index, outside the volume: false) is among the first `step`
  // voxels of the timeline. step >= size(): O(1); else O(1) after a one-off O(voxels) index
  // (4 bytes per voxel, kept until truncate or new settings).
  bool grownBefore(glm::ivec3 voxel, int64_t step) const;

  // Why growth stopped, with the failing terms and their values ("" while it can grow), e.g.
  // "no voxel next to the seed qualifies: the best, (3, 4, 5) value 80, has priority 0.1 <
  // eligibility 0.5 (classification 0 x 1: value outside material [105, 135])".
  std::string whyStopped() const;
  // Signal dropout slabs found for gap bridging (gapVoxels > 0; else none): runs of at most
  // gapVoxels slices along a volume axis that hold almost no eligible voxels (at most a tenth of
  // the fewer of the two slices beside the run, which hold at least 8), as the slab-boundary
  // dropouts of multi-slab MRA. Inside one, a voxel enclosed on one line crossing the slab is
  // filled (growth_bridge.cpp).
  struct DropoutSlab {
    int axis = 0;             // 0: i, 1: j, 2: k
    int first = 0, last = 0;  // 0-based slice indices along the axis, inclusive
    bool operator==(const DropoutSlab&) const = default;
  };
  const std::vector<DropoutSlab>& dropoutSlabs() const { return slabs_; }
  // The terms of one voxel under the current settings (for whyStopped and the GUI).
  struct VoxelTerms {
    glm::ivec3 voxel{0};
    float value = 0;
    bool finite = true, inValueRange = true;
    float classification = 0, gradient = 0, position = 0, vesselness = 0;  // each in [0, 1]
    float priority = 0;
  };
  VoxelTerms terms(glm::ivec3 voxel) const;  // voxel inside the volume
  std::string describe(const VoxelTerms& t) const;

  // An imported grown set (a label map, engine/io/mask_io.h): on an empty timeline (SEED_CHECK),
  // the voxels (linear indices, each < voxel count, no repeats) become its first steps with
  // priority 1, in the order given; growing on continues from their neighbours. O(voxels).
  void adopt(const std::vector<uint32_t>& indices);
  // Rewind: keeps the first `step` voxels (0 <= step <= size()) and rebuilds the queue from them.
  void truncate(int64_t step);
  // New settings from the current timeline on (same validation as create; on Error nothing
  // changes). A different seed is queued (eligible or not) unless it has grown.
  Status setSettings(const GrowthSettings& settings);
  // Rebuilding the queue costs O(voxels) to clear the flags (a memset) + O(26 size()) evaluations.

  size_t bytes() const;  // current heap memory of flags, heap and timeline

 private:
  Growth(const Sampler& sampler, const PriorityField* vesselness, const GrowthSettings& settings);
  void rebuildQueue();
  void visitNeighbours(uint32_t index);
  void consider(int64_t padded, int64_t index, glm::ivec3 voxel);
  int64_t paddedOf(glm::ivec3 v) const {
    return (int64_t(v.z + 1) * paddedDims_.y + v.y + 1) * paddedDims_.x + v.x + 1;
  }
  // Gap bridging (growth_bridge.cpp; GrowthSettings::gapVoxels > 0 only).
  void markGap(int64_t padded, uint32_t index, int depth, uint32_t parent);
  bool queueBridge(uint32_t index, float priority);  // true: the chain and index went to pending_
  void fillAround(uint32_t index, float priority);
  bool fillable(glm::ivec3 voxel) const;  // enclosed on gapFillLines lines, or across a slab
  void resetBridges();
  void detectSlabs();  // slabs_ and inSlab_ from the priority and eligibility
  // The voxel's priority, or NaN where it never grows (NaN/Inf, outside useValueRange's range).
  float priorityOf(int64_t index, glm::ivec3 voxel) const;

  const Sampler* sampler_;
  const PriorityField* vesselness_;
  GrowthSettings settings_;
  PriorityFunction priority_;
  glm::ivec3 dims_;
  glm::ivec3 paddedDims_;
  glm::vec3 spacingMm_;
  bool checkFinite_ = false;  // the volume has NaN/Inf voxels: they are never eligible
  int64_t paddedOffsets_[26];
  int64_t offsets_[26];
  glm::ivec3 steps_[26];
  static constexpr uint8_t kUnseen = 0, kQueued = 1, kGrown = 2, kRejected = 3;
  std::vector<uint8_t> state_;  // padded grid: kUnseen, kQueued, kGrown, kRejected
  struct Entry {
    float priority;
    uint32_t shell;  // growthDistanceKey: ties spread out from the seed
    uint32_t seq;    // queue order: first in, first out among equals
    uint32_t index;
  };
  std::vector<Entry> heap_;
  // Priority-1 entries: per shell a FIFO of voxel indices (read from head), the lowest
  // non-empty shell at or above laneShell_.
  struct Shell {
    std::vector<uint32_t> items;
    size_t head = 0;
  };
  std::vector<Shell> lane_;
  uint32_t laneShell_ = 0;
  int64_t laneCount_ = 0;
  uint32_t seq_ = 0;
  float invShellMm_ = 1;
  void push(float priority, uint32_t index, glm::ivec3 voxel);
  float topPriority() const;  // queue not empty
  Entry pop();
  std::vector<GrownVoxel> timeline_;
  GrowthStop stop_ = GrowthStop::None;
  // Leak control state: a function of the timeline's priorities (see GrowthSettings).
  struct LeakState {
    double mean = 0, peak = 0;
    int64_t lowSince = -1;  // step where the current collapse began; -1: none
    bool stopped = false;   // pruned: stays stopped until new settings or a rewind
  };
  LeakState leak_;
  void leakStep(int64_t step, float priority);  // step: the voxel's timeline index
  mutable std::vector<uint32_t> stepOf_;        // grownBefore's index: step + 1 per voxel, 0 = not grown
  // Gap bridging state: per padded voxel the fewest ineligible voxels on a path from the grown
  // set to it (0 = none known; the padding holds 1 so it is never explored), the voxel each gap
  // voxel or bridged target was reached from, and the voxels to grow before the queue's next.
  std::vector<uint8_t> gapDepth_;
  std::unordered_map<uint32_t, uint32_t> via_;
  std::vector<GrownVoxel> pending_;
  std::vector<DropoutSlab> slabs_;
  std::vector<uint8_t> inSlab_[3];  // per axis, per slice: 1 inside a dropout slab
  size_t pendingHead_ = 0;
  std::vector<std::pair<uint32_t, int>> explore_;  // scratch stack of gap voxels to expand
};

}  // namespace seed
