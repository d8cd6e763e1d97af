// SPDX-License-Identifier: MIT
// No fused multiply-adds in this file (g++ contracts a*b+c even in ISO C++ mode wherever FMA is
// available, e.g. on aarch64 or with -march=native), so the bytes match on every platform.
#if defined(__clang__)
#pragma clang fp contract(off)
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif
#include "engine/io/phantom.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <random>
#include <string>

#include "engine/base/check.h"

namespace seed {
namespace {

// Same bytes on every platform: mt19937_64's raw output is fixed by the standard, and everything
// downstream uses only + - * / sqrt floor frexp (correctly rounded or exact in IEEE 754), never
// std::*_distribution or libm transcendentals, whose results differ between libraries.

constexpr double kVesselSignal = 1000.0;
constexpr double kTissueSignal = 150.0;
constexpr float kOutside = -1e6f;  // depth of a voxel no tube reaches

double clamp01(double x) { return x < 0 ? 0 : x > 1 ? 1 : x; }

// Natural log from frexp (exact) and the atanh series on a mantissa in [sqrt(1/2), sqrt(2)):
// |s| < 0.172, so terms to s^21 leave an error below 1e-16 relative.
double portableLog(double x) {
  int exponent = 0;
  double m = std::frexp(x, &exponent);
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    exponent -= 1;
  }
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double series = 1.0 / 21.0;
  for (int odd = 19; odd >= 1; odd -= 2) series = series * s2 + 1.0 / odd;
  return double(exponent) * 0.69314718055994530942 + 2.0 * s * series;
}

class Rng {
 public:
  explicit Rng(uint64_t seed) : engine_(seed) {}
  double uniform() { return double(engine_() >> 11) * 0x1.0p-53; }  // [0, 1), 53 bits
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int uniformInt(int lo, int hiInclusive) { return lo + int(uniform() * double(hiInclusive - lo + 1)); }
  // Marsaglia's polar method: two independent standard normals.
  void normalPair(double& a, double& b) {
    double u, v, s;
    do {
      u = 2.0 * uniform() - 1.0;
      v = 2.0 * uniform() - 1.0;
      s = u * u + v * v;
    } while (s >= 1.0 || s == 0.0);
    const double f = std::sqrt(-2.0 * portableLog(s) / s);
    a = u * f;
    b = v * f;
  }
  glm::dvec3 normal3() {
    double a, b, c, unused;
    normalPair(a, b);
    normalPair(c, unused);
    return {a, b, c};
  }
  // A unit vector perpendicular to the unit vector `axis`.
  glm::dvec3 perpendicular(const glm::dvec3& axis) {
    for (;;) {
      glm::dvec3 r = normal3();
      r -= axis * glm::dot(r, axis);
      const double len = std::sqrt(glm::dot(r, r));
      if (len > 1e-3) return r / len;
    }
  }

 private:
  std::mt19937_64 engine_;
};

glm::dvec3 normalized(const glm::dvec3& v) { return v / std::sqrt(glm::dot(v, v)); }

struct Segment {
  glm::dvec3 a, b;          // centreline end points, voxel coordinates
  double radiusA, radiusB;  // tube radius at a and b, voxels (linear in between)
};

struct Branch {
  int level = 0;
  int firstSegment = 0, segmentCount = 0;
};

struct VesselTree {
  std::vector<Segment> segments;
  std::vector<Branch> branches;
  glm::ivec3 rootVoxel{0};
};

struct Aneurysm {
  glm::dvec3 center{0.0};
  double radius = 0;
};

class TreeGrower {
 public:
  TreeGrower(int size, int levels, Rng& rng) : n_(size), levels_(levels), rng_(rng) {}

  VesselTree grow() {
    // The root trunk enters through the k = 0 face near the middle and heads up along +k.
    const glm::dvec3 start(0.5 * (n_ - 1) + rng_.uniform(-0.08, 0.08) * n_,
                           0.5 * (n_ - 1) + rng_.uniform(-0.08, 0.08) * n_, 0.0);
    const glm::dvec3 dir = normalized(glm::dvec3(rng_.uniform(-0.15, 0.15), rng_.uniform(-0.15, 0.15), 1.0));
    const double rootRadius = std::clamp(n_ / 32.0, 2.0, 4.0);
    growBranch(start, dir, 0, rootRadius);
    // A voxel on the (straight, see growBranch) start of the trunk, a few radii in.
    const glm::dvec3 root = start + dir * std::max(rootRadius + 3.0, 0.1 * n_);
    tree_.rootVoxel = glm::ivec3(std::floor(root.x + 0.5), std::floor(root.y + 0.5), std::floor(root.z + 0.5));
    return std::move(tree_);
  }

