// SPDX-License-Identifier: MIT
#include "engine/render/compositor.h"
#include "engine/render/reference_renderer.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

using testing::blobTf;
using testing::blobVolume;
using testing::smallPose;

struct Scene {
  Sampler sampler;
  ViewGeometry view;
  Sampling sampling;
  Shading shading;
};

Scene makeScene(std::shared_ptr<const Volume> vol, CameraPose pose, float step = 1.0f) {
  Sampling sampling;
  sampling.stepVoxels = step;
  sampling.transparent = {true, -1e9f, 120.0f};
  const VolumeGeometry g = vol->geometry();
  return Scene{Sampler(std::move(vol), 2), ViewGeometry(pose, g), sampling, testing::twoLights()};
}

// The cache path differs from the oracle only by 8-bit quantization of value and the 16-bit
// octahedral normal code. Over these scenes that stays below 1.5/255 RMSE and 12/255 at worst (steep opacity
// ramps over one value code): tolerances from measured errors with about 2x margin.
void expectMatchesReference(const Scene& s, const MapSettings& maps, const SampleCache& cache, double minPsnr = 45.0,
                            double maxAbs = 0.05) {
  Image img;
  Compositor(cache, s.shading, maps).compositeAll(img, 2);
  const Image ref = renderReference(s.sampler, s.view, s.sampling, s.shading, maps, RenderMode::Composite, 2);
  const ImageDifference d = compareImages(img, ref);
  EXPECT_TRUE(d.finite);
  EXPECT_GT(d.psnrDb, minPsnr) << "rmse " << d.rmse;
  EXPECT_LT(d.maxAbs, maxAbs);
}

TEST(Compositor, MatchesTheReferenceForSeveralTfsWithoutRebuilding) {
  Scene s = makeScene(blobVolume(), smallPose(64, 56));
  TransferFunction withGradient = blobTf(false);
  withGradient.gradientOpacity = {{0, 0.2f}, {60, 1.0f}};
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {true, false});
  ASSERT_TRUE(cache.ok());
  for (const TransferFunction& tf : {blobTf(false), blobTf(true), withGradient}) {
    ASSERT_TRUE(cache->compatibleWith(s.sampling, s.shading, tf));
    expectMatchesReference(s, MapSettings{tf, {}}, *cache);
  }
}

// Oracle for the quantization itself: the reference with the cache's widths (8-bit value, 8+8-bit
// normal codes, shading terms rounded to half) must reproduce the cache path to float rounding.
TEST(Compositor, EqualsTheReferenceWithTheSameQuantization) {
  Scene s = makeScene(blobVolume(), smallPose(64, 56));
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(cache.ok());
  Seed seed;
  seed.positionVoxel = {18, 18, 16};
  seed.radiusMm = 10;
  for (const MapSettings& maps : {MapSettings{blobTf(false), {}, {}}, MapSettings{blobTf(true), {seed}, {}}}) {
    Image img;
    Compositor(*cache, s.shading, maps).compositeAll(img);
    Quantization q;
    q.valueBits = 8;
    q.normalBits = 8;
    q.halfShading = true;
    const Image ref =
        renderReference(s.sampler, s.view, s.sampling, s.shading, maps, RenderMode::Composite, 2, nullptr, q);
    EXPECT_LT(compareImages(img, ref).maxAbs, 1e-5);  // measured 2.4e-7; 1.5e-4 without the half rounding
    // ... while the float reference differs by the quantization error.
    const Image exact = renderReference(s.sampler, s.view, s.sampling, s.shading, maps);
    EXPECT_GT(compareImages(img, exact).maxAbs, 2e-4);
  }
}

