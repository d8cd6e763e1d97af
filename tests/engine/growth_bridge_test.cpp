// SPDX-License-Identifier: MIT
// Gap bridging (issue 12): growth crosses a signal dropout of up to gapVoxels slices and fills
// its cross-section, never more; the half-maximum wall level; the vessel preset on phantoms.
#include <cmath>
#include <limits>
#include <memory>
#include <set>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/test_scenes.h"

#include "engine/grow/growth.h"
#include "engine/grow/growth_presets.h"
#include "engine/grow/metrics.h"
#include "engine/io/phantom.h"
#include "engine/scene/session_json.h"

namespace seed {
namespace {

using testing::floatVolume;

constexpr float kBright = 1000.0f, kDark = 100.0f;

// A rod of square cross-section (i, j in [7, 12]) along k through a 20 x 20 x 40 volume, bright
// except in the dropout slices [gapLo, gapLo + gapSlices); `value` overrides single voxels.
struct Rod {
  glm::ivec3 dims{20, 20, 40};
  int gapLo = 18, gapSlices = 2;
  bool inRod(int i, int j) const { return i >= 7 && i <= 12 && j >= 7 && j <= 12; }
  bool bright(int i, int j, int k) const { return inRod(i, j) && (k < gapLo || k >= gapLo + gapSlices); }
  std::shared_ptr<const Volume> volume(float gapValue = kDark) const {
    std::vector<float> v(size_t(dims.x) * dims.y * dims.z, kDark);
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          float& x = v[(size_t(k) * dims.y + j) * dims.x + i];
          if (bright(i, j, k)) x = kBright;
          if (inRod(i, j) && k >= gapLo && k < gapLo + gapSlices) x = gapValue;
        }
    return floatVolume(dims, v);
  }
  int64_t index(int i, int j, int k) const { return (int64_t(k) * dims.y + j) * dims.x + i; }
};

GrowthSettings flat(glm::ivec3 seed, int gapVoxels, int fillLines = 4) {
  GrowthSettings gs;
  gs.seedVoxel = seed;
  gs.material = {MaterialSource::ValueRange, 500, 2000, 0, {}};
  gs.eligibility = 0.5f;
  gs.gapVoxels = gapVoxels;
  gs.gapFillLines = fillLines;
  return gs;
}

std::set<int64_t> grownSet(const Growth& g) {
  std::set<int64_t> s;
  for (const GrownVoxel& v : g.timeline()) s.insert(v.index);
  return s;
}

TEST(GrowthBridge, WithoutBridgingADropoutStopsGrowth) {
  const Rod rod;
  auto vol = rod.volume();
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, flat({9, 9, 5}, 0));
  ASSERT_TRUE(g.ok());
  g->advance(1 << 20);
  EXPECT_EQ(g->stop(), GrowthStop::Exhausted);
  EXPECT_EQ(g->size(), 36 * rod.gapLo);  // the slices below the dropout only
}

TEST(GrowthBridge, CrossesAGapOfGapVoxelsAndFillsItsCrossSectionExactly) {
  // One enclosing line suffices in a convex rod: no line through a voxel outside it has rod
  // voxels on both sides.
  for (int gap : {1, 2, 3}) {
    Rod rod;
    rod.gapSlices = gap;
    auto vol = rod.volume();
    Sampler s(vol, 1);
    Result<Growth> g = Growth::create(s, nullptr, flat({9, 9, 5}, gap, 1));
    ASSERT_TRUE(g.ok());
    g->advance(1 << 20);
    EXPECT_EQ(g->stop(), GrowthStop::Exhausted);
    // The whole rod, dropout included; outside it at most the one bridge's gap voxels (the
    // first crossing may step around the rod's edge).
    std::set<int64_t> want;
    for (int k = 0; k < rod.dims.z; ++k)
      for (int j = 0; j < rod.dims.y; ++j)
        for (int i = 0; i < rod.dims.x; ++i)
          if (rod.inRod(i, j)) want.insert(rod.index(i, j, k));
    const std::set<int64_t> got = grownSet(*g);
    int outside = 0;
    for (int64_t index : got) outside += want.count(index) == 0;
    for (int64_t index : want) ASSERT_EQ(got.count(index), 1u) << "gap " << gap << " voxel " << index;
    EXPECT_LE(outside, gap) << "gap " << gap;
    EXPECT_EQ(g->size(), int64_t(got.size())) << "a voxel grew twice";
  }
}

