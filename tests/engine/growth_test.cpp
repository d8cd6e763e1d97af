// SPDX-License-Identifier: MIT
#include "engine/grow/growth.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/flood_fill.h"

#include "tests/engine/test_scenes.h"

#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"

namespace seed {
namespace {

using testing::floatVolume;

std::shared_ptr<const Volume> randomVolume(glm::ivec3 d, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(size_t(d.x) * d.y * d.z);
  for (float& x : v) x = u(rng);
  return floatVolume(d, v);
}

// The oracle: plain 26-connected BFS flood fill from seed over voxels where inside(index). The
// seed itself is always in (the paper's queue starts with it).

std::vector<uint8_t> grownMask(const Growth& g, int64_t voxels) {
  std::vector<uint8_t> m(size_t(voxels), 0);
  for (const GrownVoxel& v : g.timeline()) {
    EXPECT_EQ(m[v.index], 0) << "voxel grown twice: " << v.index;
    m[v.index] = 1;
  }
  return m;
}

Growth mustCreate(const Sampler& s, const PriorityField* vessel, const GrowthSettings& gs) {
  Result<Growth> g = Growth::create(s, vessel, gs);
  SEED_CHECK(g.ok());
  return std::move(g).value();
}

GrowthSettings rangeSettings(glm::ivec3 seedVoxel, float lo, float hi) {
  GrowthSettings gs;
  gs.seedVoxel = seedVoxel;
  gs.material.lo = lo;
  gs.material.hi = hi;
  gs.eligibility = 0.5f;
  return gs;
}

TEST(Growth, FlatPriorityEqualsBfsFloodFillOnPhantom) {
  VesselPhantomParams p;
  p.size = 64;
  p.dropouts = 0;  // a bigger connected tree
  VesselPhantom ph = makeVesselPhantom(p);
  const glm::ivec3 seedVoxel(ph.rootVoxel);
  auto vol = std::make_shared<const Volume>(std::move(ph.volume));
  Sampler s(vol, 0);
  const float lo = 500, hi = 65535;
  const auto expect = testing::floodFill(vol->dims(), seedVoxel, [&](int64_t i) {
    const double v = vol->at(i);
    return v >= lo && v <= hi;
  });
  Growth g = mustCreate(s, nullptr, rangeSettings(seedVoxel, lo, hi));
  g.advance(int64_t(1) << 40);
  EXPECT_EQ(g.stop(), GrowthStop::Exhausted);
  EXPECT_EQ(g.queueSize(), 0);
  const auto got = grownMask(g, vol->geometry().voxelCount());
  EXPECT_GT(std::count(got.begin(), got.end(), 1), 1000);
  EXPECT_EQ(got, expect);
  // The same set through the hard value range instead of the classification threshold.
  GrowthSettings hard = rangeSettings(seedVoxel, 0, 1e9f);
  hard.useValueRange = true;
  hard.rangeLo = lo;
  hard.rangeHi = hi;
  hard.eligibility = 0;
  Growth h = mustCreate(s, nullptr, hard);
  h.advance(int64_t(1) << 40);
  EXPECT_EQ(grownMask(h, vol->geometry().voxelCount()), expect);
}

TEST(Growth, FlatPriorityEqualsBfsFloodFillOnRandomVolumes) {
  const glm::ivec3 d{23, 19, 17};
  for (uint32_t rs : {1u, 2u, 3u}) {
    auto vol = randomVolume(d, rs);
    Sampler s(vol, 1);
    for (glm::ivec3 seedVoxel :
         {glm::ivec3(0, 0, 0), glm::ivec3(22, 18, 16), glm::ivec3(11, 0, 8), glm::ivec3(11, 9, 8)}) {
      // 20% occupancy: above the 26-connected percolation threshold (~10%), with holes.
      const float lo = 0.8f, hi = 1.0f;
      const auto expect =
          testing::floodFill(d, seedVoxel, [&](int64_t i) { return vol->at(i) >= lo && vol->at(i) <= hi; });
      Growth g = mustCreate(s, nullptr, rangeSettings(seedVoxel, lo, hi));
      g.advance(int64_t(1) << 40);
      EXPECT_EQ(grownMask(g, vol->geometry().voxelCount()), expect)
          << "rng seed " << rs << " seed voxel " << seedVoxel.x << "," << seedVoxel.y << "," << seedVoxel.z;
    }
  }
}

// Position only, everything eligible: voxels come out by nondecreasing distance in mm (every
// voxel has a 26-neighbour strictly closer to the seed, so no closer voxel waits behind a wall).
TEST(Growth, PositionOnlyGrowsByNondecreasingDistanceInMm) {
  const glm::ivec3 d{20, 16, 12};
  const glm::dvec3 spacing{1.0, 2.0, 0.5};
  auto vol = floatVolume(d, std::vector<float>(size_t(d.x) * d.y * d.z, 7.0f), spacing);
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = {5, 9, 3};
  gs.weights = {0, 0, 1, 0};
  gs.positionFalloffMm = 100;
  gs.eligibility = 0;
  Growth g = mustCreate(s, nullptr, gs);
  g.advance(1 << 30);
  ASSERT_EQ(g.size(), vol->geometry().voxelCount());
  double last = -1;
  for (int64_t t = 0; t < g.size(); ++t) {
    const glm::dvec3 dm = glm::dvec3(g.voxelOf(g.voxelAt(t).index) - gs.seedVoxel) * spacing;
    const double dist = glm::length(dm);
    ASSERT_GE(dist, last - 1e-4) << "step " << t;
    last = dist;
  }
  EXPECT_EQ(g.voxelAt(0).index, uint32_t(vol->index(5, 9, 3)));
}

// Each popped voxel is the best (priority, then the nearer shell around the seed, then first met)
// of the brute-force frontier: eligible voxels adjacent to the grown set and not grown yet; the
// seed first. "First met": in the order grown voxels meet their neighbours (dz, dy, dx loops).
// Quantized values make many equal priorities: the tie-breaks are exercised.
void checkPopsBestFrontierVoxel(bool quantized) {
  const glm::ivec3 d{11, 10, 9};
  auto vol = randomVolume(d, 7);
  if (quantized) {
    std::vector<float> q(size_t(vol->geometry().voxelCount()));
    for (size_t i = 0; i < q.size(); ++i) q[i] = std::round(float(vol->at(int64_t(i))) * 2) / 2;
    vol = floatVolume(d, q);
  }
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = {5, 5, 4};
  gs.weights = quantized ? PriorityWeights{1, 0, 0, 0} : PriorityWeights{2, 1, 1, 0};
  gs.material = {MaterialSource::ValueRange, 0.4f, 0.8f, 0.2f, {}};
  gs.positionFalloffMm = 8;
  gs.eligibility = quantized ? 0.0f : 0.3f;
  Growth g = mustCreate(s, nullptr, gs);
  PriorityFunction f(s, nullptr, gs.weights, gs.material, gs.seedVoxel, gs.positionFalloffMm);
  const int64_t n = vol->geometry().voxelCount();
  std::vector<uint8_t> grown(n, 0);
  std::vector<int64_t> met(n, -1);
  int64_t metCount = 0;
  int64_t steps = 0;
  for (;; ++steps) {
    float bestP = -1;
    uint32_t bestShell = 0;
    int64_t best = -1;
    for (int64_t i = 0; i < n; ++i) {
      if (grown[i]) continue;
      const glm::ivec3 v = g.voxelOf(uint32_t(i));
      bool adjacent = steps == 0 && v == gs.seedVoxel;
      for (int dz = -1; dz <= 1 && !adjacent; ++dz)
        for (int dy = -1; dy <= 1 && !adjacent; ++dy)
          for (int dx = -1; dx <= 1 && !adjacent; ++dx) {
            const glm::ivec3 q = v + glm::ivec3(dx, dy, dz);
            if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= d.x || q.y >= d.y || q.z >= d.z) continue;
            adjacent = grown[vol->index(q.x, q.y, q.z)];
          }
      if (!adjacent) continue;
      const float p = f(i, v, s.voxelValue(v.x, v.y, v.z));
      const uint32_t shell = growthDistanceKey(v, gs.seedVoxel, s.spacingMm());
      if (steps == 0 || (p >= gs.eligibility && (p > bestP || (p == bestP && shell < bestShell) ||
                                                 (p == bestP && shell == bestShell && met[i] < met[best])))) {
        bestP = p;
        bestShell = shell;
        best = i;
      }
    }
    const std::vector<GrownVoxel> got = g.advance(1);
    if (best < 0) {
      EXPECT_TRUE(got.empty());
      break;
    }
    ASSERT_EQ(got.size(), 1u) << "step " << steps;
    ASSERT_EQ(got[0].index, uint32_t(best)) << "step " << steps;
    ASSERT_EQ(got[0].priority, bestP);
    grown[best] = 1;
    const glm::ivec3 b = g.voxelOf(uint32_t(best));
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const glm::ivec3 q = b + glm::ivec3(dx, dy, dz);
          if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= d.x || q.y >= d.y || q.z >= d.z) continue;
          const int64_t qi = vol->index(q.x, q.y, q.z);
          if (!grown[qi] && met[qi] < 0) met[qi] = metCount++;
        }
  }
  EXPECT_GT(steps, 50);
  EXPECT_EQ(g.stop(), GrowthStop::Exhausted);
}

