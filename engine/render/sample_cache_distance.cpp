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

// A bisector plane r . n <= c (r relative to the voxel centre, mm); rn, un, dn: n against the
// orthographic view's right, up and ray direction.
struct Plane {
  glm::vec3 n;
  float c, rn, un, dn;
};

// The neighbour bit (neighbourOffset order) of the face neighbour along axis a (sign -1 or 1).
constexpr uint32_t faceBit(int a, int sign) {
  const int m = 13 + sign * (a == 0 ? 1 : a == 1 ? 3 : 9);
  return uint32_t(1) << (m < 13 ? m : m - 1);
}

// One clip constraint of an item (orthographic), linear in the row offset dv and the ray's
// offset du (mm): an upper or lower bound on s, a0 + dv a1 + b du; or, flat (a face or plane
// parallel to the rays), b du + a0 + dv a1 <= 0.
struct Coef {
  float a0, a1, b;
};

// An item's constraints, upper then lower then flat, from s dn + (du rn - dv un) <= c for the
// box's faces and the planes; and for RowClip::extent the reciprocal slope of every (lower or
// -reach, upper or +reach) pair. Once per item, so a row costs no divisions.
struct ItemClip {
  uint32_t firstCoef = 0, firstInv = 0;
  uint8_t hiN = 0, loN = 0, flatN = 0;
};

ItemClip buildItemClip(glm::vec3 lo, glm::vec3 hi, const Plane* pl, uint32_t count, glm::vec3 right, glm::vec3 up,
                       glm::vec3 dir, std::vector<Coef>& coefs, std::vector<float>& inv) {
  Coef h[32], l[32], f[32];
  int hn = 0, ln = 0, fn = 0;
  auto add = [&](float rn, float un, float dn, float c) {
    if (std::fabs(dn) < 1e-12f)
      f[fn++] = {-c, -un, rn};
    else if (dn > 0.0f)
      h[hn++] = {c / dn, un / dn, -rn / dn};
    else
      l[ln++] = {c / dn, un / dn, -rn / dn};
  };
  for (int a = 0; a < 3; ++a) {
    add(right[a], up[a], dir[a], hi[a]);
    add(-right[a], -up[a], -dir[a], -lo[a]);
  }
  for (uint32_t p = 0; p < count; ++p) add(pl[p].rn, pl[p].un, pl[p].dn, pl[p].c);
  ItemClip ic{uint32_t(coefs.size()), uint32_t(inv.size()), uint8_t(hn), uint8_t(ln), uint8_t(fn)};
  coefs.insert(coefs.end(), h, h + hn);
  coefs.insert(coefs.end(), l, l + ln);
  coefs.insert(coefs.end(), f, f + fn);
  for (int j = -1; j < ln; ++j)
    for (int k = -1; k < hn; ++k) {
      const float slope = (j < 0 ? 0.0f : l[j].b) - (k < 0 ? 0.0f : h[k].b);
      inv.push_back(slope != 0.0f ? 1.0f / slope : 0.0f);
    }
  return ic;
}

// A row's clip of one item (orthographic): every ray of the row, at image-plane offset du
// from the voxel (mm), keeps s in [max(lo + loSlope du), min(hi + hiSlope du)], and only if
// every flat constraint has flatA du + flatB <= 0. A ray costs one multiply-add per constraint.
struct RowClip {
  float hiA[32], hiB[32], loA[32], loB[32], flatA[32], flatB[32];
  int hiN = 0, loN = 0, flatN = 0;
  void set(const ItemClip& ic, const Coef* c, float dv) {
    hiN = ic.hiN;
    loN = ic.loN;
    flatN = ic.flatN;
    for (int j = 0; j < hiN; ++j, ++c) hiA[j] = c->a0 + dv * c->a1, hiB[j] = c->b;
    for (int j = 0; j < loN; ++j, ++c) loA[j] = c->a0 + dv * c->a1, loB[j] = c->b;
    for (int j = 0; j < flatN; ++j, ++c) flatB[j] = c->a0 + dv * c->a1, flatA[j] = c->b;
  }
  // The du-range of rays with some s in [-reach, reach] meeting every constraint (a superset of
  // the rays that pass: the sphere is its bounding square). Fourier-Motzkin on s: each lower
  // and upper bound pair gives one linear bound on du (inv: the pairs' reciprocal slopes).
  // False when no ray of the row passes.
  bool extent(float reach, const float* inv, float& umin, float& umax) const {
    umin = -reach;
    umax = reach;
    for (int j = 0; j < flatN; ++j) {  // flatA du <= -flatB
      if (flatA[j] > 0.0f)
        umax = std::min(umax, -flatB[j] / flatA[j]);
      else if (flatA[j] < 0.0f)
        umin = std::max(umin, -flatB[j] / flatA[j]);
      else if (flatB[j] > 0.0f)
        return false;
    }
    for (int l = -1; l < loN; ++l) {
      const float la = l < 0 ? -reach : loA[l], lb = l < 0 ? 0.0f : loB[l];
      for (int h = -1; h < hiN; ++h, ++inv) {
        const float ha = h < 0 ? reach : hiA[h], hb = h < 0 ? 0.0f : hiB[h];
        const float slope = lb - hb, rhs = ha - la;  // la + lb du <= ha + hb du
        if (slope > 0.0f)
          umax = std::min(umax, rhs * *inv);
        else if (slope < 0.0f)
          umin = std::max(umin, rhs * *inv);
        else if (rhs < 0.0f)
          return false;
      }
    }
    return umin <= umax;
  }
};

}  // namespace

