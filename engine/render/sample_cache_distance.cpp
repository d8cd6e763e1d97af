// SPDX-License-Identifier: MIT
// Incremental seedling distances in the sample cache (paper section 4: "only rays representing
// pixels which pass near the new voxel need to be processed ... as in a Z-buffer algorithm").
#include <algorithm>
#include <cmath>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/render/sample_cache.h"

namespace seed {
namespace {

// Image-space footprint of a sphere: pixel rectangle guaranteed to hold every ray that passes
// within radius of the centre.
struct Footprint {
  int x0, x1, y0, y1;  // inclusive; empty when x0 > x1
};

Footprint footprint(const ViewGeometry& view, glm::vec3 centerMm, float radiusMm) {
  const glm::vec3 q = view.project(centerMm);
  float rPx;
  const CameraPose& pose = view.pose();
  // Pixels per mm at the sphere's depth, from projecting an offset along the image axes.
  const glm::vec3 qx = view.project(centerMm + view.rightMm() * radiusMm);
  const glm::vec3 qy = view.project(centerMm + view.upMm() * radiusMm);
  rPx = std::max(std::fabs(qx.x - q.x), std::fabs(qy.y - q.y));
  if (pose.projection == Projection::Perspective) {
    // A sphere near the eye projects larger than its centre's scale suggests; near/behind the
    // eye take the whole image.
    const float depth = q.z;
    if (depth <= radiusMm * 1.05f) return {0, pose.width - 1, 0, pose.height - 1};
    rPx *= depth / std::sqrt(std::max(1e-12f, depth * depth - radiusMm * radiusMm));
  }
  rPx += 1.0f;
  Footprint f;
  f.x0 = std::max(0, int(std::floor(q.x - rPx)));
  f.x1 = std::min(pose.width - 1, int(std::ceil(q.x + rPx)));
  f.y0 = std::max(0, int(std::floor(q.y - rPx)));
  f.y1 = std::min(pose.height - 1, int(std::ceil(q.y + rPx)));
  return f;
}

}  // namespace

DirtyRays SampleCache::applyDistances(const DistanceUpdates& updates, int threads) {
  MemoryStage stage("distance channel");
  DirtyRays dirty;
  SEED_CHECK(updates.seedling >= 0 && updates.seedling < channels_.seedlings);
  if (updates.voxels.empty()) return dirty;
  uint8_t* dist = dist_[updates.seedling].data();
  const float maxD = channels_.maxDistanceMm, maxD2 = maxD * maxD;
  const float invScale = 1.0f / distScale_;
  // code c covers distances in [(c - 0.5), (c + 0.5)) * scale: a new distance improves the code
  // only if d < (old - 0.5) * scale, i.e. d^2 < improve2[old].
  float improve2[256];
  for (int c = 0; c < 256; ++c) {
    const float d = std::max(0.0f, (c - 0.5f) * distScale_);
    improve2[c] = c == 0 ? -1.0f : (c == 255 ? maxD2 : d * d);
  }
  const int width = view_.width(), height = view_.height();
  struct Item {
    glm::vec3 centerMm;
    Footprint fp;
    glm::vec3 q;  // projected pixel position (x, y) and depth
    float depth;  // orthographic: t of the closest approach along every ray
  };
  const bool ortho = view_.pose().projection == Projection::Orthographic;
  const float invStep = 1.0f / stepMm_;
  // Orthographic pixel pitch in mm (equal in x and y by construction of ViewGeometry).
  const float pixelMm = ortho ? glm::length(view_.ray(1, 0).originMm - view_.ray(0, 0).originMm) : 0.0f;
  std::vector<Item> items;
  items.reserve(updates.voxels.size());
  int minY = height, maxY = -1;
  for (const glm::ivec3& v : updates.voxels) {
    const glm::vec3 c = glm::vec3(v) * spacing_;
    const Footprint fp = footprint(view_, c, maxD);
    if (fp.x0 > fp.x1 || fp.y0 > fp.y1) continue;
    const glm::vec3 q = view_.project(c);
    items.push_back({c, fp, q, q.z});
    minY = std::min(minY, fp.y0);
    maxY = std::max(maxY, fp.y1);
  }
  if (items.empty()) return dirty;

  // Each thread owns a band of rows: no two threads touch one ray, so no races and any thread
  // count gives the same bytes.
  const int rows = maxY - minY + 1;
  std::vector<std::vector<uint32_t>> dirtyPerRow(rows);
  std::vector<int64_t> visitedPerRow(rows, 0), changedPerRow(rows, 0);
  parallelFor(rows, threads, 1, [&](int64_t r0, int64_t r1) {
    std::vector<uint8_t> rowTouched(width);
    for (int row = int(r0); row < r1; ++row) {
      const int y = minY + row;
      std::fill(rowTouched.begin(), rowTouched.end(), 0);
      int64_t visited = 0, changed = 0;
      for (const Item& it : items) {
        if (y < it.fp.y0 || y > it.fp.y1) continue;
        // Only pixels whose centre can lie within maxD of the voxel: a disc, row by row.
        int x0 = it.fp.x0, x1 = it.fp.x1;
        if (ortho) {
          const float dy = (float(y) + 0.5f - it.q.y) * pixelMm;
          const float rem = maxD2 - dy * dy;
          if (rem < 0.0f) continue;
          const float half = std::sqrt(rem) / pixelMm + 1.0f;
          x0 = std::max(x0, int(std::floor(it.q.x - half)));
          x1 = std::min(x1, int(std::ceil(it.q.x + half)));
        }
        forEachStoredRay(y, x0, x1, [&](int x, const RaySpan& rec) {
          float t0, b2;
          if (ortho) {
            // Orthographic rays are parallel: closest approach from the image-plane offset,
            // and t0 from the voxel's depth (exactly what ray(x, y) would give).
            const float du = (float(x) + 0.5f - it.q.x) * pixelMm;
            const float dv = (float(y) + 0.5f - it.q.y) * pixelMm;
            b2 = du * du + dv * dv;
            t0 = it.depth;
          } else {
            const Ray line = view_.ray(x, y);
            const glm::vec3 oc = it.centerMm - line.originMm;
            t0 = glm::dot(oc, line.dirMm);
            b2 = std::max(0.0f, glm::dot(oc, oc) - t0 * t0);
          }
          if (b2 >= maxD2) return;
          const float h = std::sqrt(maxD2 - b2);
          // Samples k with t_k = tNear + (k + 0.5) step inside [t0 - h, t0 + h].
          const float lo = (t0 - h - rec.tNear) * invStep - 0.5f;
          const float hi = (t0 + h - rec.tNear) * invStep - 0.5f;
          if (hi < 0.0f) return;
          // ceil(lo) clamped at 0 and floor(hi) for hi >= 0, without libm calls.
          const int64_t k0 = lo <= 0.0f ? 0 : int64_t(lo) + (float(int64_t(lo)) < lo ? 1 : 0);
          const int64_t k1 = int64_t(hi);
          if (k1 < k0) return;
          // Walk the runs to the stored samples in [k0, k1].
          int64_t k = 0;
          uint64_t s = rec.firstSample;
          bool any = false;
          const CacheRun* run = runs_.data() + rec.firstRun;
          const CacheRun* end = run + rec.runCount;
          for (; run != end && k <= k1; ++run) {
            k += run->skip;
            const int64_t runEnd = k + run->count;  // exclusive
            if (runEnd > k0) {
              const int64_t a = std::max(k, k0), b = std::min(runEnd - 1, k1);
              uint64_t idx = s + uint64_t(a - k);
              float dt = rec.tNear + (float(a) + 0.5f) * stepMm_ - t0;
              visited += b - a + 1;
              for (int64_t kk = a; kk <= b; ++kk, ++idx, dt += stepMm_) {
                const float d2 = b2 + dt * dt;
                const uint8_t old = dist[idx];
                if (d2 < improve2[old]) {
                  const float q = std::sqrt(d2) * invScale + 0.5f;
                  const uint8_t code = q >= 254.0f ? 254 : uint8_t(q);
                  if (code < old) {
                    dist[idx] = code;
                    any = true;
                    ++changed;
                  }
                }
              }
            }
            s += run->count;
            k = runEnd;
          }
          if (any) rowTouched[x] = 1;
        });
      }
      for (int x = 0; x < width; ++x)
        if (rowTouched[x]) dirtyPerRow[row].push_back(uint32_t(int64_t(y) * width + x));
      visitedPerRow[row] = visited;
      changedPerRow[row] = changed;
    }
  });
  for (int row = 0; row < rows; ++row) {
    dirty.rays.insert(dirty.rays.end(), dirtyPerRow[row].begin(), dirtyPerRow[row].end());
    dirty.samplesVisited += visitedPerRow[row];
    dirty.samplesChanged += changedPerRow[row];
  }
  return dirty;
}

namespace {
DirtyRays raysWhere(const SampleCache& cache, const std::vector<uint8_t>& before, const std::vector<uint8_t>& after) {
  DirtyRays dirty;
  for (int64_t r = 0; r < cache.rayCount(); ++r) {
    const SampleCache::RaySpan span = cache.ray(r);
    const uint64_t b = span.firstSample, e = span.endSample;
    bool differs = false;
    for (uint64_t s = b; s < e && !differs; ++s) differs = before[s] != after[s];
    dirty.samplesVisited += int64_t(e - b);
    if (differs) dirty.rays.push_back(uint32_t(r));
  }
  return dirty;
}
}  // namespace

DirtyRays SampleCache::clearDistances(int seedling) {
  SEED_CHECK(seedling >= 0 && seedling < channels_.seedlings);
  std::vector<uint8_t> cleared(dist_[seedling].size(), 255);
  DirtyRays dirty = raysWhere(*this, dist_[seedling], cleared);
  dist_[seedling].swap(cleared);
  return dirty;
}

DirtyRays SampleCache::restoreDistances(int seedling, const std::vector<uint8_t>& channel) {
  SEED_CHECK(seedling >= 0 && seedling < channels_.seedlings);
  SEED_CHECK_EQ(channel.size(), dist_[seedling].size());
  DirtyRays dirty = raysWhere(*this, dist_[seedling], channel);
  dist_[seedling] = channel;
  return dirty;
}

}  // namespace seed