TEST(Growth, EachStepPopsTheBestFrontierVoxel) { checkPopsBestFrontierVoxel(false); }
TEST(Growth, EqualPrioritiesPopNearerShellThenFirstMet) { checkPopsBestFrontierVoxel(true); }

GrowthSettings mixedSettings(glm::ivec3 seedVoxel) {
  GrowthSettings gs;
  gs.seedVoxel = seedVoxel;
  gs.weights = {1, 0.5f, 0.5f, 0};
  gs.material = {MaterialSource::ValueRange, 0.3f, 1.0f, 0.1f, {}};
  gs.positionFalloffMm = 20;
  gs.eligibility = 0.4f;
  return gs;
}

// Random volumes get one bright voxel at the centre so the seed is eligible.
std::shared_ptr<const Volume> randomVolumeBrightCentre(glm::ivec3 d, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<float> v(size_t(d.x) * d.y * d.z);
  for (float& x : v) x = u(rng);
  v[(size_t(d.z / 2) * d.y + d.y / 2) * d.x + d.x / 2] = 1.0f;
  return floatVolume(d, v);
}

TEST(Growth, IsDeterministic) {
  auto vol = randomVolumeBrightCentre({30, 30, 30}, 11);
  Sampler s(vol, 0);
  Growth a = mustCreate(s, nullptr, mixedSettings({15, 15, 15}));
  Growth b = mustCreate(s, nullptr, mixedSettings({15, 15, 15}));
  a.advance(3000);
  for (int i = 0; i < 30; ++i) b.advance(100);  // chunking does not matter
  ASSERT_EQ(a.size(), 3000);
  EXPECT_EQ(a.timeline(), b.timeline());
}

