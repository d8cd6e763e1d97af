// SPDX-License-Identifier: MIT
#include <cmath>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

#include "engine/render/compositor.h"
#include "engine/render/sample_cache.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

using testing::blobTf;
using testing::blobVolume;

// Brute force: the distance code of every stored sample from scratch, over all voxels so far.
std::vector<uint8_t> bruteForceCodes(const SampleCache& cache, const std::vector<glm::ivec3>& voxels) {
  std::vector<uint8_t> codes(cache.stats().samplesKept, 255);
  const ViewGeometry& view = cache.view();
  const float maxD = cache.channels().maxDistanceMm;
  for (int y = 0; y < view.height(); ++y)
    for (int x = 0; x < view.width(); ++x) {
      const int64_t r = int64_t(y) * view.width() + x;
      const auto rec = cache.ray(r);
      const Ray ray = view.ray(x, y);
      int64_t k = 0;
      uint64_t s = rec.firstSample;
      for (uint32_t i = 0; i < rec.runCount; ++i) {
        const CacheRun run = cache.runs()[rec.firstRun + i];
        k += run.skip;
        for (int c = 0; c < run.count; ++c, ++k, ++s) {
          const glm::vec3 p = ray.originMm + ray.dirMm * (ray.tNear + (k + 0.5f) * cache.stepMm());
          double best = 1e30;
          for (const glm::ivec3& v : voxels)
            best = std::min(best, double(glm::length(p - glm::vec3(v) * cache.spacingMm())));
          if (best < maxD) codes[s] = uint8_t(std::min(254.0, std::floor(best / cache.distanceScale() + 0.5)));
        }
      }
    }
  return codes;
}

struct Fixture {
  Sampler sampler;
  ViewGeometry view;
  Sampling sampling;
  Shading shading;
};

Fixture makeFixture(Projection projection, float distanceScale = 2.5f) {
  auto vol = blobVolume({32, 30, 28}, {1.0, 0.9, 1.2});
  CameraPose pose = testing::smallPose(40, 36);
  pose.projection = projection;
  pose.distanceScale = distanceScale;
  pose.fovDeg = 60;
  Sampling sampling;
  sampling.stepVoxels = 0.8f;
  sampling.transparent = {true, -1e9f, 100.0f};
  const VolumeGeometry g = vol->geometry();
  return Fixture{Sampler(vol, 2), ViewGeometry(pose, g), sampling, Shading{}};
}

void checkIncrementalEqualsFromScratch(Projection projection, float distanceScale) {
  Fixture f = makeFixture(projection, distanceScale);
  CacheChannels ch;
  ch.seedlings = 1;
  ch.maxDistanceMm = 6.0f;
  auto cache = SampleCache::build(f.sampler, f.view, f.sampling, f.shading, ch);
  ASSERT_TRUE(cache.ok());
  const uint32_t rngSeed = 12345;
  std::mt19937 rng(rngSeed);
  std::uniform_int_distribution<int> ux(0, 31), uy(0, 29), uz(0, 27), batch(1, 40);
  MapSettings maps{blobTf(false), {}, {SeedlingMatte{0.05f, 1.0f, 5.0f, {0.2f, 0.9f, 0.3f}, 0.5f, true}}};
  Image incremental;
  Compositor(*cache, f.shading, maps).compositeAll(incremental);
  std::vector<glm::ivec3> all;
  for (int step = 0; step < 5; ++step) {
    DistanceUpdates up;
    const int n = batch(rng);
    glm::ivec3 walk(ux(rng), uy(rng), uz(rng));
    for (int i = 0; i < n; ++i) {  // a random walk, like a growing front
      up.voxels.push_back(walk);
      walk = glm::clamp(walk + glm::ivec3(int(rng() % 3) - 1, int(rng() % 3) - 1, int(rng() % 3) - 1), glm::ivec3(0),
                        glm::ivec3(31, 29, 27));
    }
    const std::vector<uint8_t> before = cache->distanceChannel(0);
    const DirtyRays dirty = cache->applyDistances(up, 2);
    all.insert(all.end(), up.voxels.begin(), up.voxels.end());
    // Distances equal a from-scratch computation: exactly, except where float rounding puts a
    // distance on the other side of a code boundary (at most one code, rarely).
    const std::vector<uint8_t> expected = bruteForceCodes(*cache, all);
    const std::vector<uint8_t>& got = cache->distanceChannel(0);
    int64_t off = 0;
    for (size_t s = 0; s < got.size(); ++s) {
      if (got[s] == expected[s]) continue;
      ++off;
      ASSERT_LE(std::abs(int(got[s]) - int(expected[s])), 1) << "sample " << s << " rng seed " << rngSeed;
    }
    EXPECT_LE(off, int64_t(got.size() / 1000) + 2) << "rng seed " << rngSeed;
    // Dirty rays are exactly the rays whose bytes changed.
    std::vector<uint32_t> changed;
    for (int64_t r = 0; r < cache->rayCount(); ++r) {
      bool diff = false;
      const auto span = cache->ray(r);
      for (uint64_t s = span.firstSample; s < span.endSample; ++s) diff |= before[s] != got[s];
      if (diff) changed.push_back(uint32_t(r));
    }
    EXPECT_EQ(dirty.rays, changed);
    // Re-compositing the dirty rays gives the full re-composite, bit for bit.
    Compositor comp(*cache, f.shading, maps);
    comp.compositeRays(dirty.rays, incremental);
    Image full;
    comp.compositeAll(full);
    ASSERT_EQ(0, std::memcmp(full.pixels.data(), incremental.pixels.data(), full.pixels.size() * sizeof(glm::vec4)));
  }
  EXPECT_GT(all.size(), 10u);
}

