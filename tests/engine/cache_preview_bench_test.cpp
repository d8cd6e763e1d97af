// SPDX-License-Identifier: MIT
// Reports (no timing asserts): ch2's cache build at its session's 512x512 with and without the
// progressive preview, medians of 5 interleaved in the same run, and when the preview is first
// whole (every 16th row done). Checks on the real data that the preview equals the final image
// and that the cache is unchanged by it.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/base/parallel.h"
#include "engine/io/volume_io.h"
#include "engine/render/cache_preview.h"
#include "engine/render/compositor.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"

namespace seed {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

TEST(CachePreviewBench, Ch2BuildWithAndWithoutThePreview) {
  const std::filesystem::path file = resolveAlias("ch2");
  if (file.empty() || !std::filesystem::exists(file)) GTEST_SKIP() << "ch2 not installed";
  Result<LoadedSession> ls = openSessionOrVolume(std::string(SEEDLINGS_SOURCE_DIR) + "/assets/sessions/ch2.json");
  ASSERT_TRUE(ls.ok()) << ls.error().message();
  Result<std::unique_ptr<Scene>> made = Scene::create(*ls, SceneOptions{.growable = false});
  ASSERT_TRUE(made.ok());
  const Scene& scene = **made;
  const Session& s = ls->session;
  const ViewGeometry view(s.camera, ls->volume->geometry());
  const CacheChannels channels = sceneChannels(s, false);
  const int threads = s.threads;
  std::vector<double> off, orderOnly, on, firstWhole;
  std::optional<SampleCache> plain;
  for (int rep = 0; rep < 5; ++rep) {
    CacheBuildOptions o;
    o.threads = threads;
    auto t0 = Clock::now();
    Result<SampleCache> a = SampleCache::build(scene.sampler(), view, s.sampling, s.shading, channels, o);
    off.push_back(msSince(t0));
    ASSERT_TRUE(a.ok());
    if (!plain) plain.emplace(std::move(*a));

    CacheBuildOptions q;  // the coarse-to-fine row order with an empty hook: the order's own cost
    q.threads = threads;
    q.rowDone = [](const CacheRow&) {};
    t0 = Clock::now();
    ASSERT_TRUE(SampleCache::build(scene.sampler(), view, s.sampling, s.shading, channels, q).ok());
    orderOnly.push_back(msSince(t0));

    CachePreview preview;
    preview.setMaps(s.shading, seedMaps(s), s.renderMode);
    CacheBuildOptions p;
    p.threads = threads;
    preview.attachTo(p);
    std::atomic<double> wholeMs{0};
    auto row = p.rowDone;
    t0 = Clock::now();
    p.rowDone = [&, t0](const CacheRow& r) {
      row(r);
      if (preview.rowsDone() == preview.coarsePassRows()) wholeMs = msSince(t0);
    };
    Result<SampleCache> b = SampleCache::build(scene.sampler(), view, s.sampling, s.shading, channels, p);
    on.push_back(msSince(t0));
    firstWhole.push_back(wholeMs);
    ASSERT_TRUE(b.ok());
    if (rep == 0) {
      ASSERT_EQ(b->stats().samplesKept, plain->stats().samplesKept);
      EXPECT_EQ(0, std::memcmp(b->values(), plain->values(), size_t(plain->stats().samplesKept)));
      EXPECT_EQ(0, std::memcmp(b->normals(), plain->normals(), size_t(plain->stats().samplesKept) * 2));
      Image final;
      Compositor(*b, s.shading, seedMaps(s)).compositeAll(final, threads);
      EXPECT_EQ(compareImages(preview.snapshot(), final).maxAbs, 0.0) << "ch2's preview is its final image";
    }
  }
  const double a = median(off), b = median(on), c = median(orderOnly);
  std::printf(
      "ch2 %dx%d cache build, %d threads, medians of 5 (interleaved): without preview %.1f ms, coarse-to-fine "
      "order alone %.1f ms (x%.3f), with preview %.1f ms (x%.3f, %+.1f%%); preview whole (every 16th row) after "
      "%.1f ms\n",
      view.width(), view.height(), threads > 0 ? threads : defaultThreadCount(), a, c, c / a, b, b / a,
      100.0 * (b / a - 1.0), median(firstWhole));
}

}  // namespace
}  // namespace seed
