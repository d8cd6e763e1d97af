// SPDX-License-Identifier: MIT
// The shading table's half precision (shading_lut.h): the float <-> half conversions against
// IEEE binary16 over every half, ties to even, clamping; and the two tables holding one set of
// numbers.
#include "engine/render/shading_lut.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "engine/render/normal_codec.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

bool isNan(uint16_t h) { return (h & 0x7c00u) == 0x7c00u && (h & 0x3ffu) != 0; }

// IEEE binary16 decoded from its definition, in double: the oracle.
double halfValue(uint16_t h) {
  const int e = (h >> 10) & 0x1f, m = h & 0x3ff;
  const double mag = e == 0 ? std::ldexp(m, -24) : e == 31 ? INFINITY : std::ldexp(1024 + m, e - 25);
  return (h & 0x8000) ? -mag : mag;
}

TEST(HalfFloat, EveryHalfDecodesExactlyAndRoundTrips) {
  for (uint32_t h = 0; h < 65536; ++h) {
    if (isNan(uint16_t(h))) {
      EXPECT_TRUE(std::isnan(halfToFloat(uint16_t(h))));
      EXPECT_TRUE(isNan(floatToHalf(halfToFloat(uint16_t(h)))));
      continue;
    }
    const float f = halfToFloat(uint16_t(h));
    ASSERT_EQ(double(f), halfValue(uint16_t(h))) << std::hex << h;
    if ((h & 0x7fffu) == 0x7c00u) continue;         // infinities clamp (below)
    EXPECT_EQ(floatToHalf(f), h) << std::hex << h;  // -0 and subnormals included
  }
}

TEST(HalfFloat, RoundsToNearestWithTiesToEven) {
  for (uint32_t h = 0; h < 0x7bff; ++h) {  // each pair of neighbouring finite positive halves
    const float lo = halfToFloat(uint16_t(h)), hi = halfToFloat(uint16_t(h + 1));
    const float mid = 0.5f * (lo + hi);  // exact: halves have 11 significant bits
    ASSERT_EQ(double(mid), 0.5 * (halfValue(uint16_t(h)) + halfValue(uint16_t(h + 1))));
    EXPECT_EQ(floatToHalf(mid), (h & 1) ? h + 1 : h) << std::hex << h;
    EXPECT_EQ(floatToHalf(std::nextafter(mid, 0.0f)), h) << std::hex << h;
    EXPECT_EQ(floatToHalf(std::nextafter(mid, INFINITY)), h + 1) << std::hex << h;
    EXPECT_EQ(floatToHalf(-mid), ((h & 1) ? h + 1 : h) | 0x8000u) << std::hex << h;
  }
  // Below the smallest subnormal's half: 0; floats far below it too.
  EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -25)), 0);  // a tie between 0 and 2^-24: to even (0)
  EXPECT_EQ(floatToHalf(std::nextafter(std::ldexp(1.0f, -25), 1.0f)), 1);
  EXPECT_EQ(floatToHalf(std::numeric_limits<float>::denorm_min()), 0);
}

TEST(HalfFloat, ClampsBeyondTheLargestHalfAndKeepsNan) {
  EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
  EXPECT_EQ(floatToHalf(65519.99f), 0x7bff);  // rounds down to 65504 anyway
  EXPECT_EQ(floatToHalf(65520.0f), 0x7bff);   // IEEE would round to infinity: clamped
  EXPECT_EQ(floatToHalf(1e30f), 0x7bff);
  EXPECT_EQ(floatToHalf(INFINITY), 0x7bff);
  EXPECT_EQ(floatToHalf(-INFINITY), 0xfbff);
  EXPECT_TRUE(isNan(floatToHalf(NAN)));
  EXPECT_TRUE(std::isinf(halfToFloat(0x7c00)));
}

TEST(ShadingLut, TheHalfAndFloatTablesHoldTheSameNumbers) {
  Shading s = testing::twoLights();
  s.lights.push_back(Light{{-0.8f, 0.1f, 0.3f}, {0.2f, 0.4f, 1.0f}, 70000.0f});  // saturates: clamps
  for (const Shading& shading : {testing::twoLights(), s}) {
    const ShadingLut lut = bakeShadingLut(shading, 2);
    ASSERT_EQ(lut.entries.size(), size_t(kNormalCodes));
    ASSERT_EQ(lut.halves.size(), lut.entries.size());
    for (size_t i = 0; i < lut.entries.size(); ++i)
      for (int j = 0; j < 4; ++j) {
        ASSERT_EQ(halfToFloat(lut.halves[i].scale[j]), lut.entries[i].scale[j]) << i;
        ASSERT_EQ(halfToFloat(lut.halves[i].add[j]), lut.entries[i].add[j]) << i;
        ASSERT_TRUE(std::isfinite(lut.entries[i].scale[j]));
        if (j == 3) {
          EXPECT_EQ(lut.entries[i].scale[3], 1.0f);  // the opacity lane stays exact
          EXPECT_EQ(lut.entries[i].add[3], 0.0f);
        }
      }
  }
}

}  // namespace
}  // namespace seed
