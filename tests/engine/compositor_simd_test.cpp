// SPDX-License-Identifier: MIT
// The SIMD compositor (compositor_simd.h) on every target this CPU runs against the scalar loop:
// bit-identical images and equal visited counts, for the whole image and for dirty rays. And the
// scalar loop's two shading tables (half, float: compositor_f16c.cpp) against each other.
#include "engine/render/compositor_simd.h"
#include "engine/render/simd_targets.h"

#include <cstring>

#include <gtest/gtest.h>

#include "engine/render/compositor.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

struct Case {
  TransferFunction tf;
  Shading shading;
  float earlyTermination;
  bool gradientChannel;
};

class SimdTargets : public ::testing::Test {
 protected:
  void TearDown() override {
    forceSimdTarget(0);
    Compositor::enableSimd(false);
    Compositor::enableHalfShading(true);
  }
};

bool sameImage(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}

TEST_F(SimdTargets, EveryTargetIsBitIdenticalToTheScalarLoop) {
  const auto vol = testing::blobVolume();
  Sampler sampler(vol, 2);
  const ViewGeometry view(testing::smallPose(61, 47), vol->geometry());  // ragged lane tails
  Sampling sampling;
  sampling.transparent = {true, -1e9f, 120.0f};
  TransferFunction withGradient = testing::blobTf(true);
  withGradient.gradientOpacity = {{0, 0.0f}, {30, 1.0f}};  // factor 0 on flat samples
  Shading white = testing::twoLights();
  for (Light& l : white.lights) l.color = glm::vec3(1.0f);
  const std::vector<Case> cases = {
      {testing::blobTf(false), testing::twoLights(), 0.99f, false},  // opaque: early termination
      {testing::blobTf(true), testing::twoLights(), 0.99f, false},   // translucent: long rays
      {testing::blobTf(true), white, 0.99f, false},                  // gray shading table
      {withGradient, testing::twoLights(), 0.99f, true},
      {testing::blobTf(false), testing::twoLights(), 0.0f, false},  // stops at the first opaque sample
      {testing::blobTf(true), testing::twoLights(), 1.0f, false},   // never stops
  };
  ASSERT_FALSE(simdTargets().empty());
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    sampling.earlyTermination = c.earlyTermination;
    auto cache = SampleCache::build(sampler, view, sampling, c.shading, {c.gradientChannel, 0});
    ASSERT_TRUE(cache.ok());
    const MapSettings maps{c.tf, {}};
    Compositor::enableSimd(false);
    Image scalar;
    const Compositor s(*cache, c.shading, maps);
    ASSERT_FALSE(s.simd());
    s.compositeAll(scalar, 2);
    std::vector<uint32_t> dirty;
    for (uint32_t r = 0; r < uint32_t(view.rayCount()); r += 3) dirty.push_back(r);
    Image scalarDirty(view.width(), view.height());
    s.compositeRays(dirty, scalarDirty, 2);
    const int64_t scalarVisited = s.lastSamplesVisited();
    Compositor::enableSimd(true);
    for (const int64_t t : simdTargets()) {
      forceSimdTarget(t);
      const Compositor v(*cache, c.shading, maps);
      ASSERT_TRUE(v.simd());
      Image image;
      v.compositeAll(image, 2);
      EXPECT_TRUE(sameImage(image, scalar)) << "case " << ci << " target " << simdTargetName(t);
      Image part(view.width(), view.height());
      v.compositeRays(dirty, part, 3);
      EXPECT_TRUE(sameImage(part, scalarDirty)) << "case " << ci << " target " << simdTargetName(t);
      EXPECT_EQ(v.lastSamplesVisited(), scalarVisited) << "case " << ci << " target " << simdTargetName(t);
    }
    forceSimdTarget(0);
  }
}

