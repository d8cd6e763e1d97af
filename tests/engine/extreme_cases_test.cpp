// SPDX-License-Identifier: MIT
// Stiff and extreme inputs for the rendering path: each checks that no NaN/Inf reaches an image,
// nothing crashes, and the answer is right where a right answer exists.
#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"
#include "engine/render/compositor.h"
#include "engine/render/reference_renderer.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

bool allFinite(const Image& img) {
  for (const auto& p : img.pixels)
    if (!(std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a))) return false;
  return true;
}

struct Rendered {
  Image cached, reference;
};

Rendered renderBoth(std::shared_ptr<const Volume> vol, CameraPose pose, Sampling sampling, const MapSettings& maps,
                    Shading shading = {}, CacheChannels ch = {}) {
  Sampler sampler(vol);
  const ViewGeometry view(pose, vol->geometry());
  ch.gradientMagnitude |= maps.transfer.usesGradient();
  auto cache = SampleCache::build(sampler, view, sampling, shading, ch);
  SEED_CHECK(cache.ok());
  Rendered r;
  Compositor(*cache, shading, maps).compositeAll(r.cached);
  r.reference = renderReference(sampler, view, sampling, shading, maps);
  return r;
}

MapSettings flat(float opacity) {
  MapSettings m;
  m.transfer.opacity = {{-1e30f, opacity}, {1e30f, opacity}};
  m.transfer.color = {{0, {1, 1, 1}}};
  return m;
}

Shading ambientOnly() {
  Shading s;
  s.material = Material{1, 0, 0, 1};
  return s;
}

std::shared_ptr<const Volume> constant(glm::ivec3 dims, glm::dvec3 spacing, float v) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  return std::make_shared<const Volume>(Volume::fromFloats(g, std::vector<float>(g.voxelCount(), v), "const"));
}

// Opacity near 0 with a tiny step: 1e-7 per voxel over ~16 voxels in 1/64-voxel steps must give
// 1 - (1 - 1e-7)^L, not 0 from cancellation.
TEST(ExtremeCases, TinyOpacityWithTinyStepsStaysAccurate) {
  Sampling sampling;
  sampling.stepVoxels = 1.0f / 64;
  sampling.earlyTermination = 1.0f;
  CameraPose pose;
  pose.width = pose.height = 1;
  pose.azimuthDeg = 90;  // along -i through 16 voxels
  const auto r = renderBoth(constant({16, 4, 4}, {1, 1, 1}, 5), pose, sampling, flat(1e-7f), ambientOnly());
  const double expected = -std::expm1(16.0 * std::log1p(-1e-7));
  EXPECT_NEAR(r.reference.at(0, 0).a, expected, 1e-3 * expected);
  EXPECT_NEAR(r.cached.at(0, 0).a, expected, 1e-3 * expected);
}

// Opacity near 1: the pixel saturates, stays <= 1 and finite.
TEST(ExtremeCases, OpacityNearOneSaturates) {
  Sampling sampling;
  sampling.stepVoxels = 0.01f;
  sampling.earlyTermination = 1.0f;
  CameraPose pose;
  pose.width = pose.height = 3;
  const auto r = renderBoth(constant({8, 8, 8}, {1, 1, 1}, 5), pose, sampling, flat(1.0f - 1e-6f), ambientOnly());
  for (const Image* img : {&r.cached, &r.reference}) {
    ASSERT_TRUE(allFinite(*img));
    EXPECT_NEAR(img->at(1, 1).a, 1.0f, 1e-5);
    EXPECT_LE(img->at(1, 1).r, 1.0f + 1e-5f);
  }
}

