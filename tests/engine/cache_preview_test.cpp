// SPDX-License-Identifier: MIT
// The progressive image of a cache build: finished rows equal the final composite's rows, rows
// arrive coarse to fine, unfinished rows copy the nearest finished one, and the cache is the
// same bit for bit with or without the preview, for any thread count.
#include "engine/render/cache_preview.h"

#include <algorithm>
#include <cstring>
#include <numeric>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"
#include "engine/render/compositor.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

using testing::blobTf;
using testing::blobVolume;
using testing::smallPose;

struct BlobScene {
  Sampler sampler;
  ViewGeometry view;
  Sampling sampling;
  Shading shading;
};

BlobScene blobSetup(CameraPose pose = smallPose(64, 56)) {
  Sampling sampling;
  sampling.stepVoxels = 0.8f;
  sampling.transparent = {true, -1e9f, 120.0f};
  auto vol = blobVolume();
  const VolumeGeometry g = vol->geometry();
  return BlobScene{Sampler(std::move(vol), 2), ViewGeometry(pose, g), sampling, testing::twoLights()};
}

Seed centreSeed(CutSide cut) {
  Seed s;
  s.positionVoxel = {20, 18, 16};
  s.radiusMm = 9;
  s.mn = 0.15f;
  s.cut = cut;
  return s;
}

// The final image as Scene::composite makes it for a mode.
Image finalImage(const SampleCache& cache, const Shading& shading, const MapSettings& maps, RenderMode mode) {
  Image composite, mip;
  if (mode != RenderMode::Mip) Compositor(cache, shading, maps, RenderMode::Composite).compositeAll(composite, 2);
  if (mode != RenderMode::Composite) Compositor(cache, shading, maps, RenderMode::Mip).compositeAll(mip, 2);
  return mode == RenderMode::Composite ? composite : mode == RenderMode::Mip ? mip : hconcat(composite, mip);
}

// The preview composites with the compositor's operations in its order, so today its rows are
// bit-identical. Tolerance: a compositor that reorders its float arithmetic (SIMD lanes, FMA)
// moves a pixel by a few ulps (< 1e-5), and in a rare ray flips the early-termination test by
// one sample (below 1 - earlyTermination of the colour, so < 0.02 here): at most 0.2% of pixels
// may exceed 1e-5.
void expectSameRows(const Image& preview, const Image& final, const std::string& what) {
  ASSERT_EQ(preview.width, final.width) << what;
  ASSERT_EQ(preview.height, final.height) << what;
  const ImageDifference d = compareImages(preview, final, 1e-5);
  int64_t identical = 0;
  for (size_t i = 0; i < final.pixels.size(); ++i) identical += preview.pixels[i] == final.pixels[i];
  EXPECT_LE(d.fractionOver, 0.002) << what;
  EXPECT_LT(d.maxAbs, 0.02) << what;
  ::testing::Test::RecordProperty(
      what, std::to_string(identical) + " of " + std::to_string(final.pixels.size()) + " bit-identical");
}

TEST(CachePreview, FinishedRowsEqualTheFinalComposite) {
  const BlobScene s = blobSetup();
  TransferFunction withGradient = blobTf(true);
  withGradient.gradientOpacity = {{0, 0.2f}, {60, 1.0f}};
  const std::vector<std::pair<std::string, std::vector<Seed>>> seedSets = {
      {"no seed", {}},
      {"a seed", {centreSeed(CutSide::None)}},
      {"a cut-away seed facing the viewer", {centreSeed(CutSide::KeepBehind)}}};
  for (const RenderMode mode : {RenderMode::Composite, RenderMode::Mip, RenderMode::SideBySide})
    for (const TransferFunction& tf : {blobTf(false), withGradient})
      for (const auto& [name, seeds] : seedSets) {
        const MapSettings maps{tf, seeds, {}};
        CachePreview preview;
        preview.setMaps(s.shading, maps, mode);
        CacheBuildOptions options;
        options.threads = 2;
        preview.attachTo(options);
        auto cache = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {tf.usesGradient()}, options);
        ASSERT_TRUE(cache.ok());
        const std::string what =
            name + ", " + renderModeName(mode) + (tf.usesGradient() ? ", gradient opacity" : ", opaque TF");
        int rows = 0;
        const Image snap = preview.snapshot(&rows);
        EXPECT_EQ(rows, s.view.height()) << what;
        EXPECT_EQ(preview.rowsDone(), s.view.height()) << what;
        expectSameRows(snap, finalImage(*cache, s.shading, maps, mode), what);
        Compositor::enableSimd(true);  // the SIMD loop where it applies (no matte)
        expectSameRows(snap, finalImage(*cache, s.shading, maps, mode), what + ", SIMD compositor");
        Compositor::enableSimd(false);
      }
}

