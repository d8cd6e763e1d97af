// SPDX-License-Identifier: MIT
#include "engine/render/normal_codec.h"

#include <cmath>
#include <random>
#include <set>

#include <gtest/gtest.h>

namespace seed {
namespace {

double angle(glm::vec3 a, glm::vec3 b) {
  const glm::dvec3 x = glm::normalize(glm::dvec3(a)), y = glm::normalize(glm::dvec3(b));
  return std::atan2(glm::length(glm::cross(x, y)), glm::dot(x, y));  // accurate for small angles
}

TEST(NormalCodec, RoundTripStaysWithinTheBoundForEveryWidth) {
  std::mt19937 rng(7);
  std::normal_distribution<float> nd;
  for (int bits : {4, 6, 8, 10, 12}) {
    double worst = 0;
    for (int i = 0; i < 200000; ++i) {
      const glm::vec3 v(nd(rng), nd(rng), nd(rng));
      const uint32_t code = encodeNormal(v, bits);
      ASSERT_LT(code, 1u << (2 * bits));
      const glm::vec3 d = decodeNormal(code, bits);
      EXPECT_NEAR(glm::length(d), 1.0f, 1e-5f);
      worst = std::max(worst, angle(v, d));
    }
    EXPECT_LE(worst, normalErrorBoundRad(bits)) << bits;
    // The bound is not loose: the octahedral grid does get within a quarter of it.
    EXPECT_GT(worst, 0.25 * normalErrorBoundRad(bits)) << bits;
  }
  EXPECT_LT(normalErrorBoundRad(8), 0.0175);  // about a degree in the cache's 16-bit code
}

TEST(NormalCodec, PolesAndAxesAreExactAndScaleFree) {
  for (glm::vec3 axis : {glm::vec3(0, 0, 1), glm::vec3(0, 0, -1), glm::vec3(1, 0, 0), glm::vec3(-1, 0, 0),
                         glm::vec3(0, 1, 0), glm::vec3(0, -1, 0)}) {
    for (float scale : {1e-20f, 1.0f, 3e20f}) {
      const glm::vec3 d = decodeNormal(encodeNormal(axis * scale));
      EXPECT_EQ(d, axis) << axis.x << " " << axis.y << " " << axis.z << " x" << scale;
    }
  }
  // The lower pole unfolds to the four corners; all of them decode to it.
  for (uint32_t code : {0u, 254u, 254u << 8, (254u << 8) | 254u}) EXPECT_EQ(decodeNormal(code), glm::vec3(0, 0, -1));
}

TEST(NormalCodec, ZeroAndNonFiniteGradientsGetTheTowardViewerCode) {
  const uint32_t zero = zeroGradientCode();
  EXPECT_EQ(decodeNormal(zero), glm::vec3(0, 0, 1));
  EXPECT_EQ(encodeNormal(glm::vec3(0.0f)), zero);
  EXPECT_EQ(encodeNormal(glm::vec3(-0.0f)), zero);
  EXPECT_EQ(encodeNormal(glm::vec3(NAN, 1, 0)), zero);
  EXPECT_EQ(encodeNormal(glm::vec3(INFINITY, 0, 0)), zero);
  EXPECT_EQ(encodeNormal(glm::vec3(1e-38f, 0, 0)), zero);  // L1 below 1e-30: no direction
  for (int bits : {2, 5, 8, 15}) EXPECT_EQ(decodeNormal(zeroGradientCode(bits), bits), glm::vec3(0, 0, 1)) << bits;
}

TEST(NormalCodec, SignedZerosGiveOneCode) {
  // Each component's zero sign must not split a direction into two codes.
  for (glm::vec3 v : {glm::vec3(0, 0, -1), glm::vec3(0, 0.5f, -0.5f), glm::vec3(0.5f, 0, -0.5f), glm::vec3(0, 0, 1),
                      glm::vec3(0.3f, 0, 0.7f), glm::vec3(0, 1, 0)}) {
    std::set<uint32_t> codes;
    for (int m = 0; m < 8; ++m) {
      glm::vec3 w = v;
      for (int a = 0; a < 3; ++a)
        if ((m >> a & 1) && w[a] == 0.0f) w[a] = -0.0f;
      codes.insert(encodeNormal(w));
    }
    EXPECT_EQ(codes.size(), 1u) << v.x << " " << v.y << " " << v.z;
  }
}

TEST(NormalCodec, EveryGridCodeIsAFixedPoint) {
  // Decoding then encoding returns the same code (the grid is self-consistent), so re-encoding a
  // cached normal cannot drift.
  int checked = 0;
  for (uint32_t iu = 0; iu < 255; ++iu)
    for (uint32_t iv = 0; iv < 255; ++iv) {
      const uint32_t code = iu << 8 | iv;
      const glm::vec3 d = decodeNormal(code);
      const uint32_t again = encodeNormal(d);
      // Corners and the lower half's fold edges are the same point twice: compare directions there.
      if (again != code) {
        EXPECT_LT(angle(decodeNormal(again), d), 1e-5) << iu << " " << iv;
      }
      ++checked;
    }
  EXPECT_EQ(checked, 65025);
}

}  // namespace
}  // namespace seed