TEST(ExtremeCases, RadiusZeroAndLargerThanTheVolume) {
  auto vol = testing::blobVolume({20, 20, 20});
  Sampling sampling;
  CameraPose pose = testing::smallPose(24, 24);
  Seed s;
  s.positionVoxel = {10, 10, 10};
  s.mn = 0.3f;
  s.mx = 1.0f;
  MapSettings maps{testing::blobTf(false), {s}, {}};
  for (float r : {0.0f, 1e-30f, 1e6f, 1e30f}) {
    maps.seeds[0].radiusMm = r;
    const auto out = renderBoth(vol, pose, sampling, maps);
    ASSERT_TRUE(allFinite(out.cached) && allFinite(out.reference)) << r;
    EXPECT_LT(compareImages(out.cached, out.reference).maxAbs, 0.02) << r;
  }
  // r far beyond the volume is the unmatted image (beta ~ 1 everywhere).
  const auto unmatted = renderBoth(vol, pose, sampling, MapSettings{testing::blobTf(false), {}, {}});
  maps.seeds[0].radiusMm = 1e6f;
  const auto huge = renderBoth(vol, pose, sampling, maps);
  EXPECT_LT(compareImages(huge.reference, unmatted.reference).maxAbs, 1e-4);
}

TEST(ExtremeCases, HugeAndZeroGradients) {
  VolumeGeometry g;
  g.dims = {12, 12, 12};
  std::vector<float> v(g.voxelCount());
  for (int64_t i = 0; i < g.voxelCount(); ++i) v[i] = (i % 2) ? 3e37f : -3e37f;  // |grad| ~ 3e37/mm
  auto vol = std::make_shared<const Volume>(Volume::fromFloats(g, v, "huge"));
  MapSettings maps = flat(0.2f);
  maps.transfer.gradientOpacity = {{0, 0.5f}, {1e38f, 1.0f}};
  const auto r = renderBoth(vol, testing::smallPose(16, 16), Sampling{}, maps);
  EXPECT_TRUE(allFinite(r.cached));
  EXPECT_TRUE(allFinite(r.reference));
  const auto z = renderBoth(constant({6, 6, 6}, {1, 1, 1}, 1), testing::smallPose(8, 8), Sampling{}, maps);
  EXPECT_TRUE(allFinite(z.cached) && allFinite(z.reference));
  EXPECT_LT(compareImages(z.cached, z.reference).maxAbs, 0.02);
}

TEST(ExtremeCases, SingleVoxelAnd1x1xNVolumes) {
  for (glm::ivec3 dims : {glm::ivec3(1, 1, 1), glm::ivec3(1, 1, 40), glm::ivec3(40, 1, 1)}) {
    // 128 px: a 1 mm column must be wider than the pixel spacing to be hit at all.
    const auto r =
        renderBoth(constant(dims, {1, 1, 1}, 7), testing::smallPose(128, 128), Sampling{}, flat(0.5f), ambientOnly());
    ASSERT_TRUE(allFinite(r.cached)) << dims.x << "x" << dims.y << "x" << dims.z;
    EXPECT_LT(compareImages(r.cached, r.reference).maxAbs, 0.01);
    float maxA = 0;
    for (const auto& p : r.reference.pixels) maxA = std::max(maxA, p.a);
    EXPECT_GT(maxA, 0.2f) << dims.x << "x" << dims.y << "x" << dims.z;  // visible: full voxel extent
  }
}

TEST(ExtremeCases, ExtremeAnisotropy) {
  auto vol = testing::blobVolume({40, 36, 6}, {0.1, 0.1, 5.0});
  Sampling sampling;
  sampling.transparent = {true, -1e9f, 120.0f};
  const auto r = renderBoth(vol, testing::smallPose(32, 32), sampling, MapSettings{testing::blobTf(false), {}, {}});
  ASSERT_TRUE(allFinite(r.cached));
  EXPECT_GT(compareImages(r.cached, r.reference).psnrDb, 45);
}

TEST(ExtremeCases, SixteenBitFullRange) {
  VolumeGeometry g;
  g.dims = {16, 16, 16};
  std::vector<uint8_t> bytes(g.voxelCount() * 2);
  for (int64_t i = 0; i < g.voxelCount(); ++i) {
    const uint16_t v = uint16_t((i * 977) % 65536);
    std::memcpy(&bytes[2 * i], &v, 2);
  }
  auto vol = std::make_shared<const Volume>(Volume(g, ScalarType::U16, std::move(bytes), "u16"));
  EXPECT_GT(vol->maxValue(), 65000.0);
  EXPECT_EQ(vol->minValue(), 0.0);
  MapSettings maps;
  maps.transfer.opacity = {{0, 0}, {65535, 0.3f}};
  const auto r = renderBoth(vol, testing::smallPose(16, 16), Sampling{}, maps);
  ASSERT_TRUE(allFinite(r.cached));
  EXPECT_GT(compareImages(r.cached, r.reference).psnrDb, 40);
}