// A scene's preview: its session's maps and mode; a grown seedling's matte is what it leaves out.
TEST(CachePreview, SceneRebuildsFeedIt) {
  Result<LoadedSession> ls =
      openSessionOrVolume("phantom", {"/dataset/phantom/size=48", "/camera/width=40", "/camera/height=36"});
  ASSERT_TRUE(ls.ok());
  Seed cut;
  cut.positionVoxel = glm::vec3(24);
  cut.radiusMm = 10;
  cut.cut = CutSide::KeepBehind;
  ls->session.seeds = {cut};
  ls->session.renderMode = RenderMode::SideBySide;
  ls->session.seedlings[0].growth.seedVoxel =
      glm::ivec3(glm::round(makeVesselPhantom(ls->session.dataset.phantom).rootVoxel));
  ls->session.seedlings[0].growth.weights = PriorityWeights{1, 0, 0, 0};  // no vesselness: fast
  Result<std::unique_ptr<Scene>> made = Scene::create(*ls);
  ASSERT_TRUE(made.ok());
  Scene& scene = **made;
  CachePreview first;
  ASSERT_TRUE(scene.update(nullptr, true, &first).ok());
  expectSameRows(first.snapshot(), scene.image(), "phantom, cut-away seed, side by side");

  ASSERT_TRUE(scene.grow(0, 400).ok());
  ASSERT_TRUE(scene.update().ok());
  Session next = scene.session();
  next.camera.azimuthDeg += 30;  // a rebuild; the seedling is replayed after it
  ASSERT_EQ(scene.edit(next), SceneWork::Rebuild);
  CachePreview second;
  ASSERT_TRUE(scene.update(nullptr, true, &second).ok());
  const Image withSeedling = scene.image();
  const Image preview = second.snapshot();
  const Image withoutSeedling =
      finalImage(*scene.cache(), scene.session().shading, seedMaps(scene.session()), RenderMode::SideBySide);
  expectSameRows(preview, withoutSeedling, "phantom after a rebuild, the seedling's matte left out");
  EXPECT_GT(compareImages(preview, withSeedling).maxAbs, 0.05) << "the seedling's matte shows in the final image";
}

TEST(CachePreview, RowsArriveCoarseToFine) {
  for (int h : {1, 7, 16, 17, 56, 100}) {
    const std::vector<int> order = coarseToFineRows(h);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    std::vector<int> all(static_cast<size_t>(h));
    std::iota(all.begin(), all.end(), 0);
    EXPECT_EQ(sorted, all) << "every row once, h " << h;
    // Every 16th row first, top to bottom, then the others top to bottom.
    const size_t coarse = size_t((h + 15) / 16);
    for (size_t i = 0; i < order.size(); ++i) {
      EXPECT_EQ(order[i] % 16 == 0, i < coarse) << "h " << h << ", position " << i;
      if (i > 0 && i != coarse) {
        EXPECT_GT(order[i], order[i - 1]) << "h " << h << ", position " << i;
      }
    }
  }
  // One thread: the build hands rows out exactly in that order.
  const BlobScene s = blobSetup();
  CachePreview preview;
  preview.setMaps(s.shading, MapSettings{blobTf(false), {}, {}}, RenderMode::Composite);
  CacheBuildOptions options;
  options.threads = 1;
  preview.attachTo(options);
  std::vector<int> seen;
  std::vector<int> doneBefore;  // rowsDone() as each row arrives
  auto row = options.rowDone;
  options.rowDone = [&](const CacheRow& r) {
    doneBefore.push_back(preview.rowsDone());
    seen.push_back(r.y);
    row(r);
  };
  ASSERT_TRUE(SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {}, options).ok());
  EXPECT_EQ(seen, coarseToFineRows(s.view.height()));
  EXPECT_EQ(preview.coarsePassRows(), (s.view.height() + 15) / 16);
  for (size_t i = 0; i < doneBefore.size(); ++i) EXPECT_EQ(doneBefore[i], int(i));
}

