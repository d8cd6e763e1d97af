// SPDX-License-Identifier: MIT
// The MIP shows the seedling (issue 12): rays whose brightest sample lies on the seedling take
// its tint; rays elsewhere stay the plain grey MIP, bit for bit.
#include <gtest/gtest.h>

#include "engine/render/compositor.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

TEST(MipTint, SeedlingIsTintedInTheMip) {
  auto vol = testing::blobVolume({32, 30, 28});
  Sampler sampler(vol, 1);
  const ViewGeometry view(testing::smallPose(48, 40), vol->geometry());
  Sampling sampling;
  sampling.transparent = {true, -1e9f, 100.0f};
  CacheChannels ch;
  ch.seedlings = 1;
  ch.maxDistanceMm = 6;
  auto cache = SampleCache::build(sampler, view, sampling, Shading{}, ch);
  ASSERT_TRUE(cache.ok());
  // A seedling: a 5^3 block around the brightest voxel.
  glm::ivec3 bright(0);
  for (int k = 0; k < 28; ++k)
    for (int j = 0; j < 30; ++j)
      for (int i = 0; i < 32; ++i)
        if (vol->at(i, j, k) > vol->at(bright.x, bright.y, bright.z)) bright = {i, j, k};
  DistanceUpdates up;
  for (int k = -2; k <= 2; ++k)
    for (int j = -2; j <= 2; ++j)
      for (int i = -2; i <= 2; ++i) up.voxels.push_back(bright + glm::ivec3(i, j, k));
  cache->applyDistances(up);
  SeedlingMatte sm;
  sm.tint = {1.0f, 0.2f, 0.1f};
  sm.tintStrength = 0.0f;  // the MIP tints at half strength even so
  Image plain, tinted;
  Compositor(*cache, Shading{}, MapSettings{}, RenderMode::Mip).compositeAll(plain);
  Compositor(*cache, Shading{}, MapSettings{{}, {}, {sm}}, RenderMode::Mip).compositeAll(tinted);
  const glm::vec3 q = view.project(glm::vec3(bright) * cache->spacingMm());
  const glm::vec4 atSeedling = tinted.at(int(q.x), int(q.y)), before = plain.at(int(q.x), int(q.y));
  EXPECT_EQ(before.r, before.b);  // grey
  EXPECT_GT(atSeedling.r, atSeedling.b + 0.2f) << "tinted toward the seedling's red";
  int64_t same = 0, differ = 0;
  for (size_t i = 0; i < plain.pixels.size(); ++i) (plain.pixels[i] == tinted.pixels[i] ? same : differ)++;
  EXPECT_GT(differ, 0);
  EXPECT_GT(same, differ);  // far from the seedling the MIP is unchanged
}

}  // namespace
}  // namespace seed