 private:
  static constexpr double kStepVoxels = 1.5;

  bool inside(const glm::dvec3& p) const {
    return p.x >= 0 && p.y >= 0 && p.z >= 0 && p.x <= n_ - 1 && p.y <= n_ - 1 && p.z <= n_ - 1;
  }

  void growBranch(glm::dvec3 p, glm::dvec3 dir, int level, double radius) {
    double shrink = 1.0;  // 0.8^level without pow (see the note on determinism)
    for (int l = 0; l < level; ++l) shrink *= 0.8;
    const double lengthVoxels = std::max(4.0, 0.55 * n_ * shrink);
    const int steps = int(std::ceil(lengthVoxels / kStepVoxels));
    const double endRadius = std::max(1.0, radius * 0.95);
    const double margin = 0.22 * n_;
    // Thick vessels bend gently, thin ones wander more.
    const double bendNoise = 0.008 + 0.005 * level;
    Branch branch{level, int(tree_.segments.size()), 0};
    glm::dvec3 bend(0.0);  // angular velocity, radians per voxel: smooth random curvature
    bool leftBox = false;
    for (int s = 0; s < steps; ++s) {
      // The trunk stays straight for its first stretch so the root voxel sits on its axis.
      const bool straight = level == 0 && s * kStepVoxels < 0.1 * n_ + 8.0;
      if (!straight) bend = 0.85 * bend + bendNoise * rng_.normal3();
      glm::dvec3 d = dir + glm::cross(bend, dir) * kStepVoxels;
      // Soft walls: bend back towards the middle near the faces (the trunk's entry excepted).
      for (int axis = 0; axis < 3 && !straight; ++axis) {
        if (p[axis] < margin) d[axis] += 0.15 * (margin - p[axis]) / margin;
        if (p[axis] > n_ - 1 - margin) d[axis] -= 0.15 * (p[axis] - (n_ - 1 - margin)) / margin;
      }
      dir = normalized(d);
      const glm::dvec3 next = p + dir * kStepVoxels;
      if (!inside(next)) {
        leftBox = true;
        break;
      }
      const double t0 = double(s) / steps, t1 = double(s + 1) / steps;
      tree_.segments.push_back({p, next, radius + (endRadius - radius) * t0, radius + (endRadius - radius) * t1});
      p = next;
    }
    branch.segmentCount = int(tree_.segments.size()) - branch.firstSegment;
    if (branch.segmentCount > 0) tree_.branches.push_back(branch);
    if (leftBox || level >= levels_) return;
    // Bifurcation: two children spread about a random axis, thinner by about Murray's 2^(-1/3).
    const glm::dvec3 spread = rng_.perpendicular(dir);
    const double tanA = rng_.uniform(0.45, 0.95), tanB = rng_.uniform(0.45, 0.95);
    const double rA = std::max(1.0, endRadius * rng_.uniform(0.78, 0.9));
    const double rB = std::max(1.0, endRadius * rng_.uniform(0.78, 0.9));
    growBranch(p, normalized(dir + tanA * spread), level + 1, rA);
    growBranch(p, normalized(dir - tanB * spread), level + 1, rB);
  }