// Rewind then continue equals growing the prefix directly then continuing (same or new settings).
TEST(Growth, RewindThenContinueEqualsDirectGrowth) {
  auto vol = randomVolumeBrightCentre({30, 30, 30}, 12);
  Sampler s(vol, 0);
  const GrowthSettings s1 = mixedSettings({15, 15, 15});
  GrowthSettings s2 = s1;
  s2.weights = {1, 0, 2, 0};
  s2.eligibility = 0.3f;

  Growth full = mustCreate(s, nullptr, s1);
  full.advance(500);
  Growth rewound = mustCreate(s, nullptr, s1);
  rewound.advance(500);
  rewound.truncate(200);
  ASSERT_EQ(rewound.size(), 200);
  rewound.advance(300);
  EXPECT_EQ(rewound.timeline(), full.timeline());  // same settings: the same timeline again

  Growth direct = mustCreate(s, nullptr, s1);
  direct.advance(200);
  ASSERT_TRUE(direct.setSettings(s2).ok());
  direct.advance(2000);
  rewound.truncate(200);
  ASSERT_TRUE(rewound.setSettings(s2).ok());
  rewound.advance(2000);
  EXPECT_EQ(rewound.timeline(), direct.timeline());
  EXPECT_NE(rewound.timeline(), full.timeline());
  for (int64_t t = 0; t < 200; ++t) ASSERT_EQ(direct.voxelAt(t), full.voxelAt(t));
  rewound.truncate(0);
  EXPECT_EQ(rewound.size(), 0);
  rewound.advance(500);
  Growth fresh = mustCreate(s, nullptr, s2);
  fresh.advance(500);
  EXPECT_EQ(rewound.timeline(), fresh.timeline());  // rewound to 0: a fresh growth with s2
}

