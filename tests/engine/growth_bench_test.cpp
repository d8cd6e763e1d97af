// SPDX-License-Identifier: MIT
// Reports (no timing asserts): plain growth on ch2 white matter against a test BFS flood fill.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <deque>
#include <filesystem>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/flood_fill.h"

#include "engine/grow/growth.h"
#include "engine/io/volume_io.h"

namespace seed {
namespace {

GrowthSettings rangeSettings(glm::ivec3 seedVoxel, float lo, float hi) {
  GrowthSettings gs;
  gs.seedVoxel = seedVoxel;
  gs.material.lo = lo;
  gs.material.hi = hi;
  gs.eligibility = 0.5f;
  return gs;
}

Growth mustCreate(const Sampler& s, const PriorityField* vessel, const GrowthSettings& gs) {
  Result<Growth> g = Growth::create(s, vessel, gs);
  SEED_CHECK(g.ok());
  return std::move(g).value();
}

TEST(GrowthBench, Ch2WhiteMatterFlood) {
  const std::filesystem::path file = resolveAlias("ch2");
  if (file.empty() || !std::filesystem::exists(file)) GTEST_SKIP() << "ch2 not installed";
  Result<Volume> r = readVolume(file);
  ASSERT_TRUE(r.ok()) << r.error().message();
  auto vol = std::make_shared<const Volume>(std::move(r).value());
  const Histogram& h = vol->histogram();
  std::printf("ch2 %dx%dx%d, values [%.0f, %.0f]; histogram mode above 10%% of the range: ", vol->dims().x,
              vol->dims().y, vol->dims().z, h.minValue, h.maxValue);
  size_t mode = 26;
  for (size_t b = 26; b < h.counts.size(); ++b)
    if (h.counts[b] > h.counts[mode]) mode = b;
  std::printf("bin %zu (value %.0f)\n", mode, h.minValue + (mode + 0.5) * (h.maxValue - h.minValue) / h.counts.size());
  Sampler s(vol, 0);
  const float lo = 100, hi = 200;
  auto in = [&](int i, int j, int k) {
    const double v = vol->at(i, j, k);
    return v >= lo && v <= hi;
  };
  // Seed: the voxel nearest the centre whose 3x3x3 neighbourhood is all white matter.
  const glm::ivec3 d = vol->dims(), c = d / 2;
  glm::ivec3 seedVoxel(-1);
  for (int rad = 0; rad < 40 && seedVoxel.x < 0; ++rad)
    for (int k = c.z - rad; k <= c.z + rad && seedVoxel.x < 0; ++k)
      for (int j = c.y - rad; j <= c.y + rad && seedVoxel.x < 0; ++j)
        for (int i = c.x - rad; i <= c.x + rad && seedVoxel.x < 0; ++i) {
          bool all = true;
          for (int q = 0; q < 27; ++q) all = all && in(i + q % 3 - 1, j + q / 3 % 3 - 1, k + q / 9 - 1);
          if (all) seedVoxel = {i, j, k};
        }
  ASSERT_GE(seedVoxel.x, 0);
  std::vector<double> growMs, bfsMs;
  int64_t grown = 0;
  for (int rep = 0; rep < 3; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    Growth g = mustCreate(s, nullptr, rangeSettings(seedVoxel, lo, hi));
    g.advance(int64_t(1) << 40);
    growMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    grown = g.size();
    t0 = std::chrono::steady_clock::now();
    const auto m = testing::floodFill(
        d, seedVoxel,
        [&](int64_t i) {
          const double v = vol->at(i);
          return v >= lo && v <= hi;
        },
        false);
    bfsMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_EQ(std::count(m.begin(), m.end(), 1), grown);
  }
  std::sort(growMs.begin(), growMs.end());
  std::sort(bfsMs.begin(), bfsMs.end());
  std::printf(
      "ch2 white matter [100, 200] from (%d,%d,%d): %lld voxels; growth median %.1f ms "
      "(%.1f ns/voxel, incl. setup), test BFS %.1f ms, ratio %.2f\n",
      seedVoxel.x, seedVoxel.y, seedVoxel.z, (long long)grown, growMs[1], growMs[1] * 1e6 / double(grown), bfsMs[1],
      growMs[1] / bfsMs[1]);
  const auto t0 = std::chrono::steady_clock::now();
  const std::clock_t c0 = std::clock();
  const PriorityField v = computeVesselness(s);
  std::printf("ch2 vesselness: wall %.0f ms, CPU %.0f ms\n",
              std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count(),
              1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC);
}

}  // namespace
}  // namespace seed