  int n_, levels_;
  Rng& rng_;
  VesselTree tree_;
};

// A sphere bulging from the side of a mid-level vessel; its centre sits 0.6 R outside the wall
// so the neck overlaps the tube and the sac joins the tree.
Aneurysm placeAneurysm(const VesselTree& tree, int n, int levels, Rng& rng) {
  Aneurysm a;
  a.radius = rng.uniform(3.0, 5.0);
  const int wantLevel = levels / 2;
  std::vector<int> candidates;
  for (int b = 0; b < int(tree.branches.size()); ++b)
    if (tree.branches[b].level == wantLevel && tree.branches[b].segmentCount >= 3) candidates.push_back(b);
  if (candidates.empty())
    for (int b = 0; b < int(tree.branches.size()); ++b) candidates.push_back(b);
  const double lo = a.radius + 1.0, hi = n - 2.0 - a.radius;
  for (int attempt = 0; attempt < 64; ++attempt) {
    const Branch& br = tree.branches[candidates[rng.uniformInt(0, int(candidates.size()) - 1)]];
    const int index = br.firstSegment + rng.uniformInt(br.segmentCount / 3, (2 * br.segmentCount) / 3);
    const Segment& s = tree.segments[index];
    const glm::dvec3 axis = normalized(s.b - s.a);
    const glm::dvec3 side = rng.perpendicular(axis);
    a.center = s.a + side * (s.radiusA + 0.6 * a.radius);
    if (a.center.x >= lo && a.center.y >= lo && a.center.z >= lo && a.center.x <= hi && a.center.y <= hi &&
        a.center.z <= hi)
      return a;
  }
  a.center = glm::clamp(a.center, glm::dvec3(lo), glm::dvec3(std::max(lo, hi)));  // tiny grids
  return a;
}

// depth = radius - distance to the centreline (voxels), kept as the maximum over all shapes;
// only voxels in the segment's bounding box are visited.
void rasterizeSegment(const Segment& s, int n, std::vector<float>& depth) {
  const double reach = std::max(s.radiusA, s.radiusB) + 1.0;
  const glm::ivec3 lo = glm::max(glm::ivec3(glm::floor(glm::min(s.a, s.b) - reach)), glm::ivec3(0));
  const glm::ivec3 hi = glm::min(glm::ivec3(glm::ceil(glm::max(s.a, s.b) + reach)), glm::ivec3(n - 1));
  const glm::dvec3 ab = s.b - s.a;
  const double abLen2 = glm::dot(ab, ab);
  for (int k = lo.z; k <= hi.z; ++k)
    for (int j = lo.y; j <= hi.y; ++j)
      for (int i = lo.x; i <= hi.x; ++i) {
        const glm::dvec3 ap = glm::dvec3(i, j, k) - s.a;
        const double t = abLen2 > 0 ? clamp01(glm::dot(ap, ab) / abLen2) : 0.0;
        const glm::dvec3 off = ap - ab * t;
        const double d = std::sqrt(glm::dot(off, off));
        const float value = float(s.radiusA + (s.radiusB - s.radiusA) * t - d);
        float& cell = depth[(size_t(k) * n + j) * n + i];
        if (value > cell) cell = value;
      }
}

void rasterizeSphere(const Aneurysm& a, int n, std::vector<float>& depth) {
  rasterizeSegment({a.center, a.center, a.radius, a.radius}, n, depth);
}

// Per k slice: 1 if the slice lies in a dropout slab. Slabs are 2 slices thick, cross at least
// one vessel, and keep clear of the root voxel, the aneurysm and each other.
std::vector<uint8_t> chooseDropouts(int n, int count, const std::vector<int64_t>& maskPerSlice, int rootK,
                                    const Aneurysm& a, Rng& rng) {
  std::vector<uint8_t> dropped(n, 0);
  const int lo = std::max(rootK + 3, n / 5), hi = n - 3;
  int placed = 0;
  for (int attempt = 0; attempt < 400 && placed < count && lo <= hi; ++attempt) {
    const int k = rng.uniformInt(lo, hi);
    if (maskPerSlice[k] == 0 || maskPerSlice[k + 1] == 0) continue;
    if (k + 1 >= a.center.z - a.radius - 2 && k <= a.center.z + a.radius + 2) continue;
    bool clear = true;
    for (int q = std::max(0, k - 4); q <= std::min(n - 1, k + 5); ++q) clear = clear && !dropped[q];
    if (!clear) continue;
    dropped[k] = dropped[k + 1] = 1;
    ++placed;
  }
  return dropped;
}

// Smooth tissue drift: separable products of 1-D value-noise curves (random knots, smoothstep
// in between) tabulated per axis, about +-20% around kTissueSignal.
class Background {
 public:
  Background(int n, Rng& rng) {
    for (int term = 0; term < kTerms; ++term)
      for (int axis = 0; axis < 3; ++axis) curves_[term][axis] = curve(n, rng);
  }
  double at(int i, int j, int k) const {
    double sum = 0;
    for (int t = 0; t < kTerms; ++t) sum += curves_[t][0][i] * curves_[t][1][j] * curves_[t][2][k];
    return kTissueSignal * (1.0 + 0.2 * sum / kTerms);
  }

 private:
  static constexpr int kTerms = 3;
  static std::vector<double> curve(int n, Rng& rng) {
    const int knots = 4;
    double value[knots + 1];
    for (double& v : value) v = rng.uniform(-1.0, 1.0);
    std::vector<double> c(n);
    for (int x = 0; x < n; ++x) {
      const double u = double(x) / double(n - 1) * knots;
      const int cell = std::min(int(u), knots - 1);
      const double f = u - cell, w = f * f * (3.0 - 2.0 * f);
      c[x] = value[cell] + (value[cell + 1] - value[cell]) * w;
    }
    return c;
  }
  std::vector<double> curves_[kTerms][3];
};

VolumeGeometry analyticGeometry(glm::ivec3 dims, glm::dvec3 spacingMm) {
  SEED_CHECK(dims.x >= 1 && dims.y >= 1 && dims.z >= 1);
  SEED_CHECK(spacingMm.x > 0 && spacingMm.y > 0 && spacingMm.z > 0);
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacingMm;
  return g;
}

// Box centre in mm, the box spanning voxel centres [0, (dims-1) * spacing].
glm::dvec3 boxCenterMm(glm::ivec3 dims, glm::dvec3 spacingMm) { return glm::dvec3(dims - 1) * spacingMm * 0.5; }

}  // namespace

