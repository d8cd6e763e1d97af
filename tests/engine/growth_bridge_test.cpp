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
// With `twin`, a thin second rod (i, j in [1, 3]), bright in every slice and beyond gapVoxels
// of the first, keeps the dropout slices from being a dropout slab (they still hold 9 eligible
// voxels against 45 beside them).
struct Rod {
  glm::ivec3 dims{20, 20, 40};
  int gapLo = 18, gapSlices = 2;
  bool twin = false;
  bool inRod(int i, int j) const { return i >= 7 && i <= 12 && j >= 7 && j <= 12; }
  bool inTwin(int i, int j) const { return twin && i >= 1 && i <= 3 && j >= 1 && j <= 3; }
  bool bright(int i, int j, int k) const { return inRod(i, j) && (k < gapLo || k >= gapLo + gapSlices); }
  std::shared_ptr<const Volume> volume(float gapValue = kDark) const {
    std::vector<float> v(size_t(dims.x) * dims.y * dims.z, kDark);
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          float& x = v[(size_t(k) * dims.y + j) * dims.x + i];
          if (bright(i, j, k) || inTwin(i, j)) x = kBright;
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
  // and edges (1 line) do not, and nothing outside the rod grows. The twin rod keeps the gap
  // from being a dropout slab (whose rule fills the rim: the next test).
  Rod rod;
  rod.twin = true;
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
        if (interior) {
          EXPECT_TRUE(grown) << i << " " << j << " " << k;
        }
        stray += !interior && grown;
      }
  EXPECT_LE(stray, 2);
  EXPECT_EQ(g->size(), int64_t(got.size()));
}

// The rod with its long axis along volume axis `axis` (0: i, 1: j, 2: k): the same voxels with
// their indices rotated, so the dropout slab lies across that axis.
std::shared_ptr<const Volume> rodAlong(const Rod& rod, int axis, glm::ivec3& dims) {
  const std::shared_ptr<const Volume> along = rod.volume();
  dims = rod.dims;
  for (int r = 0; r < 2 - axis; ++r) dims = {dims.y, dims.z, dims.x};
  std::vector<float> v(size_t(dims.x) * dims.y * dims.z);
  for (int k = 0; k < rod.dims.z; ++k)
    for (int j = 0; j < rod.dims.y; ++j)
      for (int i = 0; i < rod.dims.x; ++i) {
        glm::ivec3 q{i, j, k};
        for (int r = 0; r < 2 - axis; ++r) q = {q.y, q.z, q.x};
        v[(size_t(q.z) * dims.y + q.y) * dims.x + q.x] = float(along->at(rod.index(i, j, k)));
      }
  return floatVolume(dims, v);
}

TEST(GrowthBridge, ADropoutSlabIsFoundAlongEachAxisAndItsWholeCrossSectionFills) {
  // The rod's 2-slice dropout holds no eligible voxel: a dropout slab. One line across it fills
  // even the rim that 4 lines leave (the test above). Fill lines 13: only the slab rule fills.
  const Rod rod;
  for (int axis = 0; axis < 3; ++axis) {
    glm::ivec3 dims;
    auto vol = rodAlong(rod, axis, dims);
    Sampler s(vol, 1);
    glm::ivec3 seed{9, 9, 5};
    for (int r = 0; r < 2 - axis; ++r) seed = {seed.y, seed.z, seed.x};
    Result<Growth> g = Growth::create(s, nullptr, flat(seed, 2, 13));
    ASSERT_TRUE(g.ok());
    ASSERT_EQ(g->dropoutSlabs().size(), 1u) << "axis " << axis;
    EXPECT_EQ(g->dropoutSlabs()[0], (Growth::DropoutSlab{axis, rod.gapLo, rod.gapLo + 1})) << "axis " << axis;
    g->advance(1 << 20);
    const std::set<int64_t> got = grownSet(*g);
    int inRod = 0;
    for (int64_t index : got) {
      glm::ivec3 v = g->voxelOf(uint32_t(index));
      for (int r = 0; r < (1 + axis) % 3; ++r) v = {v.y, v.z, v.x};  // back to the rod's frame
      inRod += rod.inRod(v.x, v.y);
    }
    EXPECT_EQ(inRod, 36 * rod.dims.z) << "axis " << axis << ": the whole rod, its dropout included";
    EXPECT_LE(int(got.size()) - inRod, 2) << "axis " << axis << ": outside it only the bridge's gap voxels";
  }
}