TEST(Growth, StopsAtBudgetAndAtFloor) {
  auto vol = floatVolume({20, 20, 20}, std::vector<float>(8000, 1.0f));
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = {10, 10, 10};
  gs.weights = {0, 0, 1, 0};
  gs.positionFalloffMm = 10;
  gs.eligibility = 0;
  gs.maxVoxels = 100;
  Growth g = mustCreate(s, nullptr, gs);
  EXPECT_EQ(g.advance(1000).size(), 100u);
  EXPECT_EQ(g.stop(), GrowthStop::Budget);
  EXPECT_TRUE(g.advance(10).empty());
  EXPECT_EQ(g.size(), 100);

  gs.maxVoxels = 0;
  gs.priorityFloor = 0.5f;  // the ball of radius 5 mm
  Growth f = mustCreate(s, nullptr, gs);
  f.advance(100000);
  EXPECT_EQ(f.stop(), GrowthStop::BelowFloor);
  int64_t inBall = 0;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) inBall += glm::length(glm::vec3(i - 10, j - 10, k - 10)) <= 5.0f;
  EXPECT_EQ(f.size(), inBall);
  for (const GrownVoxel& v : f.timeline()) ASSERT_GE(v.priority, 0.5f);
}

TEST(Growth, SeedsOnCornersAndBordersGrowEverything) {
  const glm::ivec3 d{7, 5, 4};
  auto vol = floatVolume(d, std::vector<float>(140, 3.0f));
  Sampler s(vol, 1);
  for (int c = 0; c < 8; ++c) {
    const glm::ivec3 seedVoxel{c & 1 ? d.x - 1 : 0, c & 2 ? d.y - 1 : 0, c & 4 ? d.z - 1 : 0};
    Growth g = mustCreate(s, nullptr, rangeSettings(seedVoxel, 0, 10));
    g.advance(1000);
    EXPECT_EQ(g.size(), 140) << c;
    const auto m = grownMask(g, 140);
    EXPECT_EQ(std::count(m.begin(), m.end(), 1), 140);
  }
  // A one-voxel volume and a one-voxel-thick plane.
  auto one = floatVolume({1, 1, 1}, {5.0f});
  Sampler s1(one, 1);
  Growth g1 = mustCreate(s1, nullptr, rangeSettings({0, 0, 0}, 0, 10));
  EXPECT_EQ(g1.advance(10).size(), 1u);
  auto plane = floatVolume({9, 1, 6}, std::vector<float>(54, 5.0f));
  Sampler sp(plane, 1);
  Growth gp = mustCreate(sp, nullptr, rangeSettings({8, 0, 5}, 0, 10));
  EXPECT_EQ(gp.advance(100).size(), 54u);
}

// A star: one-voxel-wide rays from the centre along all 26 directions, reaching the border.
// Each ray is connected only through its own offset, so a missing offset loses a ray.
TEST(Growth, FollowsAllTwentySixNeighbourDirections) {
  const glm::ivec3 d{9, 9, 9};
  std::vector<float> v(729, 0.0f);
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx)
        for (int r = 0; r <= 4; ++r) v[size_t((4 + r * dz) * 81 + (4 + r * dy) * 9 + 4 + r * dx)] = 1.0f;
  auto vol = floatVolume(d, v);
  Sampler s(vol, 1);
  Growth g = mustCreate(s, nullptr, rangeSettings({4, 4, 4}, 0.5f, 1.5f));
  g.advance(10000);
  EXPECT_EQ(g.size(), 1 + 26 * 4);
}

TEST(Growth, SeedOutsideVolumeOrBadSettingsIsAnError) {
  auto vol = floatVolume({4, 4, 4}, std::vector<float>(64, 1.0f));
  Sampler s(vol, 1);
  for (glm::ivec3 bad : {glm::ivec3(-1, 0, 0), glm::ivec3(4, 0, 0), glm::ivec3(0, 0, 9)}) {
    Result<Growth> g = Growth::create(s, nullptr, rangeSettings(bad, 0, 2));
    ASSERT_FALSE(g.ok());
    EXPECT_EQ(g.error().field, "seedVoxel");
  }
  GrowthSettings gs = rangeSettings({1, 1, 1}, 0, 2);
  gs.weights = {0, 0, 0, 1};
  EXPECT_EQ(Growth::create(s, nullptr, gs).error().field, "weights.vesselness");
  gs.weights = {0, 0, 0, 0};
  EXPECT_EQ(Growth::create(s, nullptr, gs).error().field, "weights");
  gs.weights = {0, 0, 1, 0};
  gs.positionFalloffMm = 0;
  EXPECT_EQ(Growth::create(s, nullptr, gs).error().field, "positionFalloffMm");
  Growth ok = mustCreate(s, nullptr, rangeSettings({1, 1, 1}, 0, 2));
  EXPECT_FALSE(ok.setSettings(gs).ok());
  EXPECT_EQ(ok.settings(), rangeSettings({1, 1, 1}, 0, 2));  // unchanged on Error
}

