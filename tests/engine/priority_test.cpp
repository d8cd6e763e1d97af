// SPDX-License-Identifier: MIT
#include "engine/grow/priority.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "tests/engine/test_scenes.h"

#include "engine/base/parallel.h"
#include "engine/io/phantom.h"

namespace seed {
namespace {

using testing::floatVolume;

TEST(Priority, MaterialMembershipHasSoftEdges) {
  TargetMaterial m;
  m.lo = 100;
  m.hi = 200;
  m.softness = 0;
  EXPECT_EQ(materialMembership(m, 100), 1.0f);
  EXPECT_EQ(materialMembership(m, 200), 1.0f);
  EXPECT_EQ(materialMembership(m, 99.9f), 0.0f);
  EXPECT_EQ(materialMembership(m, NAN), 0.0f);
  m.softness = 20;
  EXPECT_NEAR(materialMembership(m, 90), 0.5f, 1e-6f);
  EXPECT_NEAR(materialMembership(m, 215), 0.25f, 1e-6f);
  EXPECT_EQ(materialMembership(m, 79), 0.0f);
  EXPECT_EQ(materialMembership(m, 150), 1.0f);
  EXPECT_EQ(materialMembership(m, NAN), 0.0f);
  m.source = MaterialSource::OpacityMap;
  m.opacityMap.opacity = {{0, 0}, {100, 0.8f}};
  EXPECT_NEAR(materialMembership(m, 50), 0.4f, 1e-6f);
}

// The mix is sum(w * term) / sum(w); every term in [0, 1]; position in mm (anisotropic).
TEST(Priority, MixIsNormalizedWeightedSum) {
  const glm::ivec3 d{8, 6, 5};
  std::vector<float> v(size_t(d.x) * d.y * d.z);
  for (size_t i = 0; i < v.size(); ++i) v[i] = float(i % 7) * 10.0f;  // values 0..60
  Sampler s(floatVolume(d, v, {1.0, 2.0, 3.0}), 1);
  TargetMaterial m;
  m.lo = 20;
  m.hi = 40;
  m.softness = 10;
  PriorityWeights w{2, 1, 1, 0};
  const glm::ivec3 seedVoxel{1, 1, 1};
  PriorityFunction f(s, nullptr, w, m, seedVoxel, 10.0f);
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const int64_t idx = (int64_t(k) * d.y + j) * d.x + i;
        const float value = s.voxelValue(i, j, k);
        const float c = materialMembership(m, value);
        const float g = glm::length(s.voxelGradient(i, j, k)) / s.maxGradientMagnitude();
        const glm::vec3 dm = glm::vec3(i - 1, (j - 1) * 2.0f, (k - 1) * 3.0f);
        const float p = std::max(0.0f, 1.0f - glm::length(dm) / 10.0f);
        const float expect = (2 * c + g + p) / 4;
        ASSERT_NEAR(f(idx, {i, j, k}, value), expect, 1e-5f) << i << " " << j << " " << k;
        ASSERT_GE(f.gradient({i, j, k}), 0.0f);
        ASSERT_LE(f.gradient({i, j, k}), 1.0f + 1e-6f);
      }
  EXPECT_EQ(f.position(seedVoxel), 1.0f);
}

// A synthetic scene: a bright straight tube (radius 2, along x), a bright plate (3 thick) and a
// bright ball (radius 5), each far (> 3 sigma_max) from the others, on a dark background.
struct ShapesScene {
  glm::ivec3 dims{64, 64, 64};
  std::shared_ptr<const Volume> volume;
};
ShapesScene shapesScene() {
  ShapesScene s;
  const glm::ivec3 d = s.dims;
  std::vector<float> v(size_t(d.x) * d.y * d.z);
  auto cover = [](float depth) { return std::clamp(depth + 0.5f, 0.0f, 1.0f); };  // partial volume
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const float tube = cover(2.0f - std::hypot(float(j - 14), float(k - 14)));
        const float plate = j >= 34 && j <= 62 ? cover(1.5f - std::abs(float(k) - 48.0f)) : 0.0f;
        const glm::vec3 b = glm::vec3(i, j, k) - glm::vec3(32, 14, 46);
        const float ball = cover(5.0f - glm::length(b));
        v[(size_t(k) * d.y + j) * d.x + i] = 100.0f + 900.0f * std::max({tube, plate, ball});
      }
  s.volume = floatVolume(d, v);
  return s;
}

