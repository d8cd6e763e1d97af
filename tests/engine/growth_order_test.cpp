// SPDX-License-Identifier: MIT
// Growth order (issue 12): equal priorities spread out from the seed, the order does not depend
// on runs or thread counts, and the seed always grows (with a reason when nothing else does).
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/test_scenes.h"

#include "engine/grow/growth.h"
#include "engine/io/phantom.h"

namespace seed {
namespace {

using testing::floatVolume;

Growth mustCreate(const Sampler& s, const PriorityField* vessel, const GrowthSettings& gs) {
  Result<Growth> g = Growth::create(s, vessel, gs);
  SEED_CHECK(g.ok());
  return std::move(g).value();
}

// Largest distance (mm) from the seed over the grown voxels, and the radius of a ball of the
// same volume: sum of voxel volumes = 4/3 pi r^3.
struct Spread {
  double farthestMm = 0, ballRadiusMm = 0;
};
Spread spreadOf(const Growth& g, glm::dvec3 spacing) {
  Spread s;
  const glm::ivec3 seed = g.settings().seedVoxel;
  for (const GrownVoxel& v : g.timeline())
    s.farthestMm = std::max(s.farthestMm, glm::length(glm::dvec3(g.voxelOf(v.index) - seed) * spacing));
  const double volumeMm3 = double(g.size()) * spacing.x * spacing.y * spacing.z;
  s.ballRadiusMm = std::cbrt(3.0 * volumeMm3 / (4.0 * M_PI));
  return s;
}

// Flat priority (every voxel of the block is the material, membership 1) in a homogeneous block:
// the grown set is a ball around the seed, not a thread or slab in index order. A ball's
// farthest voxel is at about its radius (+ half a voxel diagonal on a grid); 1.5x is the bound.
TEST(GrowthOrder, FlatPrioritySpreadsAsABallFromTheSeed) {
  for (glm::dvec3 spacing : {glm::dvec3(1.0), glm::dvec3(0.8, 1.0, 2.5)}) {
    const glm::ivec3 d{64, 64, 40};
    auto vol = floatVolume(d, std::vector<float>(size_t(d.x) * d.y * d.z, 120.0f), spacing);
    Sampler s(vol, 1);
    GrowthSettings gs;
    gs.seedVoxel = {30, 33, 19};
    gs.material = {MaterialSource::ValueRange, 105, 135, 0, {}};
    gs.eligibility = 0.5f;
    Growth g = mustCreate(s, nullptr, gs);
    for (int64_t n : {100, 2000, 20000}) {
      g.advance(n - g.size());
      ASSERT_EQ(g.size(), n);
      const Spread sp = spreadOf(g, spacing);
      EXPECT_LE(sp.farthestMm, 1.5 * sp.ballRadiusMm)
          << n << " voxels, spacing " << spacing.x << "," << spacing.y << "," << spacing.z;
      std::printf("%lld voxels, spacing (%.1f, %.1f, %.1f): farthest %.2f mm, ball radius %.2f mm (ratio %.3f)\n",
                  (long long)n, spacing.x, spacing.y, spacing.z, sp.farthestMm, sp.ballRadiusMm,
                  sp.farthestMm / sp.ballRadiusMm);
    }
  }
}

// A continuous priority (vesselness + classification on the phantom, many near-ties) gives the
// same timeline on every run and for any thread count of the sampler and the vesselness field.
TEST(GrowthOrder, SameOrderAcrossRunsAndThreadCounts) {
  VesselPhantomParams p;
  p.size = 48;
  VesselPhantom ph = makeVesselPhantom(p);
  const glm::ivec3 seedVoxel(ph.rootVoxel);
  auto vol = std::make_shared<const Volume>(std::move(ph.volume));
  GrowthSettings gs;
  gs.seedVoxel = seedVoxel;
  gs.weights = {1, 0.2f, 0.1f, 1};
  gs.material = {MaterialSource::ValueRange, 500, 65535, 200, {}};
  gs.eligibility = 0.2f;
  std::vector<GrownVoxel> first;
  for (int threads : {1, 2, 1, 2, 0}) {
    Sampler s(vol, threads);
    VesselnessParams vp;
    vp.threads = threads;
    const PriorityField vessel = computeVesselness(s, vp);
    Growth g = mustCreate(s, &vessel, gs);
    g.advance(4000);
    ASSERT_GT(g.size(), 500);
    if (first.empty())
      first = g.timeline();
    else
      EXPECT_EQ(g.timeline(), first) << threads << " threads";
  }
}

// The paper's queue starts with the seed: it grows whether or not it is eligible, and its
// eligible neighbours grow on from it.
TEST(GrowthOrder, TheSeedAlwaysGrows) {
  const glm::ivec3 d{9, 9, 9};
  std::vector<float> v(729, 120.0f);
  v[(4 * 9 + 4) * 9 + 4] = 80.0f;  // the seed voxel alone is outside the material
  auto vol = floatVolume(d, v);
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = {4, 4, 4};
  gs.material = {MaterialSource::ValueRange, 105, 135, 0, {}};
  gs.priorityFloor = 0.5f;  // below the floor too
  Growth g = mustCreate(s, nullptr, gs);
  g.advance(10000);
  EXPECT_EQ(g.size(), 729);
  EXPECT_EQ(g.voxelAt(0).index, uint32_t(vol->index(4, 4, 4)));
  EXPECT_EQ(g.voxelAt(0).priority, 0.0f);
  EXPECT_EQ(g.whyStopped(), "no voxel next to the seedling's 729 voxels qualifies (eligibility 0.5)");

  // A hard value range the seed fails, in a volume nothing else qualifies in either.
  gs.useValueRange = true;
  gs.rangeLo = 200;
  gs.rangeHi = 300;
  gs.priorityFloor = 0;
  Growth h = mustCreate(s, nullptr, gs);
  h.advance(100);
  ASSERT_EQ(h.size(), 1);
  EXPECT_EQ(h.stop(), GrowthStop::Exhausted);
  const std::string why = h.whyStopped();
  EXPECT_NE(why.find("Seed (4, 4, 4) value 80 lies outside the value range [200, 300]"), std::string::npos) << why;
  EXPECT_NE(why.find("value 120 lies outside the value range [200, 300]"), std::string::npos) << why;

  // A seed in a corner, ineligible, with eligible neighbours only through it.
  std::vector<float> w(729, 0.0f);
  for (int i = 1; i < 9; ++i) w[size_t(i)] = 120.0f;  // a row along x from (1, 0, 0)
  auto row = floatVolume(d, w);
  Sampler sr(row, 1);
  gs.useValueRange = false;
  gs.seedVoxel = {0, 0, 0};
  Growth r = mustCreate(sr, nullptr, gs);
  r.advance(100);
  EXPECT_EQ(r.size(), 9);
  // Positive control for the explanation: moving the seed mid-timeline queues the new one too.
  GrowthSettings moved = gs;
  moved.seedVoxel = {8, 8, 8};
  ASSERT_TRUE(r.setSettings(moved).ok());
  r.advance(100);
  EXPECT_EQ(r.size(), 10);
  EXPECT_EQ(r.voxelAt(9).index, uint32_t(row->index(8, 8, 8)));
}

// grownBefore answers for any prefix of the timeline, at the tip and behind it.
TEST(GrowthOrder, GrownBeforeFollowsTheTimeline) {
  auto vol = floatVolume({12, 10, 8}, std::vector<float>(960, 120.0f));
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = {5, 5, 4};
  gs.material = {MaterialSource::ValueRange, 105, 135, 0, {}};
  Growth g = mustCreate(s, nullptr, gs);
  g.advance(300);
  for (int64_t step : {int64_t(0), int64_t(1), int64_t(57), int64_t(299), int64_t(300), int64_t(1000)}) {
    std::vector<uint8_t> in(960, 0);
    for (int64_t k = 0; k < std::min<int64_t>(step, g.size()); ++k) in[g.voxelAt(k).index] = 1;
    for (int k = -1; k <= 8; ++k)
      for (int j = -1; j <= 10; ++j)
        for (int i = -1; i <= 12; ++i) {
          const bool inside = i >= 0 && j >= 0 && k >= 0 && i < 12 && j < 10 && k < 8;
          const bool want = inside && in[size_t(vol->index(i, j, k))];
          ASSERT_EQ(g.grownBefore({i, j, k}, step), want) << step << " " << i << "," << j << "," << k;
        }
    g.advance(0);
  }
  g.truncate(100);
  EXPECT_FALSE(g.grownBefore(g.voxelOf(g.voxelAt(99).index), 99));
  EXPECT_TRUE(g.grownBefore(g.voxelOf(g.voxelAt(99).index), 100));
}

}  // namespace
}  // namespace seed