// Light edits need no rebuild: one cache built under two lights re-composites moved, added and
// removed lights and a new shininess, orthographic and perspective, equal to the reference with
// the cache's quantization (to float rounding) and near the float reference.
TEST(Compositor, LightEditsWithoutRebuildMatchTheReference) {
  CameraPose perspective = smallPose(48, 44);
  perspective.projection = Projection::Perspective;
  perspective.fovDeg = 50;
  for (const CameraPose& pose : {smallPose(64, 56), perspective}) {
    Scene s = makeScene(blobVolume(), pose);
    auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
    ASSERT_TRUE(cache.ok());
    Shading moved = s.shading;
    moved.lights[0].directionView = {0.7f, -0.2f, 0.4f};
    moved.material.shininess = 6.0f;
    Shading three = moved;
    three.lights.push_back(Light{{-0.8f, 0.1f, 0.3f}, {0.2f, 0.4f, 1.0f}, 0.7f});
    Shading none = s.shading;
    none.lights.clear();
    Shading backLit = s.shading;
    backLit.lights = {Light{{0, 0, -1}, {1, 1, 1}, 1.0f}};  // lights only faces turned away
    const MapSettings maps{blobTf(false), {}, {}};
    Quantization q;
    q.valueBits = 8;
    q.normalBits = 8;
    q.halfShading = true;
    Image before;
    Compositor(*cache, s.shading, maps).compositeAll(before, 2);
    for (const Shading& shading : {moved, three, none, backLit}) {
      ASSERT_TRUE(cache->compatibleWith(s.sampling, shading, maps.transfer));
      Image img;
      Compositor(*cache, shading, maps).compositeAll(img, 2);
      const Image same =
          renderReference(s.sampler, s.view, s.sampling, shading, maps, RenderMode::Composite, 2, nullptr, q);
      EXPECT_LT(compareImages(img, same).maxAbs, 1e-5);
      const ImageDifference d = compareImages(img, renderReference(s.sampler, s.view, s.sampling, shading, maps));
      EXPECT_GT(d.psnrDb, 40.0) << "rmse " << d.rmse;
      EXPECT_LT(d.maxAbs, 0.05);
      EXPECT_GT(compareImages(img, before).maxAbs, 0.02);  // the edit did change the image
    }
  }
}

TEST(Compositor, MattesAndCutAwaysMatchTheReference) {
  Scene s = makeScene(blobVolume(), smallPose(64, 56));
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(cache.ok());
  Seed a;
  a.positionVoxel = {14, 14, 16};
  a.radiusMm = 9;
  a.mn = 0.05f;
  Seed b = a;
  b.positionVoxel = {26, 22, 14};
  b.mn = 0.0f;
  b.mx = 0.6f;
  b.cut = CutSide::KeepBehind;
  Seed hole = a;
  hole.mn = 1.0f;
  hole.mx = 0.0f;
  Seed oblique = b;  // a fixed plane, tilted against every axis of the view
  oblique.cutNormalMm = {0.3f, -0.8f, 0.5f};
  for (const std::vector<Seed>& seeds :
       {std::vector<Seed>{a}, std::vector<Seed>{a, b}, std::vector<Seed>{hole}, std::vector<Seed>{a, oblique}}) {
    expectMatchesReference(s, MapSettings{blobTf(false), seeds}, *cache);
  }
}

TEST(Compositor, AnisotropicSpacingAndPerspectiveFromInside) {
  CameraPose pose = smallPose(48, 48);
  pose.projection = Projection::Perspective;
  pose.distanceScale = 0.4f;  // the eye sits inside the volume
  pose.fovDeg = 70;
  Scene s = makeScene(blobVolume({40, 36, 12}, {0.8, 0.8, 2.5}), pose, 0.5f);
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(cache.ok());
  expectMatchesReference(s, MapSettings{blobTf(false), {}}, *cache);
}

TEST(Compositor, BitIdenticalForAnyThreadCount) {
  Scene s = makeScene(blobVolume(), smallPose(64, 56));
  Seed seed;
  seed.positionVoxel = {20, 18, 16};
  const MapSettings maps{blobTf(true), {seed}};
  auto c1 = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {}, {4ull << 30, 1});
  auto c3 = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {}, {4ull << 30, 3});
  ASSERT_TRUE(c1.ok() && c3.ok());
  Image a, b;
  Compositor(*c1, s.shading, maps).compositeAll(a, 1);
  Compositor(*c3, s.shading, maps).compositeAll(b, 3);
  EXPECT_EQ(0, std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)));
  const Image r1 = renderReference(s.sampler, s.view, s.sampling, s.shading, maps, RenderMode::Composite, 1);
  const Image r3 = renderReference(s.sampler, s.view, s.sampling, s.shading, maps, RenderMode::Composite, 3);
  EXPECT_EQ(0, std::memcmp(r1.pixels.data(), r3.pixels.data(), r1.pixels.size() * sizeof(glm::vec4)));
}