TEST(Growth, ConstantAndEmptyVolumes) {
  auto vol = floatVolume({6, 6, 6}, std::vector<float>(216, 42.0f));
  Sampler s(vol, 1);
  GrowthSettings gs = rangeSettings({2, 3, 4}, 0, 100);
  gs.weights = {1, 1, 0, 0};  // zero max gradient: the gradient term is 0, not NaN
  gs.eligibility = 0.5f;
  Growth g = mustCreate(s, nullptr, gs);
  g.advance(1000);
  EXPECT_EQ(g.size(), 216);
  for (const GrownVoxel& v : g.timeline()) ASSERT_EQ(v.priority, 0.5f);
  // Nothing of the material: the seed is not eligible, it alone grows, and the stop says why.
  Growth e = mustCreate(s, nullptr, rangeSettings({2, 3, 4}, 50, 100));
  EXPECT_EQ(e.advance(1000).size(), 1u);
  EXPECT_EQ(e.stop(), GrowthStop::Exhausted);
  EXPECT_EQ(e.voxelAt(0).index, uint32_t(vol->index(2, 3, 4)));
  const std::string why = e.whyStopped();
  EXPECT_NE(why.find("only the seed grew"), std::string::npos) << why;
  EXPECT_NE(why.find("classification 0 x weight 1: value 42 vs material [50, 100]"), std::string::npos) << why;
  EXPECT_NE(why.find("priority 0 < eligibility 0.5"), std::string::npos) << why;
}

TEST(Growth, NaNVoxelsAreNeverGrown) {
  const glm::ivec3 d{10, 10, 10};
  std::vector<float> v(1000, 5.0f);
  for (size_t i = 0; i < v.size(); i += 7) v[i] = NAN;
  v[size_t(1) + 10 * 1 + 100 * 1] = 5.0f;
  auto vol = floatVolume(d, v);
  Sampler s(vol, 1);  // NaN reads back as the finite minimum (5): eligible by value alone
  const auto expect = testing::floodFill(d, {1, 1, 1}, [&](int64_t i) { return !std::isnan(v[i]); });
  Growth g = mustCreate(s, nullptr, rangeSettings({1, 1, 1}, 0, 10));
  g.advance(100000);
  EXPECT_EQ(grownMask(g, 1000), expect);
  EXPECT_LT(g.size(), 1000 - 100);
}

TEST(Growth, PositionTermUsesAnisotropicSpacing) {
  const glm::ivec3 d{21, 21, 21};
  auto vol = floatVolume(d, std::vector<float>(9261, 1.0f), {1.0, 1.0, 4.0});
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = {10, 10, 10};
  gs.weights = {0, 0, 1, 0};
  gs.positionFalloffMm = 16;
  gs.eligibility = 0.5f;  // within 8 mm: 8 voxels along i and j, 2 along k
  Growth g = mustCreate(s, nullptr, gs);
  g.advance(100000);
  glm::ivec3 lo(100), hi(-100);
  for (const GrownVoxel& v : g.timeline()) {
    lo = glm::min(lo, g.voxelOf(v.index));
    hi = glm::max(hi, g.voxelOf(v.index));
  }
  EXPECT_EQ(lo, glm::ivec3(2, 2, 8));
  EXPECT_EQ(hi, glm::ivec3(18, 18, 12));
}

TEST(Growth, AllEligible256CubedStaysBoundedWithBudget) {
  const int n = 256;
  VolumeGeometry geo;
  geo.dims = glm::ivec3(n);
  auto vol = std::make_shared<const Volume>(
      Volume(geo, ScalarType::U8, std::vector<uint8_t>(size_t(n) * n * n, 9), "flat256"));
  Sampler s(vol, 0);
  GrowthSettings gs = rangeSettings({0, 0, 0}, 0, 255);
  gs.maxVoxels = 3'000'000;
  Growth g = mustCreate(s, nullptr, gs);
  const auto t0 = std::chrono::steady_clock::now();
  g.advance(int64_t(1) << 40);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(g.size(), 3'000'000);
  EXPECT_EQ(g.stop(), GrowthStop::Budget);
  const int64_t voxels = int64_t(n) * n * n;
  EXPECT_LE(g.queueSize(), voxels - g.size());
  // flags (padded grid) + heap + timeline, vectors at most doubling their capacity.
  const size_t bound = size_t(n + 2) * (n + 2) * (n + 2) + 2 * 16 * size_t(g.queueSize()) + 2 * 8 * size_t(g.size());
  EXPECT_LE(g.bytes(), bound);
  std::printf("256^3 all eligible, budget 3M: %.1f ns/voxel, queue %lld, %.1f MB\n", ms * 1e6 / double(g.size()),
              (long long)g.queueSize(), g.bytes() / 1e6);
}

