// SPDX-License-Identifier: MIT
// materialAroundVoxel: the value range a "from seed" button gives, on volumes with known values.
#include "engine/grow/growth_presets.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

namespace seed {
namespace {

// A float volume of `dims` with v(i, j, k) = f(i, j, k).
template <typename F>
Volume floats(glm::ivec3 dims, F f) {
  VolumeGeometry g;
  g.dims = dims;
  std::vector<uint8_t> bytes(size_t(g.voxelCount()) * 4);
  int64_t n = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i, ++n) {
        const float v = f(i, j, k);
        std::memcpy(bytes.data() + 4 * n, &v, 4);
      }
  return Volume(g, ScalarType::F32, std::move(bytes), "test");
}

TEST(MaterialAroundVoxel, PercentilesOfTheBlockWidenedByATenth) {
  // Inside the block about (10, 10, 10) the values are 100 + (i - 8) for i in 8..12: 100..104,
  // each 25 times; the 5th and 95th percentiles are 100 and 104, spread 4, widened to 99.6..104.4.
  // The volume's range (0..120) keeps the 1% minimum width (1.2) below the spread.
  const Volume v = floats({20, 20, 20}, [](int i, int, int) { return float(i < 8 ? 0 : i > 12 ? 120 : 92 + i); });
  TargetMaterial m;
  m.softness = 3;
  m.source = MaterialSource::OpacityMap;
  const TargetMaterial got = materialAroundVoxel(v, {10, 10, 10}, m);
  EXPECT_NEAR(got.lo, 99.6f, 1e-4);
  EXPECT_NEAR(got.hi, 104.4f, 1e-4);
  EXPECT_EQ(got.source, MaterialSource::ValueRange);
  EXPECT_EQ(got.softness, 3.0f);  // other fields kept
}

TEST(MaterialAroundVoxel, ConstantBlockBorderSeedAndNonFiniteVoxels) {
  // A constant block: 1% of the volume's range (50..1000, 9.5) about the value.
  const Volume v = floats({20, 20, 20}, [](int i, int, int) { return i == 19 ? 1000.0f : 50.0f; });
  const TargetMaterial c = materialAroundVoxel(v, {5, 5, 5}, {});
  EXPECT_NEAR(c.lo, 45.25f, 1e-4);
  EXPECT_NEAR(c.hi, 54.75f, 1e-4);
  // A seed on the corner: the block is clipped, nothing read outside (ASan would say).
  const TargetMaterial corner = materialAroundVoxel(v, {0, 0, 0}, {});
  EXPECT_NEAR(corner.lo, 45.25f, 1e-4);
  // NaN and Inf voxels are left out; a block of only NaN keeps the material as it was.
  const Volume nan = floats({4, 4, 4}, [](int i, int, int) { return i < 2 ? NAN : INFINITY; });
  TargetMaterial m;
  m.lo = 7;
  m.hi = 9;
  const TargetMaterial kept = materialAroundVoxel(nan, {1, 1, 1}, m, 1);
  EXPECT_EQ(kept.lo, 7.0f);
  EXPECT_EQ(kept.hi, 9.0f);
  const Volume mixed = floats({6, 6, 6}, [](int i, int, int) { return i == 2 ? NAN : float(10 + i); });
  const TargetMaterial mix = materialAroundVoxel(mixed, {2, 2, 2}, {}, 1);  // i 1..3 finite: 11 and 13
  EXPECT_TRUE(std::isfinite(mix.lo) && std::isfinite(mix.hi));
  EXPECT_LE(mix.lo, 11.0f);
  EXPECT_GE(mix.hi, 13.0f);
}

}  // namespace
}  // namespace seed
