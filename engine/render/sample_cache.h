// SPDX-License-Identifier: MIT
#pragma once
// The run-length-encoded per-sample cache of map-independent data (paper section 2.2).
// Per ray: runs of stored samples separated by skipped runs of a-priori transparent samples.
// Per stored sample, structure of arrays, only the channels the session needs:
//   value      u8  quantized over the volume's value range (always)
//   normal     u16 octahedral code (normal_codec.h) of the shading normal in the view frame
//                  (x right, y up, z toward the viewer); a zero gradient has the code of +z.
//                  Shading is a per-code LUT at composite time (compositor.h), so lights and
//                  shininess change without a rebuild, for any number of lights.
//   gradient   u8  |grad| over [0, max |grad|]              (only if the TF uses it)
//   distance   u8  per seedling: distance to its nearest voxel over [0, maxDistanceMm];
//                  255 = farther (or none yet). Updated incrementally by applyDistances.
// The cache never stops at opacity 1 (maps change later); the compositor does.
#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "engine/base/memory_stage.h"
#include "engine/base/progress.h"
#include "engine/base/result.h"
#include "engine/render/camera.h"
#include "engine/render/render_settings.h"
#include "engine/render/sampler.h"
#include "engine/render/shading_lut.h"

namespace seed {

struct CacheChannels {
  bool gradientMagnitude = false;
  int seedlings = 0;            // distance channels, one per seedling
  float maxDistanceMm = 12.0f;  // distance quantization range: the largest matte radius
  bool operator==(const CacheChannels&) const = default;
};

// New voxels of one seedling, in growth order (continuous voxel indices of voxel centres).
// neighbours (optional, one per voxel): bit n set when 26-neighbour n (neighbourOffset order)
// is in the seedling once these voxels are in. A sample nearest to a voxel lies on its side of
// the bisector plane with every neighbour present (its Voronoi cell), so the update is clipped
// to those half-spaces: a dense seedling updates only outward from its surface, a thin one only
// in wedges around it. Empty: no neighbours (the full ball). Exact either way: the min over the
// clipped updates equals the min over full balls.
struct DistanceUpdates {
  int seedling = 0;
  std::vector<glm::ivec3> voxels{};
  std::vector<uint32_t> neighbours{};
};
// The 26 neighbour offsets: dz, then dy, then dx from -1 to 1, the centre left out.
inline glm::ivec3 neighbourOffset(int n) {
  const int m = n < 13 ? n : n + 1;
  return {m % 3 - 1, m / 3 % 3 - 1, m / 9 - 1};
}

// Rays whose stored samples changed (ray index y * width + x, ascending, no repeats).
struct DirtyRays {
  std::vector<uint32_t> rays;
  int64_t samplesVisited = 0;  // candidate samples tested
  int64_t samplesChanged = 0;
};

struct CacheRun;
// One finished row of a cache under construction (CacheBuildOptions::rowDone): its rays' stored
// samples in the cache's layout, before they are copied into place. Valid during the call only.
struct CacheRow {
  int y = 0;
  const uint8_t* values = nullptr;     // the row's stored samples, ray after ray
  const uint16_t* normals = nullptr;   // one per stored sample
  const uint8_t* gradients = nullptr;  // one per stored sample; null without the gradient channel
  const CacheRun* runs = nullptr;      // the row's runs, ray after ray
  const uint64_t* kept = nullptr;      // stored samples of ray x at kept[x], view width entries
  const uint32_t* runCount = nullptr;  // runs of ray x at runCount[x]
};

class SampleCache;
struct CacheBuildOptions {
  uint64_t memoryBudgetBytes = 4ull << 30;  // refuse (Error) a cache that would need more
  int threads = 0;
  Progress* progress = nullptr;
  // Progressive images (cache_preview.h). start: once, on the calling thread, before the first
  // row, with the cache's view, scales and settings set but no samples. rowDone: once per
  // finished row, from the build's threads (distinct rows at once). With rowDone set, rows are
  // built coarse to fine (coarseToFineRows); the cache is the same either way, bit for bit.
  std::function<void(const SampleCache& cache)> start{};
  std::function<void(const CacheRow& row)> rowDone{};
};
inline CacheBuildOptions cacheBuildOptions(uint64_t memoryBudgetBytes, int threads) {
  CacheBuildOptions o;
  o.memoryBudgetBytes = memoryBudgetBytes;
  o.threads = threads;
  return o;
}

// One encoded run: `skip` transparent samples, then `count` stored ones. Runs longer than 65535
// are split (a run may have count 0).
struct CacheRun {
  uint16_t skip = 0;
  uint16_t count = 0;
};

// Every row index of an image `height` rows tall, once: every kCoarsestRowStride-th row from 0
// (a whole picture after a sixteenth of the build), then the others top to bottom. Halving the
// stride pass by pass instead cost 9-13% of ch2's build under load (neighbouring rows share the
// volume's cache lines), this order 0-2% (same runs).
inline constexpr int kCoarsestRowStride = 16;
std::vector<int> coarseToFineRows(int height);

struct CacheStats {
  int64_t rays = 0, raysHit = 0;
  int64_t samplesTotal = 0;  // samples inside the box along all rays
  int64_t samplesKept = 0;   // stored
  int64_t runs = 0;
  uint64_t encodedBytes = 0;                 // channels + runs + per-ray records
  uint64_t raw3Bytes = 0;                    // the paper's layout: 3 bytes per sample, no encoding
  double ratio = 0;                          // raw3Bytes / encodedBytes
  int minKeptPerRay = 0, maxKeptPerRay = 0;  // over rays that hit the box
  double meanKeptPerRay = 0;
  std::vector<std::string> channels;
  // encodedBytes by part: "value", "normal", "gradient" (when stored), "distance, seedling N"
  // (N: the seedling's 0-based index, as the workbench lists them), "runs and rays" (run lengths, per-ray records, the
  // ray bitmap); they sum to it.
  std::vector<NamedBytes> parts;
};

class SampleCache {
 public:
  static Result<SampleCache> build(const Sampler& sampler, const ViewGeometry& view, const Sampling& sampling,
                                   const Shading& shading, CacheChannels channels,
                                   const CacheBuildOptions& options = {});
  // Process-wide: classify through the SIMD ray loop (default) or the scalar kernel; the cache is
  // the same either way (tests, and `bench` times both).
  static void enableSimdValues(bool on);
  SampleCache(SampleCache&&) = default;
  SampleCache& operator=(SampleCache&&) = default;
  SampleCache(const SampleCache&) = delete;