TEST(Priority, VesselnessHighOnTubeLowOnPlateBlobAndBackground) {
  const ShapesScene scene = shapesScene();
  Sampler s(scene.volume, 0);
  const PriorityField f = computeVesselness(s);
  ASSERT_EQ(f.dims, scene.dims);
  auto at = [&](int i, int j, int k) { return f.values[(size_t(k) * 64 + j) * 64 + i]; };
  double axis = 0, minAxis = 1;
  for (int i = 12; i <= 52; ++i) {
    axis += at(i, 14, 14);
    minAxis = std::min<double>(minAxis, at(i, 14, 14));
  }
  axis /= 41;
  double plate = 0, maxPlate = 0;
  for (int i = 12; i <= 52; ++i)
    for (int j = 40; j <= 56; ++j) {
      plate += at(i, j, 48);
      maxPlate = std::max<double>(maxPlate, at(i, j, 48));
    }
  plate /= 41.0 * 17.0;
  const double ball = at(32, 14, 46);
  double background = 0;
  for (int k = 28; k <= 36; ++k)
    for (int j = 26; j <= 30; ++j)
      for (int i = 10; i <= 54; ++i) background = std::max<double>(background, at(i, j, k));
  std::printf(
      "vesselness: tube axis mean %.3f min %.3f, plate mean %.3f max %.3f, ball centre "
      "%.3f, background max %.3f\n",
      axis, minAxis, plate, maxPlate, ball, background);
  for (float x : f.values) ASSERT_TRUE(x >= 0.0f && x <= 1.0f);
  EXPECT_GT(minAxis, 0.6);   // a tube is a tube all along its axis
  EXPECT_LT(maxPlate, 0.1);  // Ra suppresses plates
  // Rb suppresses blobs: at a ball's centre Rb = 1, Ra = 1, so V <= exp(-1 / (2 beta^2)) =
  // exp(-2) = 0.135 of the tube (with beta 0.5), whatever the scale.
  EXPECT_LT(ball, 0.14);
  EXPECT_LT(background, 0.01);  // flat background: no structure
}

TEST(Priority, VesselnessOnPhantomInsideMaskFarAboveOutside) {
  VesselPhantomParams p;
  p.size = 64;
  VesselPhantom ph = makeVesselPhantom(p);
  Sampler s(std::make_shared<const Volume>(std::move(ph.volume)), 0);
  const PriorityField f = computeVesselness(s);
  double in = 0, out = 0;
  int64_t nin = 0, nout = 0;
  for (size_t v = 0; v < f.values.size(); ++v) {
    if (ph.mask[v]) {
      in += f.values[v];
      ++nin;
    } else {
      out += f.values[v];
      ++nout;
    }
  }
  in /= double(nin);
  out /= double(nout);
  std::printf("phantom 64: mean vesselness inside mask %.4f, outside %.4f (ratio %.1f)\n", in, out, in / out);
  EXPECT_GT(in, 10.0 * out);
  EXPECT_GT(in, 0.15);
}

TEST(Priority, VesselnessIsBitIdenticalForAnyThreadCount) {
  VesselPhantomParams p;
  p.size = 32;
  p.seed = 5;
  VesselPhantom ph = makeVesselPhantom(p);
  Sampler s(std::make_shared<const Volume>(std::move(ph.volume)), 1);
  VesselnessParams one, two;
  one.threads = 1;
  two.threads = 2;
  EXPECT_EQ(computeVesselness(s, one).values, computeVesselness(s, two).values);
}

TEST(Priority, VesselnessTiming128) {
  VesselPhantomParams p;
  p.size = 128;
  VesselPhantom ph = makeVesselPhantom(p);
  Sampler s(std::make_shared<const Volume>(std::move(ph.volume)), 0);
  std::vector<double> ms, cpuMs;
  for (int r = 0; r < 3; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::clock_t c0 = std::clock();
    const PriorityField f = computeVesselness(s);
    cpuMs.push_back(1000.0 * double(std::clock() - c0) / CLOCKS_PER_SEC);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    ASSERT_EQ(f.values.size(), size_t(128) * 128 * 128);
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpuMs.begin(), cpuMs.end());
  std::printf(
      "vesselness 128^3, sigmas {1,2,3}, %d threads: median wall %.0f ms, CPU %.0f ms "
      "(all threads)\n",
      defaultThreadCount(), ms[1], cpuMs[1]);
}

}  // namespace
}  // namespace seed
