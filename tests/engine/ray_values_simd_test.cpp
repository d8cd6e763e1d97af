// SPDX-License-Identifier: MIT
// The cache build's SIMD classification (ray_values_simd.h) on every target this CPU runs: the
// values equal the scalar sampler's bit for bit, and so the whole cache (runs, values, normals,
// gradients) equals a build through the scalar kernel, for every voxel type, odd and
// one-voxel axes, anisotropic spacing, both projections and a camera inside the volume.
#include "engine/render/ray_values_simd.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"
#include "engine/render/simd_targets.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

// The blob volume converted to `type` (values scaled into the type's range; signed data centred
// on 0), so every reader path is exercised.
std::shared_ptr<const Volume> typedVolume(ScalarType type, glm::ivec3 dims, glm::dvec3 spacing) {
  const auto blobs = testing::blobVolume(dims, spacing);
  const size_t n = size_t(blobs->geometry().voxelCount());
  std::vector<uint8_t> bytes(n * scalarTypeBytes(type));
  const double lo = blobs->minValue(), span = std::max(blobs->maxValue() - lo, 1e-9);
  for (size_t i = 0; i < n; ++i) {
    const double v = 1000.0 * (blobs->at(int64_t(i)) - lo) / span;  // [0, 1000]
    switch (type) {
      case ScalarType::U8:
        bytes[i] = uint8_t(std::clamp(v * 0.25, 0.0, 255.0));
        break;
      case ScalarType::I16: {
        const int16_t x = int16_t(std::clamp(v * 60.0 - 30000.0, -32768.0, 32767.0));
        std::memcpy(&bytes[2 * i], &x, 2);
        break;
      }
      case ScalarType::U16: {
        const uint16_t x = uint16_t(std::clamp(v * 65.0, 0.0, 65535.0));
        std::memcpy(&bytes[2 * i], &x, 2);
        break;
      }
      case ScalarType::F32: {
        const float x = float(v * 1e-3 - 0.25);
        std::memcpy(&bytes[4 * i], &x, 4);
        break;
      }
    }
  }
  return std::make_shared<const Volume>(Volume(blobs->geometry(), type, std::move(bytes), "typed"));
}

bool sameCache(const SampleCache& a, const SampleCache& b) {
  const int64_t n = a.samplesKept();
  if (n != b.samplesKept() || a.runs().size() != b.runs().size()) return false;
  for (size_t i = 0; i < a.runs().size(); ++i)
    if (a.runs()[i].skip != b.runs()[i].skip || a.runs()[i].count != b.runs()[i].count) return false;
  for (int64_t r = 0; r < a.rayCount(); ++r) {
    const auto x = a.ray(r), y = b.ray(r);
    if (x.firstSample != y.firstSample || x.endSample != y.endSample || x.tNear != y.tNear) return false;
  }
  return std::memcmp(a.values(), b.values(), size_t(n)) == 0 &&
         std::memcmp(a.normals(), b.normals(), size_t(n) * 2) == 0 &&
         (a.gradients() == nullptr || std::memcmp(a.gradients(), b.gradients(), size_t(n)) == 0);
}

class RayValuesSimd : public ::testing::Test {
 protected:
  void TearDown() override {
    forceSimdTarget(0);
    SampleCache::enableSimdValues(true);
  }
};