  // False if these settings change map-independent data (step, transparent range, a gradient
  // channel the TF now needs): the cache must be rebuilt. Shading (lights, their count and
  // directions, material, shininess) never forces a rebuild: normals are stored, not shading.
  bool compatibleWith(const Sampling& sampling, const Shading& shading, const TransferFunction& tf) const;

  const ViewGeometry& view() const { return view_; }
  const Sampling& sampling() const { return sampling_; }
  const CacheChannels& channels() const { return channels_; }
  float stepMm() const { return stepMm_; }
  float valueMin() const { return valueMin_; }        // value code 0
  float valueScale() const { return valueScale_; }    // value = valueMin + code * valueScale
  float gradientScale() const { return gradScale_; }  // |grad| = code * gradientScale (1 without that channel)
  glm::vec3 spacingMm() const { return spacing_; }
  CacheStats stats() const;

  // Z-buffer-like min update of a seedling's distance channel for new voxels: touches only rays
  // passing within maxDistanceMm of a voxel, only those rays' samples in that range, and only
  // inside the voxel's Voronoi bound (DistanceUpdates::neighbours).
  // Deterministic for any thread count (min is order-free; threads own disjoint image rows).
  DirtyRays applyDistances(const DistanceUpdates& updates, int threads = 0);
  // Sets a seedling's distances to "none" (255); returns the rays that had any.
  DirtyRays clearDistances(int seedling);
  float distanceScale() const { return distScale_; }  // code = round(d / distanceScale)
  // A new distance range (mm, finite, > 0; else an Error and nothing changes): every distance
  // channel is cleared to "none" at the new scale (the caller replays its seedlings). O(samples).
  Status setDistanceRange(float maxDistanceMm);

  // Per-ray access. Only rays with stored samples have a record (a bitmap with rank counts
  // finds it), so empty space costs 1 bit per ray. Samples of a ray are [firstSample, endSample),
  // its runs [firstRun, firstRun + runCount); an empty span for rays with nothing stored.
  struct RaySpan {
    uint64_t firstSample = 0, endSample = 0;
    uint32_t firstRun = 0, runCount = 0;
    float tNear = 0;  // the ray's entry into the box (ViewGeometry::ray(x, y).tNear)
  };
  RaySpan ray(int64_t r) const noexcept { return hasSamples(r) ? storedRay(recordsBefore(r)) : RaySpan{}; }
  // The same span walked in ray order without a rank per ray: recordsBefore(r) is the number of
  // rays before r with stored samples, and stored ray number i (0-based, < storedRayCount())
  // has storedRay(i).
  uint32_t recordsBefore(int64_t r) const noexcept {
    const uint64_t word = rayBits_[size_t(r) >> 6];
    return rank(size_t(r) >> 6) + uint32_t(__builtin_popcountll(word & ((uint64_t(1) << (r & 63)) - 1)));
  }
  RaySpan storedRay(uint32_t i) const noexcept {
    const RayRecord& a = records_[i];
    const RayRecord& b = records_[i + 1];
    return RaySpan{a.firstSample, b.firstSample, a.firstRun, b.firstRun - a.firstRun, a.tNear};
  }
  uint32_t storedRayCount() const noexcept { return records_.empty() ? 0 : uint32_t(records_.size() - 1); }
  bool hasSamples(int64_t r) const noexcept { return (rayBits_[size_t(r) >> 6] >> (r & 63)) & 1; }
  int64_t rayCount() const { return view_.rayCount(); }
  // Bit r % 64 of word r / 64: ray r has stored samples (a zero word: 64 empty rays).
  uint64_t rayWord(int64_t word) const noexcept { return rayBits_[size_t(word)]; }
  const std::vector<CacheRun>& runs() const { return runs_; }
  int64_t samplesKept() const { return records_.empty() ? 0 : int64_t(records_.back().firstSample); }
  // The value, normal and gradient channels are readable kChannelPad bytes past their last
  // sample (the SIMD compositor reads a 32-bit word per sample).
  static constexpr size_t kChannelPad = 4;
  const uint8_t* values() const { return value_.data(); }
  const uint16_t* normals() const { return normal_.data(); }  // octahedral, kNormalBits per axis
  // The shading table for these lights and material: the last one is kept, so TF changes reuse
  // it and a light edit bakes one (bakeShadingLut). Thread-safe.
  std::shared_ptr<const ShadingLut> shadingLut(const Shading& shading, int threads = 0) const;
  const uint8_t* gradients() const { return grad_.data(); }
  const uint8_t* distances(int seedling) const { return dist_[seedling].data(); }
  // How far distance updates of a channel reach (mm). Every stored code is exact for the samples
  // within the reach of the seedling's voxels applied so far; farther samples hold the code of a
  // distance at least the reach, or 255. The range after build and setDistanceRange; a matte
  // whose r + core (plus one code step) lies inside it reads the same image from a channel
  // reached only that far (beta is 0 beyond r + core), so the scene lowers the reach to what the
  // matte needs and updates skip the rays and samples beyond it. Lowering is free; raising makes
  // the channel's farther codes stale: clear and replay it (the scene re-encodes, Redistance).
  float distanceReach(int seedling) const { return reach_[size_t(seedling)]; }
  void setDistanceReach(int seedling, float reachMm);  // (0, maxDistanceMm]
  // Snapshot and restore of one distance channel (timeline checkpoints).
  const std::vector<uint8_t>& distanceChannel(int seedling) const { return dist_[seedling]; }
  DirtyRays restoreDistances(int seedling, const std::vector<uint8_t>& channel);