TEST(SeedlingDistance, IncrementalEqualsFromScratchOrthographic) {
  checkIncrementalEqualsFromScratch(Projection::Orthographic, 2.5f);
}

TEST(SeedlingDistance, IncrementalEqualsFromScratchPerspective) {
  checkIncrementalEqualsFromScratch(Projection::Perspective, 2.0f);
}

TEST(SeedlingDistance, IncrementalEqualsFromScratchEyeInside) {
  checkIncrementalEqualsFromScratch(Projection::Perspective, 0.3f);
}

TEST(SeedlingDistance, BitIdenticalForAnyThreadCount) {
  Fixture f = makeFixture(Projection::Orthographic);
  CacheChannels ch;
  ch.seedlings = 1;
  auto a = SampleCache::build(f.sampler, f.view, f.sampling, f.shading, ch);
  auto b = SampleCache::build(f.sampler, f.view, f.sampling, f.shading, ch);
  ASSERT_TRUE(a.ok() && b.ok());
  DistanceUpdates up;
  for (int i = 0; i < 30; ++i) up.voxels.push_back({i, 15 + (i % 5), 14});
  const DirtyRays da = a->applyDistances(up, 1), db = b->applyDistances(up, 3);
  EXPECT_EQ(da.rays, db.rays);
  EXPECT_EQ(a->distanceChannel(0), b->distanceChannel(0));
  EXPECT_GT(da.samplesChanged, 0);
}

TEST(SeedlingDistance, SingleVoxelSeedlingRendersLikeASeed) {
  // Oracle: a seedling of one voxel is a seed sphere; the seed's matte is computed exactly from
  // sample positions, the seedling's from 8-bit distance codes (step maxD/254 = 0.03 mm).
  Fixture f = makeFixture(Projection::Orthographic);
  CacheChannels ch;
  ch.seedlings = 1;
  ch.maxDistanceMm = 8;
  auto cache = SampleCache::build(f.sampler, f.view, f.sampling, f.shading, ch);
  ASSERT_TRUE(cache.ok());
  const glm::ivec3 v(16, 15, 14);
  cache->applyDistances({0, {v}});
  Seed seed;
  seed.positionVoxel = glm::vec3(v);
  seed.mn = 0.1f;
  seed.mx = 1.0f;
  seed.radiusMm = 7.0f;
  SeedlingMatte sm{seed.mn, seed.mx, seed.radiusMm, {1, 1, 1}, 0.0f, true};
  Image asSeed, asSeedling;
  Compositor(*cache, f.shading, MapSettings{blobTf(false), {seed}, {}}).compositeAll(asSeed);
  Compositor(*cache, f.shading, MapSettings{blobTf(false), {}, {sm}}).compositeAll(asSeedling);
  const ImageDifference d = compareImages(asSeed, asSeedling);
  EXPECT_GT(d.psnrDb, 50.0) << d.rmse;
  EXPECT_LT(d.maxAbs, 0.02);
  // And it is not trivially equal to the unmatted image.
  Image plain;
  Compositor(*cache, f.shading, MapSettings{blobTf(false), {}, {}}).compositeAll(plain);
  EXPECT_GT(compareImages(plain, asSeedling).maxAbs, 0.1);
}

TEST(SeedlingDistance, ClearAndRestore) {
  Fixture f = makeFixture(Projection::Orthographic);
  CacheChannels ch;
  ch.seedlings = 2;
  auto cache = SampleCache::build(f.sampler, f.view, f.sampling, f.shading, ch);
  ASSERT_TRUE(cache.ok());
  cache->applyDistances({1, {{10, 10, 10}, {11, 10, 10}}});
  const std::vector<uint8_t> snapshot = cache->distanceChannel(1);
  EXPECT_EQ(cache->distanceChannel(0), std::vector<uint8_t>(snapshot.size(), 255));  // untouched
  const DirtyRays cleared = cache->clearDistances(1);
  EXPECT_FALSE(cleared.rays.empty());
  EXPECT_EQ(cache->distanceChannel(1), std::vector<uint8_t>(snapshot.size(), 255));
  const DirtyRays restored = cache->restoreDistances(1, snapshot);
  EXPECT_EQ(restored.rays, cleared.rays);
  EXPECT_EQ(cache->distanceChannel(1), snapshot);
}

TEST(SeedlingDistance, VoxelsFarOutsideTouchNothing) {
  Fixture f = makeFixture(Projection::Orthographic);
  CacheChannels ch;
  ch.seedlings = 1;
  auto cache = SampleCache::build(f.sampler, f.view, f.sampling, f.shading, ch);
  ASSERT_TRUE(cache.ok());
  const DirtyRays d = cache->applyDistances({0, {{500, 500, 500}, {-400, 3, 3}}});
  EXPECT_TRUE(d.rays.empty());
  EXPECT_EQ(d.samplesChanged, 0);
}

}  // namespace
}  // namespace seed