TEST_F(RayValuesSimd, ValuesAndGradientsEqualTheScalarKernelOnEveryTarget) {
  int64_t interiorSeen = 0;
  for (const ScalarType type : {ScalarType::U8, ScalarType::I16, ScalarType::U16, ScalarType::F32}) {
    const auto vol = typedVolume(type, {23, 17, 11}, {0.7, 1.3, 2.1});
    const Sampler sampler(vol, 1);
    ASSERT_TRUE(rayValuesSimdSupported(*vol));
    RaySamples r;
    r.data = vol->bytes().data();
    r.bytes = int32_t(vol->bytes().size());
    r.type = type;
    r.dims = vol->dims();
    r.invSpacing = 1.0f / sampler.spacingMm();
    r.stepMm = 0.37f;
    // Rays crossing the grid obliquely, leaving it on every side (clamped positions), and one
    // starting at a NaN-free but far point.
    const glm::vec3 origins[] = {{-3, -2, -5}, {30, 1, 4}, {8, 25, -9}, {0, 0, 0}};
    const glm::vec3 dirs[] = {{0.6f, 0.5f, 0.62f}, {-0.9f, 0.3f, 0.3f}, {0.1f, -0.7f, 0.7f}, {0, 0, 1}};
    for (int o = 0; o < 4; ++o) {
      r.originMm = origins[o];
      r.dirMm = glm::normalize(dirs[o]);
      r.tNear = 0.25f;
      const int n = 97;  // not a multiple of any lane count
      std::vector<float> want(n);
      sampler.visit([&](const auto& k) {
        for (int i = 0; i < n; ++i)
          want[size_t(i)] = k.value((r.originMm + r.dirMm * (r.tNear + (i + 0.5f) * r.stepMm)) * r.invSpacing);
      });
      // Gradients at every sample: interior ones equal the kernel's bit for bit.
      std::vector<int32_t> ks(n + kRayValuesPad, 0);
      std::vector<glm::vec3> wantG(n);
      sampler.visit([&](const auto& k) {
        r.multiply = k.inv2[0] != 0.0f && k.inv2[1] != 0.0f && k.inv2[2] != 0.0f;
        r.inv2 = glm::vec3(k.inv2[0], k.inv2[1], k.inv2[2]);
        r.den2 = 2.0f * k.spacing;
        for (int i = 0; i < n; ++i) {
          ks[size_t(i)] = i;
          wantG[size_t(i)] =
              k.gradient(k.cell((r.originMm + r.dirMm * (r.tNear + (i + 0.5f) * r.stepMm)) * r.invSpacing));
        }
      });
      for (const int64_t t : simdTargets()) {
        forceSimdTarget(t);
        std::vector<float> got(n + kRayValuesPad, -1.0f);
        rayValuesSimd(r, n, got.data());
        EXPECT_EQ(0, std::memcmp(got.data(), want.data(), n * sizeof(float)))
            << scalarTypeName(type) << " ray " << o << " target " << simdTargetName(t);
        std::vector<float> gx(n + kRayValuesPad), gy(n + kRayValuesPad), gz(n + kRayValuesPad);
        std::vector<int32_t> inside(n + kRayValuesPad);
        rayGradientsSimd(r, ks.data(), n, gx.data(), gy.data(), gz.data(), inside.data());
        for (int i = 0; i < n; ++i) {
          if (!inside[size_t(i)]) continue;
          ++interiorSeen;
          const glm::vec3 g(gx[size_t(i)], gy[size_t(i)], gz[size_t(i)]);
          EXPECT_EQ(0, std::memcmp(&g, &wantG[size_t(i)], sizeof(g)))
              << scalarTypeName(type) << " ray " << o << " sample " << i << " target " << simdTargetName(t);
        }
      }
      forceSimdTarget(0);
    }
  }
  EXPECT_GT(interiorSeen, 1000);
}

TEST_F(RayValuesSimd, CachesEqualTheScalarBuild) {
  struct Shape {
    glm::ivec3 dims;
    glm::dvec3 spacing;
  };
  // Odd byte counts (7x5x3: 105 u8 bytes) put the last voxels in a word that crosses the end
  // of the buffer: the reads must stay inside it (ASan runs this on every target).
  const Shape shapes[] = {
      {{40, 36, 32}, {1, 1, 1}}, {{31, 1, 29}, {0.5, 1, 3}}, {{1, 1, 40}, {1, 1, 1}}, {{7, 5, 3}, {1, 1, 1}}};
  for (const ScalarType type : {ScalarType::U8, ScalarType::I16, ScalarType::U16, ScalarType::F32}) {
    for (const Shape& shape : shapes) {
      const auto vol = typedVolume(type, shape.dims, shape.spacing);
      const Sampler sampler(vol, 2);
      for (const Projection projection : {Projection::Orthographic, Projection::Perspective}) {
        CameraPose pose = testing::smallPose(37, 29);
        pose.projection = projection;
        pose.azimuthDeg = 33;
        pose.elevationDeg = -21;
        if (projection == Projection::Perspective) pose.distanceScale = 0.6f;  // inside
        const ViewGeometry view(pose, vol->geometry());
        Sampling sampling;
        sampling.stepVoxels = 0.7f;
        sampling.transparent = {true, float(vol->minValue()),
                                float(vol->minValue() + 0.3 * (vol->maxValue() - vol->minValue()))};
        SampleCache::enableSimdValues(false);
        auto scalar = SampleCache::build(sampler, view, sampling, testing::twoLights(), {true, 0});
        ASSERT_TRUE(scalar.ok());
        if (projection == Projection::Orthographic) {
          EXPECT_GT(scalar->samplesKept(), 0) << shape.dims.x;
        }
        SampleCache::enableSimdValues(true);
        for (const int64_t t : simdTargets()) {
          forceSimdTarget(t);
          auto simd = SampleCache::build(sampler, view, sampling, testing::twoLights(), {true, 0});
          ASSERT_TRUE(simd.ok());
          EXPECT_TRUE(sameCache(*scalar, *simd))
              << scalarTypeName(type) << " dims " << shape.dims.x << "x" << shape.dims.y << "x" << shape.dims.z
              << " target " << simdTargetName(t);
        }
        forceSimdTarget(0);
      }
    }
  }
}