DirtyRays SampleCache::applyDistances(const DistanceUpdates& updates, int threads) {
  MemoryStage stage("distance channel");
  DirtyRays dirty;
  SEED_CHECK(updates.seedling >= 0 && updates.seedling < channels_.seedlings);
  SEED_CHECK(updates.neighbours.empty() || updates.neighbours.size() == updates.voxels.size());
  if (updates.voxels.empty()) return dirty;
  uint8_t* dist = dist_[updates.seedling].data();
  // Updates reach as far as the channel's reach (distanceReach), not always the whole range.
  const float maxD = reach_[size_t(updates.seedling)], maxD2 = maxD * maxD;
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
    glm::vec3 q;                      // projected pixel position (x, y) and depth
    glm::vec3 lo, hi;                 // the update's box relative to the centre (mm): faces of its Voronoi bound
    bool boxed;                       // some neighbour is present: rays are clipped to the box and the planes
    uint32_t firstPlane, planeCount;  // bisector planes of present edge and corner neighbours
    ItemClip clip;                    // orthographic and boxed: the constraints per row
  };
  std::vector<Coef> coefs;
  std::vector<float> invSlopes;
  std::vector<Plane> planes;
  const bool ortho = view_.pose().projection == Projection::Orthographic;
  const float invStep = 1.0f / stepMm_;
  // Orthographic pixel pitch in mm (equal in x and y by construction of ViewGeometry).
  const float pixelMm = ortho ? glm::length(view_.ray(1, 0).originMm - view_.ray(0, 0).originMm) : 0.0f;
  const glm::vec3 right = view_.rightMm(), up = view_.upMm(), dirOrtho = -view_.towardEyeMm();
  // A closed face bounds the box at the bisector, half a voxel out, widened by a hair so float
  // rounding never cuts a sample whose nearest voxel this is.
  const glm::vec3 halfVoxel = 0.5f * spacing_ + 1e-3f * (spacing_ + glm::vec3(maxD));
  std::vector<Item> items;
  items.reserve(updates.voxels.size());
  int minY = height, maxY = -1;
  for (size_t i = 0; i < updates.voxels.size(); ++i) {
    const glm::ivec3 v = updates.voxels[i];
    const uint32_t present = updates.neighbours.empty() ? 0u : updates.neighbours[i];
    const glm::vec3 c = glm::vec3(v) * spacing_;
    Footprint fp = footprint(view_, c, maxD);
    if (fp.x0 > fp.x1 || fp.y0 > fp.y1) continue;
    Item it{c, fp, view_.project(c), glm::vec3(-maxD), glm::vec3(maxD), present != 0, uint32_t(planes.size()), 0u, {}};
    for (int n = 0; n < 26; ++n) {
      if (!(present & (uint32_t(1) << n))) continue;
      const glm::ivec3 o = neighbourOffset(n);
      if ((o.x != 0) + (o.y != 0) + (o.z != 0) == 1) {  // a face neighbour: a side of the box
        const int a = o.x != 0 ? 0 : o.y != 0 ? 1 : 2;
        if (o[a] < 0)
          it.lo[a] = -halfVoxel[a];
        else
          it.hi[a] = halfVoxel[a];
        continue;
      }
      // An edge or corner whose every axis is closed by a present face neighbour: the box
      // already bounds its bisector but for the hair the box is widened by, so the plane is
      // left out (the bound stays a superset of the Voronoi cell: exact, fewer planes).
      bool covered = true;
      for (int a = 0; a < 3; ++a)
        if (o[a] != 0 && !(present & faceBit(a, o[a]))) covered = false;
      if (covered) continue;
      // The bisector with an edge or corner neighbour, pushed out by a hair like the box.
      const glm::vec3 nm = glm::vec3(o) * spacing_;
      const float len = glm::length(nm);
      planes.push_back({nm, 0.5f * len * len + 1e-3f * (len + maxD) * len, glm::dot(right, nm), glm::dot(up, nm),
                        glm::dot(dirOrtho, nm)});
      ++it.planeCount;
    }
    if (it.boxed) {
      // The box's own footprint: the bounding rectangle of its projected corners (perspective:
      // only when all corners are in front of the eye, else the sphere's).
      glm::vec2 pmin(1e30f), pmax(-1e30f);
      bool front = true;
      for (int k = 0; k < 8; ++k) {
        const glm::vec3 corner =
            c + glm::vec3(k & 1 ? it.hi.x : it.lo.x, k & 2 ? it.hi.y : it.lo.y, k & 4 ? it.hi.z : it.lo.z);
        const glm::vec3 pq = view_.project(corner);
        front = front && pq.z > 1e-3f;
        pmin = glm::min(pmin, glm::vec2(pq));
        pmax = glm::max(pmax, glm::vec2(pq));
      }
      if (front || ortho) {
        it.fp.x0 = std::max(it.fp.x0, int(std::floor(pmin.x)) - 1);
        it.fp.x1 = std::min(it.fp.x1, int(std::ceil(pmax.x)) + 1);
        it.fp.y0 = std::max(it.fp.y0, int(std::floor(pmin.y)) - 1);
        it.fp.y1 = std::min(it.fp.y1, int(std::ceil(pmax.y)) + 1);
        if (it.fp.x0 > it.fp.x1 || it.fp.y0 > it.fp.y1) continue;
      }
    }
    if (it.boxed && ortho)
      it.clip = buildItemClip(it.lo, it.hi, planes.data() + it.firstPlane, it.planeCount, right, up, dirOrtho, coefs,
                              invSlopes);
    items.push_back(it);
    minY = std::min(minY, it.fp.y0);
    maxY = std::max(maxY, it.fp.y1);
  }
  if (items.empty()) return dirty;

  // Items per row (CSR, item order kept): a row visits only the items whose footprint covers it.
  const int rows = maxY - minY + 1;
  std::vector<uint32_t> rowStart(size_t(rows) + 1, 0);
  for (const Item& it : items)
    for (int y = it.fp.y0; y <= it.fp.y1; ++y) ++rowStart[size_t(y - minY) + 1];
  for (int r = 0; r < rows; ++r) rowStart[size_t(r) + 1] += rowStart[size_t(r)];
  std::vector<uint32_t> rowItems(rowStart.back());
  {
    std::vector<uint32_t> fill(rowStart.begin(), rowStart.end() - 1);
    for (uint32_t i = 0; i < uint32_t(items.size()); ++i)
      for (int y = items[i].fp.y0; y <= items[i].fp.y1; ++y) rowItems[fill[size_t(y - minY)]++] = i;
  }

  // Each thread owns a band of rows: no two threads touch one ray, so no races and any thread
  // count gives the same bytes.
  std::vector<std::vector<uint32_t>> dirtyPerRow(rows);
  std::vector<int64_t> visitedPerRow(rows, 0), changedPerRow(rows, 0);
  parallelFor(rows, threads, 1, [&](int64_t r0, int64_t r1) {
    std::vector<uint8_t> rowTouched(width);
    RowClip clip;
    for (int row = int(r0); row < r1; ++row) {
      const int y = minY + row;
      if (rowStart[size_t(row)] == rowStart[size_t(row) + 1]) continue;
      std::fill(rowTouched.begin(), rowTouched.end(), 0);
      int64_t visited = 0, changed = 0;
      for (uint32_t e = rowStart[size_t(row)]; e < rowStart[size_t(row) + 1]; ++e) {
        const Item& it = items[rowItems[e]];
        // Only pixels whose centre can lie within the reach of the voxel: a disc, row by row.
        int x0 = it.fp.x0, x1 = it.fp.x1;
        const Plane* pl = planes.data() + it.firstPlane;
        if (ortho) {
          const float dy = (float(y) + 0.5f - it.q.y) * pixelMm;
          const float rem = maxD2 - dy * dy;
          if (rem < 0.0f) continue;
          const float half = std::sqrt(rem) / pixelMm + 1.0f;
          x0 = std::max(x0, int(std::floor(it.q.x - half)));
          x1 = std::min(x1, int(std::ceil(it.q.x + half)));
          if (it.boxed) {
            // The box's faces and the planes as constraints linear in du along this row; the
            // row's pixels from their extent.
            clip.set(it.clip, coefs.data() + it.clip.firstCoef, dy);
            float umin, umax;
            if (!clip.extent(std::sqrt(rem) + 1e-3f, invSlopes.data() + it.clip.firstInv, umin, umax)) continue;
            x0 = std::max(x0, int(std::floor(it.q.x - 0.5f + umin / pixelMm)) - 1);
            x1 = std::min(x1, int(std::ceil(it.q.x - 0.5f + umax / pixelMm)) + 1);
            if (x0 > x1) continue;
          }
        }
        forEachStoredRay(y, x0, x1, [&](int x, const RaySpan& rec) {
          float t0, b2;
          glm::vec3 rel, dir;  // the ray relative to the voxel centre: rel + s dir, t = t0 + s
          if (ortho) {
            // Orthographic rays are parallel: closest approach from the image-plane offset,
            // and t0 from the voxel's depth (exactly what ray(x, y) would give).
            const float du = (float(x) + 0.5f - it.q.x) * pixelMm;
            const float dv = (float(y) + 0.5f - it.q.y) * pixelMm;
            b2 = du * du + dv * dv;
            t0 = it.q.z;
            rel = du * right - dv * up;
            dir = dirOrtho;
          } else {
            const Ray line = view_.ray(x, y);
            const glm::vec3 oc = it.centerMm - line.originMm;
            t0 = glm::dot(oc, line.dirMm);
            b2 = std::max(0.0f, glm::dot(oc, oc) - t0 * t0);
            rel = -oc + t0 * line.dirMm;
            dir = line.dirMm;
          }
          if (b2 >= maxD2) return;
          const float h = std::sqrt(maxD2 - b2);
          float sLo = -h, sHi = h;
          if (it.boxed && ortho) {
            const float du = (float(x) + 0.5f - it.q.x) * pixelMm;
            for (int j = 0; j < clip.flatN; ++j)
              if (clip.flatA[j] * du + clip.flatB[j] > 0.0f) return;
            for (int j = 0; j < clip.hiN; ++j) sHi = std::min(sHi, clip.hiA[j] + clip.hiB[j] * du);
            for (int j = 0; j < clip.loN; ++j) sLo = std::max(sLo, clip.loA[j] + clip.loB[j] * du);
            if (sLo > sHi) return;
          } else if (it.boxed) {
            for (int a = 0; a < 3; ++a) {
              if (std::fabs(dir[a]) < 1e-12f) {
                if (rel[a] < it.lo[a] || rel[a] > it.hi[a]) return;
                continue;
              }
              const float inv = 1.0f / dir[a];
              float s0 = (it.lo[a] - rel[a]) * inv, s1 = (it.hi[a] - rel[a]) * inv;
              if (s0 > s1) std::swap(s0, s1);
              sLo = std::max(sLo, s0);
              sHi = std::min(sHi, s1);
            }
            for (uint32_t p = 0; p < it.planeCount && sLo <= sHi; ++p) {
              const float ra = glm::dot(rel, pl[p].n);
              const float da = ortho ? pl[p].dn : glm::dot(dir, pl[p].n);
              if (std::fabs(da) < 1e-12f) {
                if (ra > pl[p].c) return;
              } else if (da > 0.0f) {
                sHi = std::min(sHi, (pl[p].c - ra) / da);
              } else {
                sLo = std::max(sLo, (pl[p].c - ra) / da);
              }
            }
            if (sLo > sHi) return;
          }
          // Samples k with t_k = tNear + (k + 0.5) step inside [t0 + sLo, t0 + sHi].
          const float lo = (t0 + sLo - rec.tNear) * invStep - 0.5f;
          const float hi = (t0 + sHi - rec.tNear) * invStep - 0.5f;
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
              // Each sample's offset from its own index (not accumulated): the same bytes
              // whatever range a clipped update starts its walk at.
              const float base = rec.tNear + 0.5f * stepMm_ - t0;
              visited += std::max<int64_t>(0, b - a + 1);
              for (int64_t kk = a; kk <= b; ++kk, ++idx) {
                const float dt = base + float(kk) * stepMm_;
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

void SampleCache::setDistanceReach(int seedling, float reachMm) {
  SEED_CHECK(seedling >= 0 && seedling < channels_.seedlings);
  SEED_CHECK(reachMm > 0.0f && reachMm <= channels_.maxDistanceMm);
  reach_[size_t(seedling)] = reachMm;
}

Status SampleCache::setDistanceRange(float maxDistanceMm) {
  if (!(maxDistanceMm > 0.0f && std::isfinite(maxDistanceMm)))
    return Error{"", "maxDistanceMm", "must be a finite number > 0"};
  channels_.maxDistanceMm = maxDistanceMm;
  distScale_ = maxDistanceMm / 254.0f;
  reach_.assign(size_t(channels_.seedlings), maxDistanceMm);
  for (std::vector<uint8_t>& c : dist_) std::fill(c.begin(), c.end(), uint8_t(255));
  return okStatus();
}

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