 private:
  SampleCache(const ViewGeometry& view) : view_(view) {}
  ViewGeometry view_;
  Sampling sampling_;
  CacheChannels channels_;
  float stepMm_ = 0, valueMin_ = 0, valueScale_ = 1, gradScale_ = 1, distScale_ = 1;
  glm::vec3 spacing_{1.0f};
  int64_t samplesTotal_ = 0;
  struct RayRecord {  // 12 bytes: a cache holds fewer than 2^32 samples and runs (build checks)
    uint32_t firstSample = 0;
    uint32_t firstRun = 0;
    float tNear = 0;
  };
  // Calls f(x, span) for the rays of row y with stored samples and x0 <= x <= x1, walking the
  // bitmap word by word (empty rays cost nothing).
  template <typename F>
  void forEachStoredRay(int y, int x0, int x1, F&& f) const;
  std::vector<uint64_t> rayBits_;  // bit r: ray r has stored samples
  // Records before bitmap word w, in two levels so the rank costs 2 B per 64 rays: per block of
  // 2^kRankBlockShift words (at most 32704 records apart, so a u16 holds the rest) and per word.
  static constexpr int kRankBlockShift = 9;
  uint32_t rank(size_t w) const noexcept { return blockRank_[w >> kRankBlockShift] + wordRank_[w]; }
  std::vector<uint32_t> blockRank_;
  std::vector<uint16_t> wordRank_;
  std::vector<RayRecord> records_;  // one per non-empty ray, plus a sentinel
  std::vector<CacheRun> runs_;
  std::vector<uint8_t> value_, grad_;
  std::vector<std::vector<uint8_t>> dist_;
  std::vector<float> reach_;  // per distance channel (distanceReach)
  std::vector<uint16_t> normal_;
  mutable std::unique_ptr<std::mutex> lutMutex_ = std::make_unique<std::mutex>();
  mutable std::shared_ptr<const ShadingLut> lut_;
};

template <typename F>
void SampleCache::forEachStoredRay(int y, int x0, int x1, F&& f) const {
  const int64_t base = int64_t(y) * view_.width();
  int64_t r = base + x0;
  const int64_t end = base + x1 + 1;
  while (r < end) {
    const size_t w = size_t(r) >> 6;
    const int64_t wordEnd = std::min<int64_t>(end, int64_t(w + 1) << 6);
    const int shift = int(r & 63);
    // Rank once per word; then records are consecutive in bit order.
    uint32_t i = rank(w) + (shift ? uint32_t(__builtin_popcountll(rayBits_[w] & ((uint64_t(1) << shift) - 1))) : 0u);
    uint64_t bits = rayBits_[w] >> shift;
    const int64_t span = wordEnd - r;
    if (span < 64) bits &= (uint64_t(1) << span) - 1;
    while (bits) {
      const int b = __builtin_ctzll(bits);
      const RayRecord& a = records_[i];
      const RayRecord& n = records_[i + 1];
      f(int(r + b - base), RaySpan{a.firstSample, n.firstSample, a.firstRun, n.firstRun - a.firstRun, a.tNear});
      ++i;
      bits &= bits - 1;
    }
    r = wordEnd;
  }
}

}  // namespace seed