TEST(ExtremeCases, FloatNanAndInfVoxels) {
  VolumeGeometry g;
  g.dims = {10, 10, 10};
  std::vector<float> v(1000, 300.0f);
  const float inf = std::numeric_limits<float>::infinity();
  for (int i = 0; i < 1000; i += 7) v[i] = NAN;
  for (int i = 3; i < 1000; i += 11) v[i] = (i % 2) ? inf : -inf;
  auto vol = std::make_shared<const Volume>(Volume::fromFloats(g, v, "nan"));
  EXPECT_EQ(vol->minValue(), 300.0);
  const auto r = renderBoth(vol, testing::smallPose(16, 16), Sampling{}, flat(0.3f));
  EXPECT_TRUE(allFinite(r.cached) && allFinite(r.reference));
}

TEST(ExtremeCases, ImageSizes1x1And4096x4096) {
  auto vol = constant({4, 4, 4}, {1, 1, 1}, 10);
  CameraPose one;
  one.width = one.height = 1;
  EXPECT_TRUE(allFinite(renderBoth(vol, one, Sampling{}, flat(0.5f)).cached));
  CameraPose big;
  big.width = big.height = 4096;
  Sampler sampler(vol);
  Sampling sampling;
  sampling.stepVoxels = 2;
  auto cache = SampleCache::build(sampler, ViewGeometry(big, vol->geometry()), sampling, Shading{}, {});
  ASSERT_TRUE(cache.ok());
  Image img;
  Compositor(*cache, Shading{}, flat(0.5f)).compositeAll(img);
  EXPECT_EQ(img.width, 4096);
  EXPECT_TRUE(allFinite(img));
  EXPECT_GT(img.at(2048, 2048).a, 0.5f);
  EXPECT_EQ(img.at(0, 0).a, 0.0f);
}

TEST(ExtremeCases, StepTooSmallForTheBudgetIsAClearError) {
  auto vol = constant({32, 32, 32}, {1, 1, 1}, 10);
  Sampler sampler(vol);
  Sampling sampling;
  sampling.stepVoxels = 1e-4f;
  CacheBuildOptions opt;
  opt.memoryBudgetBytes = 64ull << 20;
  CameraPose pose;
  pose.width = pose.height = 32;
  auto cache = SampleCache::build(sampler, ViewGeometry(pose, vol->geometry()), sampling, Shading{}, {}, opt);
  ASSERT_FALSE(cache.ok());
  EXPECT_NE(cache.error().reason.find("MiB"), std::string::npos) << cache.error().reason;
}

TEST(ExtremeCases, VoxelAndByteCountsSaturateInsteadOfWrapping) {
  VolumeGeometry g;
  g.dims = {2, 3, 4};
  EXPECT_EQ(g.voxelCount(), 24);
  EXPECT_EQ(g.byteCount(2), 48u);
  g.dims = {1 << 30, 1 << 30, 1 << 30};  // 2^90 voxels
  EXPECT_EQ(g.voxelCount(), std::numeric_limits<int64_t>::max());
  EXPECT_EQ(g.byteCount(4), std::numeric_limits<uint64_t>::max());
  g.dims = {1 << 21, 1 << 21, 1 << 21};  // 2^63: one past int64
  EXPECT_EQ(g.voxelCount(), std::numeric_limits<int64_t>::max());
  g.dims = {1 << 20, 1 << 20, 1 << 20};  // 2^60 fits, 2^62 bytes fit, 2^64 do not
  EXPECT_EQ(g.voxelCount(), int64_t(1) << 60);
  EXPECT_EQ(g.byteCount(4), uint64_t(1) << 62);
  EXPECT_EQ(g.byteCount(16), std::numeric_limits<uint64_t>::max());
  g.dims = {0, 5, 5};  // not validated yet: no voxels rather than a negative count
  EXPECT_EQ(g.voxelCount(), 0);
  g.dims = {-3, 5, 5};
  EXPECT_EQ(g.voxelCount(), 0);
  EXPECT_EQ(g.byteCount(8), 0u);
}

}  // namespace
}  // namespace seed