// Every specialisation of the scalar loop (seed matte, seedling mattes and tints, gradient TF,
// early termination 0 and 1, dirty rays) reads the half table on this CPU and the float one when
// that is switched off: the same image, bit for bit, and the same samples visited.
TEST_F(SimdTargets, HalfAndFloatShadingTablesGiveTheSameBits) {
  const auto vol = testing::blobVolume();
  Sampler sampler(vol, 2);
  const ViewGeometry view(testing::smallPose(53, 41), vol->geometry());
  Sampling sampling;
  sampling.transparent = {true, -1e9f, 120.0f};
  TransferFunction withGradient = testing::blobTf(true);
  withGradient.gradientOpacity = {{0, 0.1f}, {30, 1.0f}};
  Seed cut;
  cut.positionVoxel = {20, 18, 16};
  cut.radiusMm = 9;
  cut.mn = 0.05f;
  SeedlingMatte grown;
  grown.tintStrength = 0.6f;
  grown.tint = {0.9f, 0.2f, 0.1f};
  for (const float term : {0.99f, 0.0f, 1.0f}) {
    sampling.earlyTermination = term;
    auto cache = SampleCache::build(sampler, view, sampling, testing::twoLights(), {true, 1});
    ASSERT_TRUE(cache.ok());
    DistanceUpdates u;
    u.voxels = {{18, 18, 16}, {19, 18, 16}, {20, 19, 16}};
    cache->applyDistances(u, 2);
    std::vector<MapSettings> maps = {MapSettings{testing::blobTf(false), {}}, MapSettings{testing::blobTf(true), {}},
                                     MapSettings{withGradient, {}}, MapSettings{testing::blobTf(true), {cut}}};
    for (int i : {1, 3}) {
      MapSettings m = maps[size_t(i)];
      m.seedlings.push_back(grown);
      maps.push_back(m);
    }
    std::vector<uint32_t> dirty;
    for (uint32_t r = 1; r < uint32_t(view.rayCount()); r += 4) dirty.push_back(r);
    for (size_t mi = 0; mi < maps.size(); ++mi) {
      Image images[2], parts[2];
      int64_t visited[2], partVisited[2];
      for (int half : {1, 0}) {
        Compositor::enableHalfShading(half);
        const Compositor c(*cache, testing::twoLights(), maps[mi]);
        if (half && !c.halfShading()) GTEST_SKIP() << "this CPU lacks AVX2 or F16C: only the float table runs";
        ASSERT_EQ(c.halfShading(), bool(half));
        c.compositeAll(images[half], 2);
        visited[half] = c.lastSamplesVisited();
        parts[half] = Image(view.width(), view.height());
        c.compositeRays(dirty, parts[half], 2);
        partVisited[half] = c.lastSamplesVisited();
      }
      EXPECT_TRUE(sameImage(images[0], images[1])) << "term " << term << " maps " << mi;
      EXPECT_TRUE(sameImage(parts[0], parts[1])) << "term " << term << " maps " << mi;
      EXPECT_EQ(visited[0], visited[1]);
      EXPECT_EQ(partVisited[0], partVisited[1]);
      EXPECT_GT(visited[0], 0);
    }
  }
}

TEST_F(SimdTargets, MattesAndSeedlingsStayOnTheScalarLoop) {
  const auto vol = testing::blobVolume();
  Sampler sampler(vol, 2);
  const ViewGeometry view(testing::smallPose(), vol->geometry());
  Sampling sampling;
  auto cache = SampleCache::build(sampler, view, sampling, testing::twoLights(), {false, 1});
  ASSERT_TRUE(cache.ok());
  Compositor::enableSimd(true);
  Seed seed;
  seed.positionVoxel = {20, 18, 16};
  EXPECT_FALSE(Compositor(*cache, testing::twoLights(), MapSettings{testing::blobTf(true), {seed}}).simd());
  MapSettings seedling{testing::blobTf(true), {}};
  seedling.seedlings.push_back(SeedlingMatte{});
  EXPECT_FALSE(Compositor(*cache, testing::twoLights(), seedling).simd());
  EXPECT_TRUE(Compositor(*cache, testing::twoLights(), MapSettings{testing::blobTf(true), {}}).simd());
}

}  // namespace
}  // namespace seed