// The normal codes on lanes against normalCode, bit for bit on every target: random gradients of
// every scale, and the hostile ones (zero, -0, just either side of the zero-gradient threshold,
// denormal, huge, Inf, NaN, axes and poles, exactly opposite the eye), in a turned view frame and
// with the always-take-the-root thresholds.
TEST_F(RayValuesSimd, NormalCodesEqualTheScalarCodeOnEveryTarget) {
  std::vector<glm::vec3> g;
  uint32_t state = 12345;
  auto rnd = [&] {
    state = state * 1664525u + 1013904223u;
    return float(int32_t(state)) / 2147483648.0f;
  };
  NormalFrame f;
  const float c = std::cos(0.7f), s = std::sin(0.7f);
  f.right = {c, 0, -s};
  f.up = {0.1f, 0.99498744f, 0.0f};
  f.back = glm::cross(f.right, f.up);
  f.zero = 1e-3f;
  f.zero2Hi = float(1e-6 * (1 + 1e-5));
  f.zero2Lo = float(1e-6 * (1 - 1e-5));
  f.zeroCode = uint16_t(zeroGradientCode());
  for (int i = 0; i < 3000; ++i) {
    const float scale = std::ldexp(1.0f, int(rnd() * 60.0f));
    g.push_back(glm::vec3(rnd(), rnd(), rnd()) * scale);
  }
  const float t = f.zero / std::sqrt(3.0f);
  for (float k : {0.99999f, 0.999999f, 1.0f, 1.000001f, 1.00001f}) g.push_back(glm::vec3(t * k));
  g.push_back(glm::vec3(f.zero, 0, 0));
  g.push_back(glm::vec3(std::nextafter(f.zero, 0.0f), 0, 0));
  for (glm::vec3 v : {glm::vec3(0), glm::vec3(-0.0f), glm::vec3(1e-40f, 0, 0), glm::vec3(3e38f, 3e38f, 1),
                      glm::vec3(INFINITY, 0, 0), glm::vec3(NAN, 1, 1), glm::vec3(1, 0, 0), glm::vec3(0, -1, 0),
                      glm::vec3(0, 0, 1), f.back, -f.back, f.right + f.up})
    g.push_back(v);
  const int m = int(g.size());
  std::vector<float> gx(size_t(m) + kRayValuesPad), gy(gx.size()), gz(gx.size());
  for (int i = 0; i < m; ++i)
    gx[size_t(i)] = g[size_t(i)].x, gy[size_t(i)] = g[size_t(i)].y, gz[size_t(i)] = g[size_t(i)].z;
  for (const bool alwaysRoot : {false, true}) {
    if (alwaysRoot) f.zero2Hi = INFINITY, f.zero2Lo = -1.0f;
    for (const int64_t target : simdTargets()) {
      forceSimdTarget(target);
      std::vector<uint16_t> codes(gx.size(), 0xABCD);
      normalCodesSimd(f, gx.data(), gy.data(), gz.data(), m, codes.data());
      int wrong = 0;
      for (int i = 0; i < m; ++i)
        if (codes[size_t(i)] != normalCode(f, g[size_t(i)]) && ++wrong < 5)
          ADD_FAILURE() << simdTargetName(target) << " gradient " << i << " (" << g[size_t(i)].x << ", "
                        << g[size_t(i)].y << ", " << g[size_t(i)].z << "): " << codes[size_t(i)] << " vs "
                        << normalCode(f, g[size_t(i)]);
      EXPECT_EQ(wrong, 0) << simdTargetName(target);
    }
    forceSimdTarget(0);
  }
  // The threshold cases do land on both sides.
  EXPECT_EQ(normalCode(f, glm::vec3(t * 0.99999f)), f.zeroCode);
  EXPECT_NE(normalCode(f, glm::vec3(t * 1.00001f)), f.zeroCode);
}

TEST_F(RayValuesSimd, NonFiniteFloatVolumesUseTheScalarSampler) {
  VolumeGeometry g;
  g.dims = {4, 4, 4};
  std::vector<float> v(64, 1.0f);
  v[21] = NAN;
  const Volume withNan = Volume::fromFloats(g, v, "nan");
  EXPECT_FALSE(rayValuesSimdSupported(withNan));
  v[21] = 2.0f;
  EXPECT_TRUE(rayValuesSimdSupported(Volume::fromFloats(g, v, "finite")));
}

}  // namespace
}  // namespace seed