TEST(GrowthBridge, FillLinesLeaveTheGapsRimWhereFewerLinesEncloseIt) {
  // With 4 lines: the dropout's interior (i, j in [8, 11]: 9 lines) fills, its faces (3 lines)
  // and edges (1 line) do not, and nothing outside the rod grows.
  const Rod rod;
  auto vol = rod.volume();
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, flat({9, 9, 5}, 2, 4));
  ASSERT_TRUE(g.ok());
  g->advance(1 << 20);
  const std::set<int64_t> got = grownSet(*g);
  int stray = 0;  // outside the rod or on the gap's rim: only the bridge's gap voxels
  for (int64_t index : got) {
    const glm::ivec3 v = g->voxelOf(uint32_t(index));
    stray += !rod.inRod(v.x, v.y);
  }
  for (int k = rod.gapLo; k < rod.gapLo + rod.gapSlices; ++k)
    for (int j = 7; j <= 12; ++j)
      for (int i = 7; i <= 12; ++i) {
        const bool interior = i >= 8 && i <= 11 && j >= 8 && j <= 11, grown = got.count(rod.index(i, j, k)) > 0;
        if (interior) EXPECT_TRUE(grown) << i << " " << j << " " << k;
        stray += !interior && grown;
      }
  EXPECT_LE(stray, 2);
  EXPECT_EQ(g->size(), int64_t(got.size()));
}

TEST(GrowthBridge, AGapWiderThanGapVoxelsIsNotCrossed) {
  Rod rod;
  rod.gapSlices = 3;
  auto vol = rod.volume();
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, flat({9, 9, 5}, 2));
  ASSERT_TRUE(g.ok());
  g->advance(1 << 20);
  // Below the dropout only: nothing grows in it (no voxel beyond to enclose it) nor above it.
  for (const GrownVoxel& v : g->timeline()) ASSERT_LT(g->voxelOf(v.index).z, rod.gapLo);
  EXPECT_EQ(g->size(), 36 * rod.gapLo);
}

TEST(GrowthBridge, ABridgedVoxelGrowsRightAfterItsGapVoxelsInOrder) {
  const Rod rod;
  auto vol = rod.volume();
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, flat({9, 9, 5}, 2));
  ASSERT_TRUE(g.ok());
  g->advance(1 << 20);
  // Every grown voxel after the seed touches an earlier grown voxel (26-neighbours): the
  // timeline stays connected, a bridge grows its gap voxels first.
  std::set<int64_t> before;
  for (int64_t step = 0; step < g->size(); ++step) {
    const glm::ivec3 v = g->voxelOf(g->voxelAt(step).index);
    if (step > 0) {
      bool touches = false;
      for (int dz = -1; dz <= 1; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            touches = touches || before.count(rod.index(v.x + dx, v.y + dy, v.z + dz)) > 0;
      ASSERT_TRUE(touches) << "step " << step;
    }
    before.insert(g->voxelAt(step).index);
  }
}

TEST(GrowthBridge, DeterministicInChunksAndAfterARewind) {
  const Rod rod;
  auto vol = rod.volume();
  Sampler s(vol, 1);
  Result<Growth> one = Growth::create(s, nullptr, flat({9, 9, 5}, 2));
  Result<Growth> chunks = Growth::create(s, nullptr, flat({9, 9, 5}, 2));
  ASSERT_TRUE(one.ok() && chunks.ok());
  one->advance(1 << 20);
  while (!chunks->finished()) chunks->advance(7);
  EXPECT_EQ(one->timeline(), chunks->timeline());
  // Rewind to before the dropout and grow on: the same set.
  Result<Growth> rewound = Growth::create(s, nullptr, flat({9, 9, 5}, 2));
  ASSERT_TRUE(rewound.ok());
  rewound->advance(300);
  rewound->truncate(250);
  rewound->advance(1 << 20);
  EXPECT_EQ(grownSet(*rewound), grownSet(*one));
  EXPECT_EQ(rewound->size(), one->size());
}

TEST(GrowthBridge, NonFiniteVoxelsAreNeverCrossedNorFilled) {
  // The dropout slices are NaN across the whole volume: no way around them.
  const Rod rod;
  std::vector<float> v(size_t(rod.dims.x) * rod.dims.y * rod.dims.z, kDark);
  for (int k = 0; k < rod.dims.z; ++k)
    for (int j = 0; j < rod.dims.y; ++j)
      for (int i = 0; i < rod.dims.x; ++i) {
        float& x = v[size_t(rod.index(i, j, k))];
        if (rod.bright(i, j, k)) x = kBright;
        if (k >= rod.gapLo && k < rod.gapLo + rod.gapSlices) x = std::numeric_limits<float>::quiet_NaN();
      }
  auto vol = floatVolume(rod.dims, v);
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, flat({9, 9, 5}, 2));
  ASSERT_TRUE(g.ok());
  g->advance(1 << 20);
  EXPECT_EQ(g->size(), 36 * rod.gapLo);
  for (const GrownVoxel& v : g->timeline()) ASSERT_TRUE(std::isfinite(vol->at(int64_t(v.index))));
}

