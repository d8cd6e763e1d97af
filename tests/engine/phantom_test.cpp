// SPDX-License-Identifier: MIT
#include "engine/io/phantom.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <deque>
#include <vector>

#include <gtest/gtest.h>

namespace seed {
namespace {

uint64_t fnv1a(const std::vector<uint8_t>& bytes, uint64_t h = 1469598103934665603ull) {
  for (uint8_t b : bytes) h = (h ^ b) * 1099511628211ull;
  return h;
}

int64_t maskCount(const VesselPhantom& p) {
  int64_t c = 0;
  for (uint8_t m : p.mask) c += m;
  return c;
}

struct SliceStats {
  int64_t maskVoxels = 0;
  double maskMean = 0;
};

std::vector<SliceStats> perSliceMaskMean(const VesselPhantom& p) {
  const glm::ivec3 d = p.volume.dims();
  std::vector<SliceStats> s(d.z);
  for (int k = 0; k < d.z; ++k) {
    double sum = 0;
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const int64_t v = p.volume.index(i, j, k);
        if (!p.mask[v]) continue;
        ++s[k].maskVoxels;
        sum += p.volume.at(v);
      }
    if (s[k].maskVoxels) s[k].maskMean = sum / double(s[k].maskVoxels);
  }
  return s;
}

// Slices whose vessels read as tissue: mean inside the mask below this is "dark". Tissue is
// ~150 +- 20% and Rician noise adds ~5 at sigma 40; intact vessel slices average > 700.
constexpr double kDarkMean = 300.0;

std::vector<int> darkSlices(const std::vector<SliceStats>& s) {
  std::vector<int> dark;
  for (int k = 0; k < int(s.size()); ++k)
    if (s[k].maskVoxels >= 10 && s[k].maskMean < kDarkMean) dark.push_back(k);
  return dark;
}

bool inMask(const VesselPhantom& p, glm::ivec3 v) {
  const glm::ivec3 d = p.volume.dims();
  if (glm::any(glm::lessThan(v, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(v, d))) return false;
  return p.mask[p.volume.index(v.x, v.y, v.z)] != 0;
}

// Distance (voxels) from v to the nearest voxel centre outside the mask, searched up to `reach`.
double inscribedRadius(const VesselPhantom& p, glm::ivec3 v, int reach = 8) {
  double best2 = 1e30;
  for (int dk = -reach; dk <= reach; ++dk)
    for (int dj = -reach; dj <= reach; ++dj)
      for (int di = -reach; di <= reach; ++di) {
        const double d2 = double(di * di + dj * dj + dk * dk);
        if (d2 < best2 && !inMask(p, v + glm::ivec3(di, dj, dk))) best2 = d2;
      }
  return std::sqrt(best2);
}

glm::ivec3 rounded(glm::vec3 v) { return glm::ivec3(std::lround(v.x), std::lround(v.y), std::lround(v.z)); }

class VesselPhantomDefault : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { phantom_ = new VesselPhantom(makeVesselPhantom({})); }
  static void TearDownTestSuite() {
    delete phantom_;
    phantom_ = nullptr;
  }
  static const VesselPhantom& phantom() { return *phantom_; }
  static VesselPhantom* phantom_;
};
VesselPhantom* VesselPhantomDefault::phantom_ = nullptr;

TEST(VesselPhantom, SameSeedSameBytesOtherSeedDiffers) {
  VesselPhantomParams params;
  params.size = 48;
  params.seed = 7;
  const VesselPhantom a = makeVesselPhantom(params);
  const VesselPhantom b = makeVesselPhantom(params);
  EXPECT_EQ(a.volume.bytes(), b.volume.bytes());
  EXPECT_EQ(a.mask, b.mask);
  EXPECT_EQ(a.rootVoxel, b.rootVoxel);
  EXPECT_EQ(a.aneurysmCenterVoxel, b.aneurysmCenterVoxel);
  params.seed = 8;
  const VesselPhantom c = makeVesselPhantom(params);
  EXPECT_NE(a.volume.bytes(), c.volume.bytes());
  EXPECT_NE(a.mask, c.mask);
}

// Pins the generator across platforms and refactors: the phantom is used as a fixed test scene,
// so its bytes must not drift. Update only on a deliberate change, and say so in the commit.
TEST(VesselPhantom, GoldenHashPinsTheBytes) {
  VesselPhantomParams params;
  params.size = 32;
  params.seed = 1;
  const VesselPhantom p = makeVesselPhantom(params);
  const uint64_t volumeHash = fnv1a(p.volume.bytes());
  const uint64_t maskHash = fnv1a(p.mask);
  EXPECT_EQ(volumeHash, 0xa50b71e4e8dee26bull) << std::hex << "volume 0x" << volumeHash;
  EXPECT_EQ(maskHash, 0x72aca080c8e17000ull) << std::hex << "mask 0x" << maskHash;
}

TEST(VesselPhantom, MaskFractionIsSaneForSeveralSeeds) {
  for (uint64_t seed : {1, 2, 3}) {
    VesselPhantomParams params;
    params.seed = seed;
    const VesselPhantom p = makeVesselPhantom(params);
    ASSERT_EQ(p.mask.size(), size_t(p.volume.dims().x) * 128 * 128);
    const double fraction = double(maskCount(p)) / double(p.mask.size());
    EXPECT_GT(fraction, 0.005) << "seed " << seed;
    EXPECT_LT(fraction, 0.10) << "seed " << seed;
  }
}

TEST_F(VesselPhantomDefault, VolumeIsUint16CubeWithUnitSpacing) {
  const Volume& v = phantom().volume;
  EXPECT_EQ(v.type(), ScalarType::U16);
  EXPECT_EQ(v.dims(), glm::ivec3(128));
  EXPECT_EQ(v.spacingMm(), glm::dvec3(1.0));
  EXPECT_EQ(phantom().mask.size(), size_t(v.geometry().voxelCount()));
}

TEST_F(VesselPhantomDefault, VesselsAreBrightOutsideDropouts) {
  const VesselPhantom& p = phantom();
  const std::vector<int> dark = darkSlices(perSliceMaskMean(p));
  std::vector<uint8_t> isDark(p.volume.dims().z, 0);
  for (int k : dark) isDark[k] = 1;
  double in = 0, out = 0;
  int64_t nIn = 0, nOut = 0;
  const int64_t sliceVoxels = int64_t(p.volume.dims().x) * p.volume.dims().y;
  for (int64_t v = 0; v < int64_t(p.mask.size()); ++v) {
    if (isDark[v / sliceVoxels]) continue;
    if (p.mask[v]) {
      in += p.volume.at(v);
      ++nIn;
    } else {
      out += p.volume.at(v);
      ++nOut;
    }
  }
  in /= double(nIn);
  out /= double(nOut);
  EXPECT_GT(in, 750.0);  // 1000 in the core, ~575 on the wall
  EXPECT_GT(out, 120.0);
  EXPECT_LT(out, 200.0);  // tissue 150 +- 20%, plus a thin partial-volume shell
  EXPECT_GT(in, 4.0 * out);
}

TEST_F(VesselPhantomDefault, DropoutSlicesAreDarkInsideTheMask) {
  const std::vector<SliceStats> stats = perSliceMaskMean(phantom());
  const std::vector<int> dark = darkSlices(stats);
  // Two slabs of two adjacent slices each; every other slice with vessels stays bright.
  ASSERT_EQ(dark.size(), 4u);
  EXPECT_EQ(dark[1], dark[0] + 1);
  EXPECT_EQ(dark[3], dark[2] + 1);
  for (int k = 0; k < int(stats.size()); ++k) {
    if (stats[k].maskVoxels < 10 || std::count(dark.begin(), dark.end(), k)) continue;
    EXPECT_GT(stats[k].maskMean, 600.0) << "slice " << k;
  }
}

TEST(VesselPhantom, DropoutCountFollowsParams) {
  for (int dropouts : {0, 3}) {
    VesselPhantomParams params;
    params.dropouts = dropouts;
    const VesselPhantom p = makeVesselPhantom(params);
    EXPECT_EQ(darkSlices(perSliceMaskMean(p)).size(), size_t(2 * dropouts));
  }
}

TEST_F(VesselPhantomDefault, RootVoxelIsInsideTheMaskAndBright) {
  const VesselPhantom& p = phantom();
  const glm::ivec3 root = rounded(p.rootVoxel);
  EXPECT_EQ(glm::vec3(root), p.rootVoxel) << "a voxel, not a point between voxels";
  ASSERT_TRUE(inMask(p, root));
  EXPECT_GT(p.volume.at(root.x, root.y, root.z), 600.0);
  // Well inside: the root sits on the trunk's axis, radius 4 at size 128.
  EXPECT_GE(inscribedRadius(p, root), 3.0);
}

TEST_F(VesselPhantomDefault, AneurysmIsASphereInTheMask) {
  const VesselPhantom& p = phantom();
  const float r = p.aneurysmRadiusVoxels;
  EXPECT_GE(r, 3.0f);
  EXPECT_LE(r, 5.0f);
  const glm::vec3 c = p.aneurysmCenterVoxel;
  const glm::ivec3 ci = rounded(c);
  ASSERT_TRUE(inMask(p, ci));
  // Every voxel centre inside the stated sphere is in the truth.
  const int reach = int(std::ceil(r));
  for (int dk = -reach; dk <= reach; ++dk)
    for (int dj = -reach; dj <= reach; ++dj)
      for (int di = -reach; di <= reach; ++di) {
        const glm::ivec3 v = ci + glm::ivec3(di, dj, dk);
        const glm::vec3 off = glm::vec3(v) - c;
        if (glm::dot(off, off) <= r * r) {
          EXPECT_TRUE(inMask(p, v)) << v.x << "," << v.y << "," << v.z;
        }
      }
  // Estimated from the mask alone: the nearest outside voxel centre lies in (R, R + sqrt(3)/2]
  // from the centre, and the sac is 3-6 voxels in radius.
  double nearestOutside2 = 1e30;
  for (int dk = -8; dk <= 8; ++dk)
    for (int dj = -8; dj <= 8; ++dj)
      for (int di = -8; di <= 8; ++di) {
        const glm::ivec3 v = ci + glm::ivec3(di, dj, dk);
        const glm::vec3 off = glm::vec3(v) - c;
        if (!inMask(p, v)) nearestOutside2 = std::min(nearestOutside2, double(glm::dot(off, off)));
      }
  const double estimate = std::sqrt(nearestOutside2);
  EXPECT_GT(estimate, r);
  EXPECT_LE(estimate, r + 0.87);
  EXPECT_GE(estimate, 3.0);
  EXPECT_LE(estimate, 6.0);
  EXPECT_GT(p.volume.at(ci.x, ci.y, ci.z), 600.0) << "aneurysm kept clear of dropouts";
}

TEST_F(VesselPhantomDefault, VesselRadiiStayWithinFourVoxels) {
  const VesselPhantom& p = phantom();
  const glm::ivec3 d = p.volume.dims();
  const glm::vec3 c = p.aneurysmCenterVoxel;
  const float keepOut = p.aneurysmRadiusVoxels + 6.0f;
  double widest = 0;
  int64_t thin = 0;  // mask voxels on the axis of a radius <= 1.5 vessel
  for (int k = 1; k < d.z - 1; ++k)
    for (int j = 1; j < d.y - 1; ++j)
      for (int i = 1; i < d.x - 1; ++i) {
        if (!p.mask[p.volume.index(i, j, k)]) continue;
        const glm::vec3 off = glm::vec3(i, j, k) - c;
        if (glm::dot(off, off) < keepOut * keepOut) continue;
        const double r = inscribedRadius(p, {i, j, k}, 6);
        widest = std::max(widest, r);
        if (r >= 1.0 && r <= 1.5) ++thin;
      }
  // Radius 4 tubes: the nearest outside voxel centre is at most ~4 + sqrt(3)/2 from the axis.
  EXPECT_LE(widest, 5.0);
  EXPECT_GE(widest, 3.5);
  EXPECT_GT(thin, 0);
}

// 26-connected component of the mask containing `from` (1 = reached).
std::vector<uint8_t> componentOf(const VesselPhantom& p, glm::ivec3 from) {
  const glm::ivec3 d = p.volume.dims();
  std::vector<uint8_t> seen(p.mask.size(), 0);
  if (!inMask(p, from)) return seen;
  std::deque<glm::ivec3> queue{from};
  seen[p.volume.index(from.x, from.y, from.z)] = 1;
  while (!queue.empty()) {
    const glm::ivec3 v = queue.front();
    queue.pop_front();
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const glm::ivec3 w = v + glm::ivec3(di, dj, dk);
          if (glm::any(glm::lessThan(w, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(w, d))) continue;
          const int64_t idx = p.volume.index(w.x, w.y, w.z);
          if (!p.mask[idx] || seen[idx]) continue;
          seen[idx] = 1;
          queue.push_back(w);
        }
  }
  return seen;
}

TEST_F(VesselPhantomDefault, MaskIsOneTreeThroughTheDropouts) {
  const VesselPhantom& p = phantom();
  const std::vector<uint8_t> tree = componentOf(p, rounded(p.rootVoxel));
  int64_t reached = 0;
  for (uint8_t r : tree) reached += r;
  const int64_t total = maskCount(p);
  EXPECT_GE(double(reached), 0.95 * double(total)) << reached << " of " << total;
  // The sac hangs off a vessel rather than floating beside it.
  const glm::ivec3 c = rounded(p.aneurysmCenterVoxel);
  EXPECT_TRUE(tree[p.volume.index(c.x, c.y, c.z)]) << "aneurysm not attached to the tree";
}

// Rician noise of sigma = noiseSigma * 1000: far from vessels, neighbouring voxels differ by
// noise only (the tissue drift is ~0.1 per voxel), so std(a - b) / sqrt(2) estimates sigma. At
// tissue SNR 150/40 the Rician spread is within a few % of sigma.
double backgroundNoiseEstimate(const VesselPhantom& p) {
  const glm::ivec3 d = p.volume.dims();
  double sum = 0, sum2 = 0;
  int64_t n = 0;
  for (int k = 2; k < d.z - 2; k += 3)
    for (int j = 2; j < d.y - 2; j += 3)
      for (int i = 2; i < d.x - 3; i += 3) {
        bool nearVessel = false;
        for (int dk = -2; dk <= 2 && !nearVessel; ++dk)
          for (int dj = -2; dj <= 2 && !nearVessel; ++dj)
            for (int di = -2; di <= 3 && !nearVessel; ++di) nearVessel = inMask(p, {i + di, j + dj, k + dk});
        if (nearVessel) continue;
        const double diff = p.volume.at(i + 1, j, k) - p.volume.at(i, j, k);
        sum += diff;
        sum2 += diff * diff;
        ++n;
      }
  const double mean = sum / double(n);
  return std::sqrt((sum2 / double(n) - mean * mean) / 2.0);
}

TEST(VesselPhantom, NoiseHasTheRequestedSigma) {
  VesselPhantomParams params;
  params.size = 64;
  params.noiseSigma = 0.04f;
  const double noisy = backgroundNoiseEstimate(makeVesselPhantom(params));
  EXPECT_GT(noisy, 0.85 * 40.0);
  EXPECT_LT(noisy, 1.10 * 40.0);
  params.noiseSigma = 0.0f;
  const double clean = backgroundNoiseEstimate(makeVesselPhantom(params));
  EXPECT_LT(clean, 1.5);  // rounding to integers and the smooth drift only
}

TEST(VesselPhantom, SmallGridsAndDeepTreesWork) {
  VesselPhantomParams params;
  params.size = 16;
  params.branchLevels = 0;
  const VesselPhantom tiny = makeVesselPhantom(params);
  EXPECT_GT(maskCount(tiny), 0);
  EXPECT_TRUE(inMask(tiny, rounded(tiny.rootVoxel)));
  params.size = 64;
  params.branchLevels = 7;
  const VesselPhantom deep = makeVesselPhantom(params);
  EXPECT_TRUE(inMask(deep, rounded(deep.rootVoxel)));
}

TEST(AnalyticVolumes, SlabHoldsSignedDistanceAlongI) {
  const glm::ivec3 dims(21, 5, 4);
  const glm::dvec3 spacing(0.5, 2.0, 3.0);
  const Volume slab = makeSlabVolume(dims, spacing, 2.0f);
  EXPECT_EQ(slab.type(), ScalarType::F32);
  EXPECT_EQ(slab.dims(), dims);
  EXPECT_EQ(slab.spacingMm(), spacing);
  // Box spans i * 0.5 mm for i in [0, 20]: centre at 5 mm (i = 10).
  EXPECT_FLOAT_EQ(float(slab.at(10, 2, 1)), -2.0f);
  EXPECT_FLOAT_EQ(float(slab.at(14, 0, 0)), 0.0f);  // 7 mm: on the surface
  EXPECT_FLOAT_EQ(float(slab.at(0, 4, 3)), 3.0f);   // 0 mm: 5 from centre, 3 outside
  EXPECT_FLOAT_EQ(float(slab.at(20, 1, 2)), 3.0f);
  EXPECT_FLOAT_EQ(float(slab.at(11, 3, 2)), -1.5f);
}

TEST(AnalyticVolumes, SphereHoldsSignedDistanceWithAnisotropicSpacing) {
  const glm::ivec3 dims(11, 21, 6);
  const glm::dvec3 spacing(1.0, 0.5, 2.0);
  const Volume sphere = makeSphereVolume(dims, spacing, 3.0f);
  EXPECT_EQ(sphere.dims(), dims);
  EXPECT_EQ(sphere.spacingMm(), spacing);
  // Centre at (5, 5, 5) mm.
  const glm::dvec3 c(5.0, 5.0, 5.0);
  for (glm::ivec3 v :
       {glm::ivec3(0, 0, 0), glm::ivec3(5, 10, 2), glm::ivec3(5, 10, 4), glm::ivec3(10, 3, 5), glm::ivec3(7, 12, 1)}) {
    const glm::dvec3 p = glm::dvec3(v) * spacing;
    const double expected = glm::length(p - c) - 3.0;
    EXPECT_NEAR(sphere.at(v.x, v.y, v.z), expected, 1e-5) << v.x << "," << v.y << "," << v.z;
  }
  EXPECT_NEAR(sphere.at(5, 10, 2), -2.0, 1e-6);                   // (5, 5, 4) mm: 1 mm from the centre
  EXPECT_NEAR(sphere.at(5, 10, 1), 0.0, 1e-6);                    // (5, 5, 2) mm: on the surface
  EXPECT_NEAR(sphere.at(5, 16, 2), std::sqrt(10.0) - 3.0, 1e-6);  // (5, 8, 4) mm
}

}  // namespace
}  // namespace seed
