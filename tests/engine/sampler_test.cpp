// SPDX-License-Identifier: MIT
#include "engine/render/sampler.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace seed {
namespace {

std::shared_ptr<const Volume> linearVolume(glm::ivec3 dims, glm::dvec3 sp, glm::vec3 coef) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = sp;
  std::vector<float> v(g.voxelCount());
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        v[(int64_t(k) * dims.y + j) * dims.x + i] =
            5 + coef.x * i * float(sp.x) + coef.y * j * float(sp.y) + coef.z * k * float(sp.z);
  return std::make_shared<const Volume>(Volume::fromFloats(g, v, "linear"));
}

TEST(Sampler, TrilinearAndGradientAreExactForLinearFields) {
  // Extreme anisotropy: 0.1 x 0.1 x 5 mm. Gradient in value units per mm.
  const glm::vec3 coef(2.0f, -3.0f, 0.5f);
  const glm::dvec3 sp(0.1, 0.1, 5.0);
  Sampler s(linearVolume({7, 6, 5}, sp, coef), 2);
  for (glm::vec3 p :
       {glm::vec3(0, 0, 0), glm::vec3(1.3f, 2.7f, 3.1f), glm::vec3(6, 5, 4), glm::vec3(5.99f, 0.01f, 2.5f)}) {
    float v;
    glm::vec3 g;
    s.sample(p, v, g);
    EXPECT_NEAR(v, 5 + glm::dot(coef, p * glm::vec3(sp)), 1e-4);
    EXPECT_NEAR(g.x, coef.x, 1e-3);
    EXPECT_NEAR(g.y, coef.y, 1e-3);
    EXPECT_NEAR(g.z, coef.z, 1e-3);
  }
  EXPECT_NEAR(s.maxGradientMagnitude(), glm::length(coef), 1e-3);
}

TEST(Sampler, ClampsOutsideTheGrid) {
  Sampler s(linearVolume({4, 4, 4}, {1, 1, 1}, {1, 0, 0}), 1);
  EXPECT_NEAR(s.value({-3, 1, 1}), 5.0f, 1e-6);
  EXPECT_NEAR(s.value({99, 1, 1}), 8.0f, 1e-6);
  EXPECT_NEAR(s.value({NAN, 1, 1}), 5.0f, 1e-6);
}

TEST(Sampler, NonFiniteVoxelsBecomeTheMinimum) {
  VolumeGeometry g;
  g.dims = {3, 1, 1};
  const float inf = std::numeric_limits<float>::infinity();
  Volume vol = Volume::fromFloats(g, {NAN, 7.0f, inf}, "nan");
  EXPECT_EQ(vol.nonFiniteCount(), 2);
  EXPECT_EQ(vol.minValue(), 7.0);
  Sampler s(std::make_shared<const Volume>(std::move(vol)));
  for (float x : {0.0f, 0.5f, 1.0f, 2.0f}) {
    float v;
    glm::vec3 gr;
    s.sample({x, 0, 0}, v, gr);
    EXPECT_TRUE(std::isfinite(v));
    EXPECT_TRUE(std::isfinite(gr.x) && std::isfinite(gr.y) && std::isfinite(gr.z));
  }
}

TEST(Sampler, ConstantVolumeHasZeroGradientAndADefinedNormal) {
  Sampler s(linearVolume({5, 5, 5}, {1, 1, 1}, {0, 0, 0}));
  EXPECT_EQ(s.maxGradientMagnitude(), 0.0f);
  const glm::vec3 eye(0, 0.6f, 0.8f);
  EXPECT_EQ(shadingNormal(glm::vec3(0), eye, 1e-9f), eye);
  EXPECT_EQ(shadingNormal(glm::vec3(0, 0, -2), eye, 1e-9f), glm::vec3(0, 0, 1));
}

TEST(Sampler, SingleVoxelAnd1x1xN) {
  Sampler one(linearVolume({1, 1, 1}, {1, 1, 1}, {1, 1, 1}));
  EXPECT_NEAR(one.value({0.3f, -1, 4}), 5.0f, 1e-6);
  Sampler column(linearVolume({1, 1, 6}, {1, 1, 2}, {0, 0, 1}));
  float v;
  glm::vec3 g;
  column.sample({0, 0, 2.5f}, v, g);
  EXPECT_NEAR(v, 10.0f, 1e-5);
  EXPECT_NEAR(g.z, 1.0f, 1e-5);
  EXPECT_EQ(g.x, 0.0f);
}

}  // namespace
}  // namespace seed
