// SPDX-License-Identifier: MIT
// Leak control (issue 12): a front whose priority collapses for longer than the patience is a
// leak, stopped and pruned back to where the collapse began; a short dip grows on.
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/test_scenes.h"

#include "engine/grow/growth.h"
#include "engine/grow/growth_presets.h"

namespace seed {
namespace {

using testing::floatVolume;

// Bright (1000, membership 1) voxels where bright(i, j, k), dim (750: membership 0.25 with
// softness 200 under [900, 2000]) elsewhere.
template <typename F>
std::shared_ptr<const Volume> twoLevels(glm::ivec3 d, F bright) {
  std::vector<float> v(size_t(d.x) * d.y * d.z);
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) v[(size_t(k) * d.y + j) * d.x + i] = bright(i, j, k) ? 1000.0f : 750.0f;
  return floatVolume(d, v);
}

GrowthSettings leaky(glm::ivec3 seed) {
  GrowthSettings gs;
  gs.seedVoxel = seed;
  gs.material = {MaterialSource::ValueRange, 900, 2000, 200, {}};
  gs.eligibility = 0.1f;
  gs.leakAfterVoxels = 100;
  gs.leakWindow = 16;
  gs.leakCollapse = 0.5f;
  gs.leakPatience = 60;
  return gs;
}

TEST(GrowthLeak, CollapsedFrontIsStoppedAndPruned) {
  // A bright 6^3 block in a dim 30^3 volume: the block grows first (216 voxels), then the
  // priority collapses to 0.25 and stays there: a leak.
  const glm::ivec3 d{30, 30, 30};
  auto vol = twoLevels(d, [](int i, int j, int k) { return i >= 5 && i < 11 && j >= 5 && j < 11 && k >= 5 && k < 11; });
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, leaky({8, 8, 8}));
  ASSERT_TRUE(g.ok());
  const std::vector<GrownVoxel> got = g->advance(100000);
  EXPECT_EQ(g->stop(), GrowthStop::Leak);
  EXPECT_EQ(int64_t(got.size()), g->size());
  // Pruned to the block plus the running mean's lag (< a few windows), far below the 27,000.
  EXPECT_GE(g->size(), 216);
  EXPECT_LE(g->size(), 216 + 4 * 16);
  for (int64_t k = 0; k < 216; ++k) ASSERT_EQ(g->voxelAt(k).priority, 1.0f) << k;
  EXPECT_NE(g->whyStopped().find("leak control"), std::string::npos);
  EXPECT_TRUE(g->advance(10).empty());  // stays stopped
  // Without leak control the same settings flood the volume.
  GrowthSettings off = leaky({8, 8, 8});
  off.leakAfterVoxels = 0;
  Result<Growth> h = Growth::create(s, nullptr, off);
  h->advance(100000);
  EXPECT_EQ(h->size(), 27000);
  // Deterministic through a rewind: the same prune point.
  g->truncate(50);
  g->advance(100000);
  EXPECT_EQ(g->stop(), GrowthStop::Leak);
  EXPECT_EQ(g->size(), int64_t(got.size()));
}

TEST(GrowthLeak, ShortDipGrowsOn) {
  // Two bright blocks joined by a dim one-voxel bridge 20 voxels long (shorter than the
  // patience): growth crosses it and grows the second block, then stops at the dim rest.
  const glm::ivec3 d{60, 14, 14};
  std::vector<float> v(size_t(60) * 14 * 14, 0.0f);  // background: not the material at all
  for (int k = 0; k < 14; ++k)
    for (int j = 0; j < 14; ++j)
      for (int i = 0; i < 60; ++i) {
        const size_t at = (size_t(k) * 14 + j) * 60 + i;
        const bool block = j >= 4 && j < 10 && k >= 4 && k < 10 && ((i >= 2 && i < 12) || (i >= 32 && i < 42));
        const bool bridge = j == 7 && k == 7 && i >= 12 && i < 32;
        v[at] = block ? 1000.0f : bridge ? 750.0f : 0.0f;
      }
  auto bridged = floatVolume(d, v);
  Sampler s(bridged, 1);
  GrowthSettings gs = leaky({6, 7, 7});
  gs.leakAfterVoxels = 50;
  Result<Growth> g = Growth::create(s, nullptr, gs);
  ASSERT_TRUE(g.ok());
  g->advance(100000);
  EXPECT_EQ(g->size(), 2 * 360 + 20);  // both blocks and the bridge
  EXPECT_EQ(g->stop(), GrowthStop::Exhausted);
}

TEST(GrowthLeak, VesselPresetKeepsSeedRangeAndBudget) {
  GrowthSettings base;
  base.seedVoxel = {3, 4, 5};
  base.material = {MaterialSource::ValueRange, 600, 2000, 0, {}};
  base.maxVoxels = 12345;
  const GrowthSettings v = applyGrowthPreset(GrowthPreset::Vessel, base);
  EXPECT_EQ(v.seedVoxel, base.seedVoxel);
  EXPECT_EQ(v.material.lo, 600);
  EXPECT_EQ(v.material.hi, 2000);
  EXPECT_EQ(v.maxVoxels, 12345);
  EXPECT_TRUE(v.material.halfMaximum);  // the wall at half maximum, the given range picks the vessel
  EXPECT_GT(v.gapVoxels, 0);            // dropouts are bridged
  EXPECT_GT(v.leakAfterVoxels, 0);
  EXPECT_EQ(parseGrowthPreset("vessel").value(), GrowthPreset::Vessel);
  EXPECT_FALSE(parseGrowthPreset("vesel").ok());
}

}  // namespace
}  // namespace seed