TEST(Compositor, DirtyRaysEqualTheFullImageThere) {
  Scene s = makeScene(blobVolume(), smallPose(40, 40));
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(cache.ok());
  Image full, part;
  Compositor(*cache, s.shading, MapSettings{blobTf(true), {}}).compositeAll(full);
  Compositor(*cache, s.shading, MapSettings{blobTf(false), {}}).compositeAll(part);
  std::vector<uint32_t> dirty;
  for (uint32_t r = 0; r < 1600; r += 7) dirty.push_back(r);
  Compositor(*cache, s.shading, MapSettings{blobTf(true), {}}).compositeRays(dirty, part, 2);
  for (uint32_t r = 0; r < 1600; ++r) {
    if (r % 7 == 0) {
      EXPECT_EQ(part.pixels[r], full.pixels[r]) << r;
    }
  }
}

TEST(Compositor, MipMatchesTheReference) {
  Scene s = makeScene(blobVolume(), smallPose(48, 40));
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(cache.ok());
  Image mip;
  Compositor(*cache, s.shading, MapSettings{}, RenderMode::Mip).compositeAll(mip);
  const Image ref = renderReference(s.sampler, s.view, s.sampling, s.shading, MapSettings{}, RenderMode::Mip);
  const ImageDifference d = compareImages(mip, ref);
  EXPECT_LE(d.maxAbs, 0.5 / 255 + 1e-6);  // one value code of rounding
}

TEST(Compositor, OpacityZeroAndOne) {
  Scene s = makeScene(blobVolume(), smallPose(32, 32));
  s.sampling.earlyTermination = 1.0f;
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(cache.ok());
  MapSettings zero;
  zero.transfer.opacity = {{0, 0}, {1000, 0}};
  Image img;
  Compositor(*cache, s.shading, zero).compositeAll(img);
  for (const auto& p : img.pixels) EXPECT_EQ(p, glm::vec4(s.shading.background, 0.0f));
  MapSettings one;
  one.transfer.opacity = {{0, 1}, {1000, 1}};
  Compositor(*cache, s.shading, one).compositeAll(img);
  const ImageDifference d = compareImages(img, renderReference(s.sampler, s.view, s.sampling, s.shading, one));
  EXPECT_LT(d.maxAbs, 0.02);
  int opaque = 0;
  for (const auto& p : img.pixels) opaque += p.a == 1.0f;
  EXPECT_GT(opaque, 100);
}

TEST(Compositor, EmptyAndConstantVolumes) {
  VolumeGeometry g;
  g.dims = {8, 8, 8};
  for (float value : {0.0f, 500.0f}) {
    auto vol = std::make_shared<const Volume>(Volume::fromFloats(g, std::vector<float>(512, value), "const"));
    Scene s = makeScene(vol, smallPose(16, 16));
    auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
    ASSERT_TRUE(cache.ok());
    Image img;
    Compositor(*cache, s.shading, MapSettings{blobTf(false), {}}).compositeAll(img);
    const Image ref = renderReference(s.sampler, s.view, s.sampling, s.shading, MapSettings{blobTf(false), {}});
    const ImageDifference d = compareImages(img, ref);
    EXPECT_TRUE(d.finite);
    EXPECT_LT(d.maxAbs, 0.02) << value;
    if (value == 0.0f) {
      EXPECT_EQ(cache->stats().samplesKept, 0);  // all transparent
    }
  }
}

TEST(Compositor, NanVoxelsNeverReachTheImage) {
  VolumeGeometry g;
  g.dims = {10, 10, 10};
  std::vector<float> v(1000, 600.0f);
  for (int i = 0; i < 1000; i += 3) v[i] = NAN;
  v[5] = INFINITY;
  auto vol = std::make_shared<const Volume>(Volume::fromFloats(g, v, "nan"));
  Scene s = makeScene(vol, smallPose(16, 16));
  auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {true, false});
  ASSERT_TRUE(cache.ok());
  Image img;
  Compositor(*cache, s.shading, MapSettings{blobTf(false), {}}).compositeAll(img);
  for (const auto& p : img.pixels)
    ASSERT_TRUE(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a));
}

}  // namespace
}  // namespace seed