double dice(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) {
  int64_t both = 0, na = 0, nb = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i];
    na += a[i] != 0;
    nb += b[i] != 0;
  }
  return na + nb > 0 ? 2.0 * double(both) / double(na + nb) : 1.0;
}

// Tuning check: a threshold flood stops at the first signal dropout; growth weighted by
// vesselness bridges it (grows mask voxels on both sides of the slab).
TEST(Growth, VesselnessWeightedGrowthBridgesADropout) {
  VesselPhantomParams p;
  p.size = 96;
  p.dropouts = 2;
  VesselPhantom ph = makeVesselPhantom(p);
  const glm::ivec3 seedVoxel(ph.rootVoxel);
  auto vol = std::make_shared<const Volume>(std::move(ph.volume));
  const glm::ivec3 d = vol->dims();
  // Dropout slabs: slices with vessel voxels whose mean value is at the tissue level.
  std::vector<int> dropped;
  for (int k = 0; k < d.z; ++k) {
    double sum = 0;
    int64_t count = 0;
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i)
        if (ph.mask[vol->index(i, j, k)]) {
          sum += vol->at(i, j, k);
          ++count;
        }
    if (count > 0 && sum / double(count) < 400) dropped.push_back(k);
  }
  ASSERT_GE(dropped.size(), 2u);
  const int slab = dropped.front();  // first slab: slices slab, slab + 1; the root lies below
  ASSERT_LT(seedVoxel.z, slab);
  Sampler s(vol, 0);
  const PriorityField vessel = computeVesselness(s);
  auto sideCounts = [&](const Growth& g, int64_t& below, int64_t& above) {
    below = above = 0;
    for (const GrownVoxel& v : g.timeline()) {
      if (!ph.mask[v.index]) continue;
      const int k = g.voxelOf(v.index).z;
      below += k < slab;
      above += k > slab + 1;
    }
  };
  double gapVessel = 0;
  int64_t gapCount = 0;
  for (int k = slab; k <= slab + 1; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i)
        if (ph.mask[vol->index(i, j, k)]) {
          gapVessel += vessel.values[vol->index(i, j, k)];
          ++gapCount;
        }

  GrowthSettings flood = rangeSettings(seedVoxel, 500, 65535);
  Growth f = mustCreate(s, nullptr, flood);
  f.advance(int64_t(1) << 40);
  GrowthSettings vs = flood;
  vs.weights = {1, 0, 0, 1};
  vs.material.softness = 200;
  vs.eligibility = 0.2f;
  Growth g = mustCreate(s, &vessel, vs);
  g.advance(int64_t(1) << 40);

  int64_t fBelow, fAbove, gBelow, gAbove;
  sideCounts(f, fBelow, fAbove);
  sideCounts(g, gBelow, gAbove);
  const double fDice = dice(grownMask(f, vol->geometry().voxelCount()), ph.mask);
  const double gDice = dice(grownMask(g, vol->geometry().voxelCount()), ph.mask);
  std::printf(
      "phantom 96, dropout slab at k = %d (mean vesselness in the gap %.3f):\n"
      "  threshold flood [500, max]: %lld voxels, Dice %.3f, mask voxels below/above %lld/%lld\n"
      "  vesselness-weighted (c 1, v 1, eligibility 0.2): %lld voxels, Dice %.3f, below/above %lld/%lld\n",
      slab, gapVessel / double(std::max<int64_t>(1, gapCount)), (long long)f.size(), fDice, (long long)fBelow,
      (long long)fAbove, (long long)g.size(), gDice, (long long)gBelow, (long long)gAbove);
  EXPECT_EQ(fAbove, 0);  // the dropout is real: a threshold flood cannot cross it
  EXPECT_GT(gBelow, 100);
  EXPECT_GT(gAbove, 100);  // the vesselness growth does
}

}  // namespace
}  // namespace seed