// A build stopped after k rows (cancel, one thread): exactly the first k rows of the order are
// finished, and each other row of the snapshot is its nearest finished row (above on a tie).
TEST(CachePreview, UnfinishedRowsCopyTheNearestFinishedRow) {
  const BlobScene s = blobSetup();
  const MapSettings maps{blobTf(false), {}, {}};
  auto full = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {});
  ASSERT_TRUE(full.ok());
  const Image final = finalImage(*full, s.shading, maps, RenderMode::Composite);
  const int h = s.view.height(), w = s.view.width();
  const std::vector<int> order = coarseToFineRows(h);
  for (int k : {1, 2, 4, 9}) {
    CachePreview preview;
    preview.setMaps(s.shading, maps, RenderMode::Composite);
    EXPECT_EQ(preview.snapshot().pixels.size(), 0u) << "empty before the build";
    Progress progress;
    CacheBuildOptions options;
    options.threads = 1;
    options.progress = &progress;
    preview.attachTo(options);
    auto row = options.rowDone;
    int n = 0;
    options.rowDone = [&](const CacheRow& r) {
      row(r);
      if (++n == k) progress.cancel = true;
    };
    EXPECT_FALSE(SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {}, options).ok());
    const std::vector<bool> finished = preview.finishedRows();
    ASSERT_EQ(int(finished.size()), h);
    for (int y = 0; y < h; ++y)
      EXPECT_EQ(finished[size_t(y)], std::find(order.begin(), order.begin() + k, y) != order.begin() + k)
          << "row " << y << " after " << k;
    int included = 0;
    const Image snap = preview.snapshot(&included);
    EXPECT_EQ(included, k);
    ASSERT_EQ(snap.height, h);
    for (int y = 0; y < h; ++y) {
      int nearest = -1;
      for (int d = 0; nearest < 0 && d < h; ++d) {
        if (y - d >= 0 && finished[size_t(y - d)])
          nearest = y - d;
        else if (y + d < h && finished[size_t(y + d)])
          nearest = y + d;
      }
      for (int x = 0; x < w; ++x) {
        ASSERT_EQ(snap.at(x, y), final.at(x, nearest)) << x << "," << y << " after " << k;
      }
    }
    EXPECT_GT(compareImages(snap, final).maxAbs, 0.0) << "a partial preview is not the final image, k " << k;
  }
}

CacheBuildOptions threadsOnly(int threads) {
  CacheBuildOptions o;
  o.threads = threads;
  return o;
}

void expectSameCache(const SampleCache& a, const SampleCache& b, const std::string& what) {
  const CacheStats sa = a.stats(), sb = b.stats();
  ASSERT_EQ(sa.samplesKept, sb.samplesKept) << what;
  ASSERT_EQ(sa.runs, sb.runs) << what;
  EXPECT_EQ(sa.samplesTotal, sb.samplesTotal) << what;
  const size_t n = size_t(sa.samplesKept);
  EXPECT_EQ(0, std::memcmp(a.values(), b.values(), n)) << what;
  EXPECT_EQ(0, std::memcmp(a.normals(), b.normals(), n * sizeof(uint16_t))) << what;
  EXPECT_EQ(a.channels(), b.channels()) << what;
  if (a.channels().gradientMagnitude) {
    EXPECT_EQ(0, std::memcmp(a.gradients(), b.gradients(), n)) << what;
  }
  EXPECT_EQ(0, std::memcmp(a.runs().data(), b.runs().data(), a.runs().size() * sizeof(CacheRun))) << what;
  for (int64_t r = 0; r < a.rayCount(); ++r) {
    const SampleCache::RaySpan x = a.ray(r), y = b.ray(r);
    ASSERT_TRUE(x.firstSample == y.firstSample && x.endSample == y.endSample && x.firstRun == y.firstRun &&
                x.runCount == y.runCount && x.tNear == y.tNear)
        << what << ", ray " << r;
  }
}

TEST(CachePreview, TheCacheIsTheSameWithOrWithoutIt) {
  const BlobScene s = blobSetup();
  for (bool gradient : {false, true}) {
    auto plain = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {gradient}, threadsOnly(1));
    ASSERT_TRUE(plain.ok());
    for (int threads : {1, 3}) {
      CachePreview preview;
      preview.setMaps(s.shading, MapSettings{blobTf(true), {centreSeed(CutSide::KeepBehind)}, {}},
                      RenderMode::SideBySide);
      CacheBuildOptions options = threadsOnly(threads);
      preview.attachTo(options);
      auto watched = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {gradient}, options);
      ASSERT_TRUE(watched.ok());
      expectSameCache(*plain, *watched, std::to_string(threads) + " threads" + (gradient ? ", gradient channel" : ""));
    }
    auto three = SampleCache::build(s.sampler, s.view, s.sampling, s.shading, {gradient}, threadsOnly(3));
    ASSERT_TRUE(three.ok());
    expectSameCache(*plain, *three, "no preview, 3 threads");
  }
}

}  // namespace
}  // namespace seed