TEST(GrowthBridge, NoSlabWithoutADropoutNorWhenBridgingIsOff) {
  Rod whole;
  whole.gapSlices = 0;  // bright in every slice
  auto vol = whole.volume();
  Sampler s(vol, 1);
  EXPECT_TRUE(Growth::create(s, nullptr, flat({9, 9, 5}, 2))->dropoutSlabs().empty());
  Rod twin;
  twin.twin = true;  // the dropout slices keep a fifth of the eligible voxels beside them
  auto tv = twin.volume();
  Sampler ts(tv, 1);
  EXPECT_TRUE(Growth::create(ts, nullptr, flat({9, 9, 5}, 2))->dropoutSlabs().empty());
  Rod rod;
  auto rv = rod.volume();
  Sampler rs(rv, 1);
  EXPECT_TRUE(Growth::create(rs, nullptr, flat({9, 9, 5}, 0))->dropoutSlabs().empty());
  // A slab thicker than gapVoxels is not one.
  EXPECT_TRUE(Growth::create(rs, nullptr, flat({9, 9, 5}, 1))->dropoutSlabs().empty());
}

// A 6 x 6 rod slanting 2 voxels in i per slice (27 degrees from the slices) through a 2-slice
// dropout: its cross-sections beside the slab are 6 voxels apart, so only the diagonals across
// the slab enclose its voxels, where the two overlap: half of them. Fill lines 13 (no 13-line
// hole here): without the slab rule none would fill.
TEST(GrowthBridge, AShallowRodAcrossADropoutSlabFillsBetweenItsOffsetCrossSections) {
  const glm::ivec3 dims{96, 12, 40};
  const int gapLo = 20;
  auto inRod = [&](int i, int j, int k) { return j >= 3 && j <= 8 && i >= 2 * k + 4 && i <= 2 * k + 9; };
  std::vector<float> v(size_t(dims.x) * dims.y * dims.z, kDark);
  int64_t slabTruth = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        if (inRod(i, j, k)) {
          const bool dropped = k == gapLo || k == gapLo + 1;
          v[(size_t(k) * dims.y + j) * dims.x + i] = dropped ? kDark : kBright;
          slabTruth += dropped;
        }
  auto vol = floatVolume(dims, v);
  Sampler s(vol, 1);
  Result<Growth> g = Growth::create(s, nullptr, flat({10, 5, 2}, 2, 13));
  ASSERT_TRUE(g.ok());
  ASSERT_EQ(g->dropoutSlabs().size(), 1u);
  g->advance(1 << 20);
  int64_t above = 0, slabGrown = 0, slabOutside = 0;
  for (const GrownVoxel& gv : g->timeline()) {
    const glm::ivec3 q = g->voxelOf(gv.index);
    if (q.z > gapLo + 1) above += inRod(q.x, q.y, q.z);
    if (q.z == gapLo || q.z == gapLo + 1) (inRod(q.x, q.y, q.z) ? slabGrown : slabOutside) += 1;
  }
  EXPECT_EQ(above, 36 * (dims.z - gapLo - 2)) << "the rod beyond the dropout";
  EXPECT_GE(slabGrown, slabTruth / 2) << "of " << slabTruth << " rod voxels in the slab";
  EXPECT_LE(slabOutside, slabTruth / 6) << "grown in the slab outside the rod";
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
  EXPECT_GT(score.dice, 0.95) << "precision " << score.precision << " recall " << score.recall;
  std::vector<uint8_t> plainGrown(ph.mask.size(), 0);
  for (const GrownVoxel& v : h->timeline()) plainGrown[v.index] = 1;
  const OverlapScores plainScore = scoreMasks(plainGrown, ph.mask);
  EXPECT_LT(plainScore.dice, score.dice - 0.1) << "bridging made no difference";
  EXPECT_LT(h->size(), g->size() * 3 / 4);
}

}  // namespace
}  // namespace seed