VesselPhantom makeVesselPhantom(const VesselPhantomParams& params) {
  SEED_CHECK_GE(params.size, 16);
  SEED_CHECK_GE(params.branchLevels, 0);
  SEED_CHECK_GE(params.dropouts, 0);
  SEED_CHECK(params.noiseSigma >= 0.0f);
  const int n = params.size;
  Rng shapeRng(params.seed);
  Rng noiseRng(params.seed ^ 0x9E3779B97F4A7C15ull);

  // 1. Centrelines, the aneurysm, then the signed depth r - d inside every shape.
  const VesselTree tree = TreeGrower(n, params.branchLevels, shapeRng).grow();
  const Aneurysm aneurysm = placeAneurysm(tree, n, params.branchLevels, shapeRng);
  std::vector<float> depth(size_t(n) * n * n, kOutside);
  for (const Segment& s : tree.segments) rasterizeSegment(s, n, depth);
  rasterizeSphere(aneurysm, n, depth);

  std::vector<uint8_t> mask(depth.size());
  std::vector<int64_t> maskPerSlice(n, 0);
  for (size_t v = 0; v < depth.size(); ++v) {
    mask[v] = depth[v] >= 0.0f ? 1 : 0;
    maskPerSlice[v / (size_t(n) * n)] += mask[v];
  }

  // 2. Dropouts, then 3. signal with partial volume, tissue drift and Rician noise, in one pass
  // in index order (the noise stream is consumed voxel by voxel).
  const std::vector<uint8_t> dropped =
      chooseDropouts(n, params.dropouts, maskPerSlice, tree.rootVoxel.z, aneurysm, shapeRng);
  const Background background(n, shapeRng);
  const double sigma = double(params.noiseSigma) * kVesselSignal;
  std::vector<uint8_t> bytes(depth.size() * 2);
  size_t v = 0;
  for (int k = 0; k < n; ++k) {
    for (int j = 0; j < n; ++j) {
      for (int i = 0; i < n; ++i, ++v) {
        const double tissue = background.at(i, j, k);
        // Partial volume: coverage ramps over one voxel across the wall, 0.5 on the surface.
        const double coverage = dropped[k] ? 0.0 : clamp01(double(depth[v]) + 0.5);
        double signal = tissue + (kVesselSignal - tissue) * coverage;
        if (sigma > 0) {
          double re, im;
          noiseRng.normalPair(re, im);
          re = signal + sigma * re;
          im = sigma * im;
          signal = std::sqrt(re * re + im * im);
        }
        const double rounded = std::floor(signal + 0.5);
        const uint16_t value = uint16_t(rounded > 65535.0 ? 65535.0 : rounded);
        std::memcpy(&bytes[2 * v], &value, 2);
      }
    }
  }
  VolumeGeometry g;
  g.dims = glm::ivec3(n);
  return VesselPhantom{
      Volume(g, ScalarType::U16, std::move(bytes), "vessel-phantom-seed" + std::to_string(params.seed)),
      std::move(mask), glm::vec3(aneurysm.center), float(aneurysm.radius), glm::vec3(tree.rootVoxel)};
}

Volume makeSlabVolume(glm::ivec3 dims, glm::dvec3 spacingMm, float halfThicknessMm) {
  const VolumeGeometry g = analyticGeometry(dims, spacingMm);
  const double centerMm = boxCenterMm(dims, spacingMm).x;
  std::vector<float> values(size_t(g.voxelCount()));
  size_t at = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        values[at++] = float(std::abs(i * spacingMm.x - centerMm) - double(halfThicknessMm));
  return Volume::fromFloats(g, values, "slab");
}

Volume makeSphereVolume(glm::ivec3 dims, glm::dvec3 spacingMm, float radiusMm) {
  const VolumeGeometry g = analyticGeometry(dims, spacingMm);
  const glm::dvec3 c = boxCenterMm(dims, spacingMm);
  std::vector<float> values(size_t(g.voxelCount()));
  size_t at = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::dvec3 d = glm::dvec3(i, j, k) * spacingMm - c;
        values[at++] = float(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) - double(radiusMm));
      }
  return Volume::fromFloats(g, values, "sphere");
}

}  // namespace seed
