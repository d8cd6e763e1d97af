// SPDX-License-Identifier: MIT
// The on-demand sampler against the formulation it replaced: a float copy of the volume (NaN/Inf
// as the finite minimum) and a float3 central-difference gradient per voxel, both interpolated
// trilinearly. Written out here as the brute-force reference; every result must match bit for bit.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"

namespace seed {
namespace {

struct Reference {
  glm::ivec3 dims;
  std::vector<float> values;
  std::vector<glm::vec3> gradients;
  float maxGradient = 0;

  explicit Reference(const Volume& v) : dims(v.dims()), values(v.toFloats()), gradients(values.size()) {
    const glm::vec3 sp(v.spacingMm());
    for (int k = 0; k < dims.z; ++k)
      for (int j = 0; j < dims.y; ++j)
        for (int i = 0; i < dims.x; ++i) {
          const int at[3] = {i, j, k};
          glm::vec3 g;
          for (int a = 0; a < 3; ++a) {
            const int n = dims[a];
            if (n == 1) {
              g[a] = 0.0f;
              continue;
            }
            int lo[3] = {i, j, k}, hi[3] = {i, j, k};
            lo[a] = at[a] > 0 ? at[a] - 1 : at[a];
            hi[a] = at[a] < n - 1 ? at[a] + 1 : at[a];
            g[a] = (values[index(hi[0], hi[1], hi[2])] - values[index(lo[0], lo[1], lo[2])]) /
                   (float(hi[a] - lo[a]) * sp[a]);
          }
          gradients[index(i, j, k)] = g;
          maxGradient = std::max(maxGradient, glm::length(g));
        }
  }
  int64_t index(int i, int j, int k) const { return (int64_t(k) * dims.y + j) * dims.x + i; }

  template <typename T>
  T trilinear(const std::vector<T>& f, glm::vec3 p) const {
    int idx[3], step[3];
    float frac[3];
    for (int a = 0; a < 3; ++a) {
      const float hi = float(dims[a] - 1);
      float x = p[a];
      x = x > 0.0f ? (x < hi ? x : hi) : 0.0f;
      int i = int(x);
      if (i >= dims[a] - 1) i = std::max(0, dims[a] - 2);
      idx[a] = i;
      frac[a] = dims[a] > 1 ? x - float(i) : 0.0f;
      step[a] = dims[a] > 1 ? 1 : 0;
    }
    auto at = [&](int a, int b, int c) {
      return f[index(idx[0] + a * step[0], idx[1] + b * step[1], idx[2] + c * step[2])];
    };
    const T c00 = at(0, 0, 0) + (at(1, 0, 0) - at(0, 0, 0)) * frac[0];
    const T c10 = at(0, 1, 0) + (at(1, 1, 0) - at(0, 1, 0)) * frac[0];
    const T c01 = at(0, 0, 1) + (at(1, 0, 1) - at(0, 0, 1)) * frac[0];
    const T c11 = at(0, 1, 1) + (at(1, 1, 1) - at(0, 1, 1)) * frac[0];
    const T c0 = c00 + (c10 - c00) * frac[1];
    const T c1 = c01 + (c11 - c01) * frac[1];
    return c0 + (c1 - c0) * frac[2];
  }
};

bool sameBits(float a, float b) { return std::memcmp(&a, &b, sizeof a) == 0; }

template <typename T>
std::shared_ptr<const Volume> randomVolume(glm::ivec3 dims, glm::dvec3 spacing, ScalarType type, uint32_t seed,
                                           double lo, double hi) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<uint8_t> bytes(size_t(g.voxelCount()) * sizeof(T));
  for (int64_t i = 0; i < g.voxelCount(); ++i) {
    const T v = T(u(rng));
    std::memcpy(bytes.data() + i * int64_t(sizeof(T)), &v, sizeof v);
  }
  return std::make_shared<const Volume>(Volume(g, type, std::move(bytes), "random"));
}

// Every voxel's value and gradient, and random positions inside, on the border and outside the
// grid (and NaN coordinates): bit for bit.
void expectMatchesReference(const std::shared_ptr<const Volume>& vol, uint32_t seed) {
  const Reference ref(*vol);
  const Sampler s(vol, 2);
  const glm::ivec3 d = vol->dims();
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        ASSERT_TRUE(sameBits(s.voxelValue(i, j, k), ref.values[ref.index(i, j, k)])) << i << " " << j << " " << k;
        const glm::vec3 g = s.voxelGradient(i, j, k), rg = ref.gradients[ref.index(i, j, k)];
        for (int a = 0; a < 3; ++a) ASSERT_TRUE(sameBits(g[a], rg[a])) << i << " " << j << " " << k << " axis " << a;
      }
  EXPECT_TRUE(sameBits(s.maxGradientMagnitude(), ref.maxGradient));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-1.5f, 1.0f);
  int checked = 0;
  for (int n = 0; n < 4000; ++n) {
    glm::vec3 p(u(rng), u(rng), u(rng));
    p = (p + 0.5f) * glm::vec3(d);      // [-1, 1.5] x dims: a margin outside on both sides
    if (n % 5 == 0) p = glm::floor(p);  // on voxel centres and cell faces exactly
    if (n == 7) p.x = NAN;
    float v;
    glm::vec3 g;
    s.sample(p, v, g);
    ASSERT_TRUE(sameBits(v, ref.trilinear(ref.values, p))) << p.x << " " << p.y << " " << p.z;
    ASSERT_TRUE(sameBits(s.value(p), v));
    const glm::vec3 rg = ref.trilinear(ref.gradients, p);
    for (int a = 0; a < 3; ++a) ASSERT_TRUE(sameBits(g[a], rg[a])) << p.x << " " << p.y << " " << p.z << " axis " << a;
    ++checked;
  }
  EXPECT_EQ(checked, 4000);
}

