// SPDX-License-Identifier: MIT
// Cache + compositor against the reference caster on the real scenes: the vessel phantom and
// ch2 (mricron-data). Both renderers see the same rays and sample positions; they differ by
// 8-bit quantization of value, diffuse and specular only.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/render/compositor.h"
#include "engine/render/reference_renderer.h"
#include "engine/scene/dataset.h"
#include "engine/scene/session.h"

namespace seed {
namespace {

struct Case {
  const char* session;
  double minPsnr;  // dB over rgb
  double maxAbs;   // worst pixel, [0,1] units
};

// Tolerances: measured at 160x160, PSNR 67-94 dB and max error 0.0004-0.009 (about 2/255 at
// worst, on steep opaque ramps); the bounds leave >2x margin. A TF change needs no new cache.
void checkScene(const Case& c) {
  const std::filesystem::path file = std::filesystem::path(SEEDLINGS_SOURCE_DIR) / "assets/sessions" / c.session;
  auto loaded = openSessionOrVolume(file.string(), {"/camera/width=160", "/camera/height=160"});
  if (!loaded.ok() && loaded.error().reason.find("mricron-data") != std::string::npos)
    GTEST_SKIP() << loaded.error().message();
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const Session& s = loaded->session;
  Sampler sampler(loaded->volume);
  const ViewGeometry view(s.camera, loaded->volume->geometry());
  CacheChannels ch;
  for (const auto& [name, tf] : s.transferFunctions) ch.gradientMagnitude |= tf.usesGradient();
  auto cache = SampleCache::build(sampler, view, s.sampling, s.shading, ch);
  ASSERT_TRUE(cache.ok()) << cache.error().message();
  Seed seed;
  seed.positionVoxel = glm::vec3(loaded->volume->dims()) * 0.5f;
  seed.radiusMm = 25;
  seed.mn = 0.15f;
  Seed cut = seed;
  cut.cut = CutSide::KeepBehind;
  for (const auto& [name, tf] : s.transferFunctions) {
    for (const std::vector<Seed>& seeds : {std::vector<Seed>{}, std::vector<Seed>{seed}, std::vector<Seed>{cut}}) {
      ASSERT_TRUE(cache->compatibleWith(s.sampling, s.shading, tf));
      const MapSettings maps{tf, seeds, {}};
      Image img;
      Compositor(*cache, s.shading, maps).compositeAll(img);
      const Image ref = renderReference(sampler, view, s.sampling, s.shading, maps);
      const ImageDifference d = compareImages(img, ref);
      std::printf("%s %-12s seeds %zu: psnr %.1f dB, max %.4f\n", c.session, name.c_str(), seeds.size(), d.psnrDb,
                  d.maxAbs);
      EXPECT_TRUE(d.finite);
      EXPECT_GT(d.psnrDb, c.minPsnr) << c.session << " " << name << " seeds " << seeds.size();
      EXPECT_LT(d.maxAbs, c.maxAbs) << c.session << " " << name << " seeds " << seeds.size();
    }
  }
}

TEST(DatasetRender, PhantomCacheMatchesReference) { checkScene({"phantom.json", 60, 0.02}); }
TEST(DatasetRender, Ch2CacheMatchesReference) { checkScene({"ch2.json", 60, 0.02}); }
TEST(DatasetRender, BrainsmallCacheMatchesReference) { checkScene({"brainsmall.json", 60, 0.02}); }

}  // namespace
}  // namespace seed