TEST(GrowthBridge, SettingsAreValidated) {
  const Rod rod;
  auto vol = rod.volume();
  Sampler s(vol, 1);
  GrowthSettings bad = flat({9, 9, 5}, 5);
  Result<Growth> g = Growth::create(s, nullptr, bad);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().field, "bridge/gapVoxels");
  bad = flat({9, 9, 5}, 2, 14);
  g = Growth::create(s, nullptr, bad);
  ASSERT_FALSE(g.ok());
  EXPECT_EQ(g.error().field, "bridge/fillLines");
}

TEST(GrowthBridge, SessionFieldsRoundTripAndBadValuesNameTheField) {
  Seedling sl;
  sl.growth.gapVoxels = 2;
  sl.growth.gapFillLines = 5;
  sl.growth.material.halfMaximum = true;
  const nlohmann::json j = toJson(sl);
  EXPECT_EQ(j["growth"]["bridge"]["gapVoxels"], 2);
  EXPECT_EQ(j["growth"]["material"]["halfMaximum"], true);
  Result<Seedling> back = seedlingFromJson(j, "s.json", "/seedlings/0");
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(*back, sl);
  // Off by default, and then not written: older sessions read and write as before.
  EXPECT_FALSE(toJson(Seedling{})["growth"].contains("bridge"));
  EXPECT_FALSE(toJson(Seedling{})["growth"]["material"].contains("halfMaximum"));
  nlohmann::json bad = j;
  bad["growth"]["bridge"]["gapVoxels"] = 9;
  Result<Seedling> refused = seedlingFromJson(bad, "s.json", "/seedlings/0");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().field, "/seedlings/0/growth/bridge/gapVoxels");
  bad = j;
  bad["growth"]["bridge"]["fillLines"] = 0;
  refused = seedlingFromJson(bad, "s.json", "/seedlings/0");
  ASSERT_FALSE(refused.ok());
  EXPECT_EQ(refused.error().field, "/seedlings/0/growth/bridge/fillLines");
}

TEST(GrowthBridge, HalfMaximumLevelIsHalfwayBetweenBackgroundAndMaterial) {
  // 1/8 of the voxels at 1000, the rest at 100: background median 100, material median 1000.
  const glm::ivec3 d{16, 16, 16};
  std::vector<float> v(size_t(d.x) * d.y * d.z, 100.0f);
  for (size_t i = 0; i < v.size(); i += 8) v[i] = 1000.0f;
  v[3] = std::numeric_limits<float>::quiet_NaN();  // ignored
  auto vol = floatVolume(d, v);
  Sampler s(vol, 1);
  TargetMaterial m{MaterialSource::ValueRange, 700, 2000, 0, {}};
  EXPECT_NEAR(halfMaximumLevel(s, m), 550.0f, 900.0f / 4096 + 1e-3f);
  m.lo = 1500;  // no voxel in range: lo is kept
  EXPECT_EQ(halfMaximumLevel(s, m), 1500.0f);
  // Constant volume: no range to split, lo is kept.
  auto flatVol = floatVolume(d, std::vector<float>(v.size(), 5.0f));
  Sampler sf(flatVol, 1);
  m.lo = 3;
  EXPECT_EQ(halfMaximumLevel(sf, m), 3.0f);
}

TEST(GrowthBridge, VesselPresetOnAHeldOutPhantomCrossesDropouts) {
  VesselPhantomParams p;
  p.size = 96;
  p.seed = 21;  // seen by no tuning run
  p.noiseSigma = 0.05f;
  p.dropouts = 2;
  VesselPhantom ph = makeVesselPhantom(p);
  auto vol = std::make_shared<const Volume>(std::move(ph.volume));
  Sampler s(vol, 1);
  GrowthSettings gs;
  gs.seedVoxel = glm::ivec3(ph.rootVoxel);
  gs.material.lo = 700;
  gs.material.hi = 2000;
  gs = applyGrowthPreset(GrowthPreset::Vessel, gs);
  Result<Growth> g = Growth::create(s, nullptr, gs);
  ASSERT_TRUE(g.ok());
  g->advance(1 << 22);
  std::vector<uint8_t> grown(ph.mask.size(), 0);
  for (const GrownVoxel& v : g->timeline()) grown[v.index] = 1;
  const OverlapScores score = scoreMasks(grown, ph.mask);
  // The same settings without bridging stop at the first dropout.
  GrowthSettings plain = gs;
  plain.gapVoxels = 0;
  Result<Growth> h = Growth::create(s, nullptr, plain);
  ASSERT_TRUE(h.ok());
  h->advance(1 << 22);
  EXPECT_GT(score.dice, 0.93) << "precision " << score.precision << " recall " << score.recall;
  std::vector<uint8_t> plainGrown(ph.mask.size(), 0);
  for (const GrownVoxel& v : h->timeline()) plainGrown[v.index] = 1;
  const OverlapScores plainScore = scoreMasks(plainGrown, ph.mask);
  EXPECT_LT(plainScore.dice, score.dice - 0.1) << "bridging made no difference";
  EXPECT_LT(h->size(), g->size() * 3 / 4);
}

}  // namespace
}  // namespace seed