TEST(SamplerReference, EveryTypeMatchesTheFloatCopyAndGradientFieldBitForBit) {
  expectMatchesReference(randomVolume<uint8_t>({9, 8, 7}, {1, 1, 1}, ScalarType::U8, 1, 0, 255), 11);
  expectMatchesReference(randomVolume<int16_t>({6, 9, 5}, {0.9, 1.1, 2.5}, ScalarType::I16, 2, -3000, 3000), 12);
  expectMatchesReference(randomVolume<uint16_t>({7, 6, 8}, {0.5, 0.5, 0.25}, ScalarType::U16, 3, 0, 65535), 13);
  expectMatchesReference(randomVolume<float>({8, 7, 6}, {0.3, 3.0, 1.7}, ScalarType::F32, 4, -1e3, 1e3), 14);
}

TEST(SamplerReference, OneVoxelThickAxesAndTinyGrids) {
  for (glm::ivec3 d : {glm::ivec3(1, 1, 1), glm::ivec3(1, 7, 6), glm::ivec3(5, 1, 4), glm::ivec3(4, 6, 1),
                       glm::ivec3(2, 2, 2), glm::ivec3(3, 1, 3), glm::ivec3(1, 1, 9)})
    expectMatchesReference(randomVolume<uint8_t>(d, {1.0, 0.7, 3.0}, ScalarType::U8, uint32_t(d.x * 100 + d.y), 0, 255),
                           uint32_t(d.z));
}

TEST(SamplerReference, NonFiniteFloatVoxelsReadAsTheMinimum) {
  VolumeGeometry g;
  g.dims = {6, 5, 4};
  g.spacingMm = {1.0, 2.0, 0.5};
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-10, 10);
  std::vector<float> v(size_t(g.voxelCount()));
  for (float& x : v) x = u(rng);
  v[3] = NAN;
  v[17] = std::numeric_limits<float>::infinity();
  v[40] = -std::numeric_limits<float>::infinity();
  v[59] = NAN;
  auto vol = std::make_shared<const Volume>(Volume::fromFloats(g, v, "holes"));
  ASSERT_EQ(vol->nonFiniteCount(), 4);
  expectMatchesReference(vol, 6);
  const Sampler s(vol);
  EXPECT_EQ(s.voxelValue(3, 0, 0), float(vol->minValue()));
}

TEST(SamplerReference, ConstantAndAllNonFiniteVolumes) {
  VolumeGeometry g;
  g.dims = {4, 3, 5};
  expectMatchesReference(std::make_shared<const Volume>(Volume::fromFloats(g, std::vector<float>(60, 42.0f), "flat")),
                         7);
  expectMatchesReference(std::make_shared<const Volume>(Volume::fromFloats(g, std::vector<float>(60, NAN), "empty")),
                         8);
  const Sampler s(std::make_shared<const Volume>(Volume::fromFloats(g, std::vector<float>(60, NAN), "empty")));
  EXPECT_EQ(s.maxGradientMagnitude(), 0.0f);
  EXPECT_EQ(s.value({1.5f, 1.5f, 1.5f}), 0.0f);
}

