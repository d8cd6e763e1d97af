// SPDX-License-Identifier: MIT
#include "engine/render/sample_cache.h"
#include "engine/render/reference_renderer.h"

#include <cstring>

#include <gtest/gtest.h>

#include "engine/render/compositor.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

using testing::blobVolume;
using testing::smallPose;

// Decodes the runs of every ray back into a stored/skipped pattern and compares it with a
// brute-force classification of each sample position.
// At 48x40 and at 400x300 (120,000 rays: several blocks of the two-level ray rank).
class SampleCacheViews : public ::testing::TestWithParam<std::pair<int, int>> {};
INSTANTIATE_TEST_SUITE_P(Sizes, SampleCacheViews, ::testing::Values(std::pair{48, 40}, std::pair{400, 300}));

TEST_P(SampleCacheViews, RunLengthEncodingRoundTrips) {
  Sampler sampler(blobVolume(), 2);
  const ViewGeometry view(smallPose(GetParam().first, GetParam().second), sampler.volume().geometry());
  Sampling sampling;
  sampling.stepVoxels = 0.7f;
  sampling.transparent = {true, -1e9f, 200.0f};
  auto cache = SampleCache::build(sampler, view, sampling, Shading{}, {});
  ASSERT_TRUE(cache.ok()) << cache.error().message();
  const float step = stepMm(sampling, sampler.spacingMm());
  int64_t stored = 0, total = 0;
  for (int y = 0; y < view.height(); ++y)
    for (int x = 0; x < view.width(); ++x) {
      const int64_t r = int64_t(y) * view.width() + x;
      const Ray ray = view.ray(x, y);
      const int n = sampleCount(ray, step);
      total += n;
      std::vector<bool> expected(n), decoded(n, false);
      for (int k = 0; k < n; ++k)
        expected[k] = !sampling.transparent.contains(
            sampler.value((ray.originMm + ray.dirMm * (ray.tNear + (k + 0.5f) * step)) / sampler.spacingMm()));
      const auto rec = cache->ray(r);
      int64_t k = 0;
      uint64_t s = rec.firstSample;
      for (uint32_t i = 0; i < rec.runCount; ++i) {
        const CacheRun run = cache->runs()[rec.firstRun + i];
        k += run.skip;
        for (int c = 0; c < run.count; ++c, ++k, ++s) {
          ASSERT_LT(k, n);
          decoded[k] = true;
        }
      }
      EXPECT_EQ(s, rec.endSample);
      EXPECT_EQ(decoded, expected) << "ray " << x << "," << y;
      stored += std::count(expected.begin(), expected.end(), true);
    }
  // Walking the records in ray order (the compositor's whole-image path) finds the same spans.
  uint32_t i = 0;
  for (int64_t r = 0; r < view.rayCount(); ++r) {
    ASSERT_EQ(cache->recordsBefore(r), i) << "ray " << r;
    const auto rec = cache->ray(r);
    ASSERT_EQ(cache->hasSamples(r), rec.runCount > 0);
    if (!cache->hasSamples(r)) continue;
    const auto walked = cache->storedRay(i++);
    ASSERT_EQ(walked.firstSample, rec.firstSample);
    ASSERT_EQ(walked.endSample, rec.endSample);
    ASSERT_EQ(walked.firstRun, rec.firstRun);
    ASSERT_EQ(walked.runCount, rec.runCount);
  }
  EXPECT_EQ(cache->storedRayCount(), i);
  if (view.rayCount() > 64 * 512) {
    EXPECT_GT(i, 4096u);
  }  // records in several rank blocks
  const CacheStats st = cache->stats();
  EXPECT_EQ(st.samplesKept, stored);
  EXPECT_EQ(st.samplesTotal, total);
  EXPECT_EQ(st.raw3Bytes, uint64_t(total) * 3);
  EXPECT_GT(st.samplesKept, 0);
  EXPECT_LT(st.samplesKept, st.samplesTotal);
}

TEST(SampleCache, RunsLongerThanOneEncodedRunAreSplit) {
  // A 1-pixel view down a 2x2x200 column at a step of 0.002 voxels: ~100,000 samples per ray.
  VolumeGeometry g;
  g.dims = {2, 2, 200};
  std::vector<float> v(g.voxelCount(), 0.0f);
  for (int i = 0; i < 4; ++i) v[199 * 4 + i] = v[198 * 4 + i] = 100.0f;  // bright far end
  auto vol = std::make_shared<const Volume>(Volume::fromFloats(g, v, "column"));
  Sampler sampler(vol);
  CameraPose pose;
  pose.width = pose.height = 1;
  pose.elevationDeg = -89.9f;  // looking up along +k: the dark end comes first
  const ViewGeometry view(pose, g);
  Sampling sampling;
  sampling.stepVoxels = 0.002f;
  sampling.earlyTermination = 1.0f;
  for (bool skipDark : {true, false}) {
    sampling.transparent = {skipDark, -1.0f, 1.0f};
    auto cache = SampleCache::build(sampler, view, sampling, Shading{}, {});
    ASSERT_TRUE(cache.ok());
    const auto st = cache->stats();
    EXPECT_GT(st.samplesTotal, 65535 + 1000);
    EXPECT_GE(st.runs, 2);  // one skip or one count over 65535 needs a split
    // Decoded positions agree with the oracle: the composite matches the reference render.
    MapSettings maps;
    maps.transfer.opacity = {{0, 0.001f}, {100, 0.002f}};
    Image img;
    Compositor(*cache, Shading{}, maps).compositeAll(img, 1);
    const Image ref = renderReference(sampler, view, sampling, Shading{}, maps);
    EXPECT_NEAR(img.at(0, 0).a, ref.at(0, 0).a, 0.02f * ref.at(0, 0).a) << skipDark;
    // Only the bright end (about 3 voxels at 0.002) or the whole column (~200 voxels).
    EXPECT_GT(ref.at(0, 0).a, skipDark ? 0.004f : 0.15f);
  }
}

