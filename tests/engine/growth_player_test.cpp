// SPDX-License-Identifier: MIT
#include "engine/grow/growth_player.h"

#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "engine/render/compositor.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

TEST(GrowthPlayer, AnyStepShowsExactlyTheFirstKVoxels) {
  auto vol = testing::blobVolume({32, 30, 28});
  Sampler sampler(vol, 2);
  const ViewGeometry view(testing::smallPose(40, 36), vol->geometry());
  Sampling sampling;
  sampling.transparent = {true, -1e9f, 100.0f};
  CacheChannels ch;
  ch.seedlings = 1;
  ch.maxDistanceMm = 5;
  auto cache = SampleCache::build(sampler, view, sampling, Shading{}, ch);
  ASSERT_TRUE(cache.ok());
  GrowthSettings gs;
  gs.seedVoxel = {11, 12, 14};
  gs.material.lo = 300;
  gs.material.hi = 2000;
  gs.eligibility = 0.5f;
  auto growth = Growth::create(sampler, nullptr, gs);
  ASSERT_TRUE(growth.ok()) << growth.error().message();
  growth->advance(600);
  ASSERT_GT(growth->size(), 300);
  const auto& timeline = growth->timeline();

  GrowthPlayer player(0, 64);
  MapSettings maps{testing::blobTf(false), {}, {SeedlingMatte{}}};
  Image shown;
  Compositor(*cache, Shading{}, maps).compositeAll(shown);
  const uint32_t rngSeed = 7;
  std::mt19937 rng(rngSeed);
  for (int i = 0; i < 12; ++i) {
    const int64_t k = i == 0 ? growth->size() : int64_t(rng() % (growth->size() + 1));
    const DirtyRays dirty = player.seek(*cache, timeline, *growth, k);
    EXPECT_EQ(player.step(), k);
    // From scratch: a fresh cache with the first k voxels applied at once.
    auto fresh = SampleCache::build(sampler, view, sampling, Shading{}, ch);
    ASSERT_TRUE(fresh.ok());
    DistanceUpdates up;
    for (int64_t s = 0; s < k; ++s) up.voxels.push_back(growth->voxelOf(timeline[s].index));
    fresh->applyDistances(up);
    ASSERT_EQ(cache->distanceChannel(0), fresh->distanceChannel(0)) << "step " << k << " rng " << rngSeed;
    // The dirty rays bring the shown image to the full re-composite.
    Compositor comp(*cache, Shading{}, maps);
    comp.compositeRays(dirty.rays, shown);
    Image full;
    comp.compositeAll(full);
    ASSERT_EQ(0, std::memcmp(full.pixels.data(), shown.pixels.data(), full.pixels.size() * sizeof(glm::vec4)))
        << "step " << k;
  }
  EXPECT_GT(player.checkpointBytes(), 0u);
}

}  // namespace
}  // namespace seed