TEST(SamplerReference, HoldsNothingPerVoxel) {
  auto vol = randomVolume<uint16_t>({32, 32, 32}, {1, 1, 1}, ScalarType::U16, 9, 0, 4000);
  const Sampler s(vol);
  EXPECT_EQ(s.bytes(), 0u);
  EXPECT_EQ(s.volume().bytes().data(), vol->bytes().data());  // reads the volume itself
  const Sampler::BlockRanges& b = s.blockRanges();
  EXPECT_EQ(b.blocks, glm::ivec3(4, 4, 4));  // 31 cells a side, 8 per block
  EXPECT_EQ(s.bytes(), 64u * 8u);            // then the block table, 8 B each
}

// A volume of mostly empty space: a bright ball in a dark box, with a NaN and a sharp step.
std::shared_ptr<const Volume> ballVolume(glm::ivec3 d) {
  VolumeGeometry g;
  g.dims = d;
  g.spacingMm = {1.0, 0.8, 1.3};
  std::vector<float> v(size_t(g.voxelCount()));
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> noise(0, 5);
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) {
        const glm::vec3 p = (glm::vec3(i, j, k) + 0.5f) / glm::vec3(d) - 0.5f;
        v[size_t((int64_t(k) * d.y + j) * d.x + i)] = noise(rng) + (glm::length(p) < 0.3f ? 200.0f : 0.0f);
      }
  v[5] = NAN;
  return std::make_shared<const Volume>(Volume::fromFloats(g, v, "ball"));
}

TEST(SamplerReference, BlockRangesHoldEveryCornerOfTheirCells) {
  for (glm::ivec3 d : {glm::ivec3(37, 20, 9), glm::ivec3(1, 17, 8), glm::ivec3(9, 9, 1), glm::ivec3(2, 2, 2)}) {
    const Sampler s(ballVolume(d));
    const Sampler::BlockRanges& b = s.blockRanges();
    for (int k = 0; k < std::max(1, d.z - 1); ++k)
      for (int j = 0; j < std::max(1, d.y - 1); ++j)
        for (int i = 0; i < std::max(1, d.x - 1); ++i) {
          const int idx[3] = {i, j, k};
          const int64_t at = b.index(idx);
          ASSERT_LT(size_t(at), b.lo.size());
          for (int n = 0; n < 8; ++n) {
            const int c[3] = {std::min(d.x - 1, i + (n & 1)), std::min(d.y - 1, j + (n >> 1 & 1)),
                              std::min(d.z - 1, k + (n >> 2))};
            const float v = s.voxelValue(c[0], c[1], c[2]);
            ASSERT_GE(v, b.lo[size_t(at)]);
            ASSERT_LE(v, b.hi[size_t(at)]);
          }
        }
  }
}

TEST(SamplerReference, SkippedBlocksKeepExactlyTheSamplesAValueTestKeeps) {
  // The cache build skips cells of wholly transparent blocks unread; its kept samples per ray
  // must equal a brute-force classification of every sample by its value.
  const auto vol = ballVolume({40, 36, 30});
  const Sampler s(vol, 2);
  CameraPose pose;
  pose.width = 48;
  pose.height = 40;
  pose.azimuthDeg = 30;
  pose.elevationDeg = 20;
  const ViewGeometry view(pose, vol->geometry());
  Sampling sampling;
  sampling.stepVoxels = 0.7f;
  sampling.transparent = {true, -1.0f, 5.0f};  // the noise floor: only the ball is kept
  auto cache = SampleCache::build(s, view, sampling, Shading{}, {}, {});
  ASSERT_TRUE(cache.ok()) << cache.error().message();
  const float step = cache->stepMm();
  const glm::vec3 inv = 1.0f / s.spacingMm();
  int64_t kept = 0, total = 0;
  for (int y = 0; y < pose.height; ++y)
    for (int x = 0; x < pose.width; ++x) {
      const Ray r = view.ray(x, y);
      const int n = sampleCount(r, step);
      int64_t want = 0;
      for (int k = 0; k < n; ++k)
        want += !sampling.transparent.contains(s.value((r.originMm + r.dirMm * (r.tNear + (k + 0.5f) * step)) * inv));
      const SampleCache::RaySpan span = cache->ray(int64_t(y) * pose.width + x);
      ASSERT_EQ(int64_t(span.endSample - span.firstSample), want) << x << " " << y;
      kept += want;
      total += n;
    }
  EXPECT_GT(kept, 1000);
  EXPECT_LT(kept, total / 4);  // most of the box is skipped space
  EXPECT_EQ(cache->stats().samplesKept, kept);
}

}  // namespace
}  // namespace seed