TEST(SampleCache, ChannelsAreOnlyThoseAskedFor) {
  Sampler sampler(blobVolume());
  const ViewGeometry view(smallPose(16, 16), sampler.volume().geometry());
  auto plain = SampleCache::build(sampler, view, Sampling{}, Shading{}, {});
  auto full = SampleCache::build(sampler, view, Sampling{}, testing::twoLights(), {true, 1});
  ASSERT_TRUE(plain.ok() && full.ok());
  EXPECT_EQ(plain->stats().channels, (std::vector<std::string>{"value:u8", "normal:oct16"}));
  EXPECT_EQ(full->stats().channels,
            (std::vector<std::string>{"value:u8", "normal:oct16", "gradient:u8", "distance0:u8"}));
  const auto a = plain->stats(), b = full->stats();
  ASSERT_GT(a.samplesKept, 0);
  EXPECT_EQ(b.encodedBytes - a.encodedBytes, uint64_t(a.samplesKept) * 2);  // gradient + one seedling
  // The layout does not grow with the lights: 3 bytes per stored sample plus runs and records.
  auto three = SampleCache::build(sampler, view, Sampling{}, testing::twoLights(), {});
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(three->stats().encodedBytes, a.encodedBytes);
  EXPECT_EQ(0, std::memcmp(three->normals(), plain->normals(), size_t(a.samplesKept) * 2));
  EXPECT_LT(a.encodedBytes, uint64_t(a.samplesKept) * 3 + uint64_t(a.runs) * 4 + uint64_t(a.raysHit + 1) * 12 +
                                uint64_t(a.rays) / 8 * 2);
}

TEST(SampleCache, MemoryBudgetIsAClearError) {
  Sampler sampler(blobVolume());
  const ViewGeometry view(smallPose(64, 64), sampler.volume().geometry());
  Sampling sampling;
  sampling.stepVoxels = 0.01f;
  CacheBuildOptions options;
  options.memoryBudgetBytes = 1 << 20;
  auto cache = SampleCache::build(sampler, view, sampling, Shading{}, {}, options);
  ASSERT_FALSE(cache.ok());
  EXPECT_EQ(cache.error().field, "memoryBudgetBytes");
  EXPECT_NE(cache.error().reason.find("larger step"), std::string::npos) << cache.error().reason;
}

TEST(SampleCache, BadStepIsRefused) {
  Sampler sampler(blobVolume());
  const ViewGeometry view(smallPose(8, 8), sampler.volume().geometry());
  for (float step : {0.0f, -1.0f, NAN, INFINITY}) {
    Sampling sampling;
    sampling.stepVoxels = step;
    EXPECT_FALSE(SampleCache::build(sampler, view, sampling, Shading{}, {}).ok()) << step;
  }
}

TEST(SampleCache, CompatibilityTellsWhenToRebuild) {
  Sampler sampler(blobVolume());
  const ViewGeometry view(smallPose(8, 8), sampler.volume().geometry());
  Sampling sampling;
  Shading shading = testing::twoLights();
  auto cache = SampleCache::build(sampler, view, sampling, shading, {});
  ASSERT_TRUE(cache.ok());
  TransferFunction tf = testing::blobTf(false);
  EXPECT_TRUE(cache->compatibleWith(sampling, shading, tf));
  Shading recoloured = shading;
  recoloured.lights[1].color = {0.2f, 0.3f, 1.0f};
  recoloured.material.diffuse = 0.1f;
  EXPECT_TRUE(cache->compatibleWith(sampling, recoloured, tf));
  // Normals are stored, not shading: moved, added or removed lights and a new shininess keep it.
  Shading moved = shading;
  moved.lights[0].directionView = {0, 1, 0};
  moved.material.shininess = 3.0f;
  EXPECT_TRUE(cache->compatibleWith(sampling, moved, tf));
  moved.lights.push_back(moved.lights[0]);
  EXPECT_TRUE(cache->compatibleWith(sampling, moved, tf));
  moved.lights.clear();
  EXPECT_TRUE(cache->compatibleWith(sampling, moved, tf));
  Sampling opened = sampling;
  opened.transparent = {true, -1e9f, 10.0f};
  EXPECT_FALSE(cache->compatibleWith(opened, shading, tf));
  Sampling finer = sampling;
  finer.stepVoxels = 0.5f;
  EXPECT_FALSE(cache->compatibleWith(finer, shading, tf));
  tf.gradientOpacity = {{0, 0}, {10, 1}};
  EXPECT_FALSE(cache->compatibleWith(sampling, shading, tf));
}

}  // namespace
}  // namespace seed
