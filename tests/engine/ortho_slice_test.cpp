// SPDX-License-Identifier: MIT
// The orthogonal slice views: an analytic volume (value = i + 10 j + 40 k, shown with a window
// that makes grey = value) gives known images in radiological orientation, and every reordered
// copy of it (48 voxel orders: 6 permutations x 8 flips) gives the same images byte for byte.
#include "engine/render/ortho_slice.h"

#include <cmath>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "engine/io/world_frame.h"

namespace seed {
namespace {

constexpr WindowLevel kIdentity{255.0, 127.5};  // grey = value for values 0..255

// dims 4 x 5 x 6 (i -> R, j -> A, k -> S), spacing 1, 2, 3 mm.
Volume analytic() {
  VolumeGeometry g;
  g.dims = {4, 5, 6};
  g.spacingMm = {1.0, 2.0, 3.0};
  g.originMm = {-10.0, 20.0, 5.0};
  std::vector<float> values;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 4; ++i) values.push_back(float(i + 10 * j + 40 * k));
  return Volume::fromFloats(g, values, "analytic");
}

uint8_t greyAt(const std::vector<uint8_t>& rgba, const SliceFrame& f, int x, int y) {
  return rgba[4 * (size_t(y) * size_t(f.width) + size_t(x))];
}

TEST(OrthoSlice, AxialIsRadiologicalRightOnTheLeftAnteriorUp) {
  const Volume v = analytic();
  const SliceFrame f = sliceFrame(v.geometry(), SliceAxis::Axial);
  EXPECT_EQ(f.normalAxis, 2);
  EXPECT_EQ(f.columnAxis, 0);
  EXPECT_EQ(f.rowAxis, 1);
  EXPECT_TRUE(f.columnFlip);  // i grows toward R, the screen's left
  EXPECT_TRUE(f.rowFlip);     // j grows toward A, the screen's top
  EXPECT_EQ(f.normalSign, 1);
  EXPECT_EQ(f.width, 4);
  EXPECT_EQ(f.height, 5);
  EXPECT_EQ(f.slices, 6);
  EXPECT_EQ(f.pixelWidthMm, 1.0);
  EXPECT_EQ(f.pixelHeightMm, 2.0);
  EXPECT_EQ(f.labels, (EdgeLabels{'R', 'L', 'A', 'P'}));
  const std::vector<uint8_t> rgba = renderSlice(v, f, 2, kIdentity);
  ASSERT_EQ(rgba.size(), size_t(4 * 4 * 5));
  for (int y = 0; y < 5; ++y)
    for (int x = 0; x < 4; ++x) {
      const int expected = (3 - x) + 10 * (4 - y) + 40 * 2;
      EXPECT_EQ(greyAt(rgba, f, x, y), expected) << "pixel " << x << ", " << y;
      EXPECT_EQ(rgba[4 * (size_t(y) * 4 + size_t(x)) + 3], 255);
    }
}

TEST(OrthoSlice, CoronalAndSagittalHaveSuperiorUp) {
  const Volume v = analytic();
  const SliceFrame c = sliceFrame(v.geometry(), SliceAxis::Coronal);
  EXPECT_EQ(c.labels, (EdgeLabels{'R', 'L', 'S', 'I'}));
  EXPECT_EQ(c.normalAxis, 1);
  EXPECT_EQ(c.width, 4);
  EXPECT_EQ(c.height, 6);
  EXPECT_EQ(c.pixelHeightMm, 3.0);
  const std::vector<uint8_t> cr = renderSlice(v, c, 3, kIdentity);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_EQ(greyAt(cr, c, x, y), (3 - x) + 10 * 3 + 40 * (5 - y));
  const SliceFrame s = sliceFrame(v.geometry(), SliceAxis::Sagittal);
  EXPECT_EQ(s.labels, (EdgeLabels{'A', 'P', 'S', 'I'}));
  EXPECT_EQ(s.normalAxis, 0);
  EXPECT_EQ(s.width, 5);
  EXPECT_EQ(s.height, 6);
  const std::vector<uint8_t> sr = renderSlice(v, s, 1, kIdentity);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 5; ++x) EXPECT_EQ(greyAt(sr, s, x, y), 1 + 10 * (4 - x) + 40 * (5 - y));
  // Out-of-range slices are clamped.
  EXPECT_EQ(renderSlice(v, s, 99, kIdentity), renderSlice(v, s, 3, kIdentity));
}

TEST(OrthoSlice, EveryVoxelOrderShowsTheSameImages) {
  const Volume v = analytic();
  int copies = 0;
  const glm::ivec3 orders[6] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const glm::ivec3& order : orders)
    for (int flips = 0; flips < 8; ++flips) {
      const glm::bvec3 flip((flips & 1) != 0, (flips & 2) != 0, (flips & 4) != 0);
      const Volume r = reorderedVolume(v, order, flip);
      ++copies;
      for (const SliceAxis axis : kSliceAxes) {
        const SliceFrame a = sliceFrame(v.geometry(), axis), b = sliceFrame(r.geometry(), axis);
        SCOPED_TRACE(std::string(sliceAxisName(axis)) + " of order " + std::to_string(order.x) +
                     std::to_string(order.y) + std::to_string(order.z) + " flips " + std::to_string(flips) + " (" +
                     axisCodes(r.geometry()) + ")");
        EXPECT_EQ(b.labels, a.labels);
        EXPECT_EQ(b.width, a.width);
        EXPECT_EQ(b.height, a.height);
        EXPECT_EQ(b.pixelWidthMm, a.pixelWidthMm);
        EXPECT_EQ(b.pixelHeightMm, a.pixelHeightMm);
        for (int slice = 0; slice < a.slices; ++slice) {
          // The same anatomical plane: voxel (0, 0, 0) of plane `slice` in the original, found in the copy.
          const glm::ivec3 corner = voxelAtPixel(a, slice, {0, 0});
          const glm::dvec3 there = glm::round(voxelFromRas(r.geometry(), rasFromVoxel(v.geometry(), corner)));
          const int other = sliceOfVoxel(b, glm::ivec3(there));
          ASSERT_EQ(renderSlice(r, b, other, kIdentity), renderSlice(v, a, slice, kIdentity)) << "slice " << slice;
          // The wheel moves both toward the same patient direction.
          const glm::ivec3 next = voxelAtPixel(a, std::min(slice + a.normalSign, a.slices - 1), {0, 0});
          if (next != corner) {
            const glm::dvec3 n = glm::round(voxelFromRas(r.geometry(), rasFromVoxel(v.geometry(), next)));
            EXPECT_EQ(sliceOfVoxel(b, glm::ivec3(n)), other + b.normalSign);
          }
        }
      }
    }
  EXPECT_EQ(copies, 48);
}

TEST(OrthoSlice, AnObliqueGridShowsItsNearestPlaneWithItsNearestLetters) {
  VolumeGeometry g;
  g.dims = {3, 4, 5};
  const double a = 60.0 * M_PI / 180.0;  // about S: i points mostly A, j mostly L ("ALS")
  g.direction = glm::dmat3(std::cos(a), std::sin(a), 0, -std::sin(a), std::cos(a), 0, 0, 0, 1);
  ASSERT_EQ(axisCodes(g), "ALS");
  const SliceFrame f = sliceFrame(g, SliceAxis::Axial);
  EXPECT_EQ(f.columnAxis, 1);  // j: toward L, the screen's right
  EXPECT_FALSE(f.columnFlip);
  EXPECT_EQ(f.rowAxis, 0);  // i: toward A, the screen's top
  EXPECT_TRUE(f.rowFlip);
  EXPECT_EQ(f.labels, (EdgeLabels{'R', 'L', 'A', 'P'}));
  EXPECT_EQ(f.width, 4);
  EXPECT_EQ(f.height, 3);
}

TEST(OrthoSlice, PixelsAndVoxelsMapBothWays) {
  const Volume v = analytic();
  for (const SliceAxis axis : kSliceAxes) {
    const SliceFrame f = sliceFrame(v.geometry(), axis);
    for (int y = 0; y < f.height; ++y)
      for (int x = 0; x < f.width; ++x) {
        const glm::ivec3 vox = voxelAtPixel(f, 1, {x, y});
        EXPECT_EQ(sliceOfVoxel(f, vox), 1);
        EXPECT_EQ(pixelOfVoxel(f, glm::vec3(vox)), glm::vec2(x + 0.5f, y + 0.5f));
      }
  }
}

TEST(OrthoSlice, SeedlingVoxelsAreTintedOnTheirPlaneOnly) {
  const Volume v = analytic();
  const SliceFrame f = sliceFrame(v.geometry(), SliceAxis::Axial);
  const std::vector<uint32_t> voxels = {uint32_t(v.index(1, 2, 2)), uint32_t(v.index(0, 0, 3)), 999999u};
  const std::vector<uint8_t> mask = sliceMask(f, v.dims(), 2, voxels);
  ASSERT_EQ(mask.size(), size_t(20));
  for (size_t i = 0; i < mask.size(); ++i) EXPECT_EQ(mask[i], i == 2 * 4 + 2 ? 1 : 0) << i;  // (1, 2) -> pixel (2, 2)
  const std::vector<uint8_t> plain = renderSlice(v, f, 2, kIdentity);
  const std::vector<uint8_t> tinted =
      renderSlice(v, f, 2, kIdentity, {SliceOverlay{&voxels, glm::vec3(1, 0, 0), 0.5f}});
  const uint8_t g = 1 + 20 + 80;
  const size_t at = 4 * (2 * 4 + 2);
  EXPECT_EQ(plain[at], g);
  EXPECT_EQ(tinted[at], 178);     // 0.5 * 101 + 0.5 * 255 = 178
  EXPECT_EQ(tinted[at + 1], 51);  // 50.5 rounded away from zero
  EXPECT_EQ(tinted[at + 2], 51);
  for (size_t i = 0; i < plain.size(); ++i)
    if (i / 4 != at / 4) {
      EXPECT_EQ(tinted[i], plain[i]) << i;
    }
  // A later overlay lies over an earlier one.
  const std::vector<uint8_t> both =
      renderSlice(v, f, 2, kIdentity,
                  {SliceOverlay{&voxels, glm::vec3(1, 0, 0), 1.0f}, SliceOverlay{&voxels, glm::vec3(0, 0, 1), 1.0f}});
  EXPECT_EQ(both[at], 0);
  EXPECT_EQ(both[at + 2], 255);
}

// Each stored type reads the same plane (the renderer walks raw bytes with strides per type);
// int16 holds value - 100, so negative values are read as such.
TEST(OrthoSlice, EveryScalarTypeShowsTheSameImage) {
  const Volume f32 = analytic();
  const int64_t n = f32.geometry().voxelCount();
  std::vector<float> shifted;
  for (int64_t i = 0; i < n; ++i) shifted.push_back(float(f32.at(i) - 100.0));
  const Volume f32Shifted = Volume::fromFloats(f32.geometry(), shifted, "shifted");
  const auto as = [&](ScalarType t) {
    std::vector<uint8_t> bytes(size_t(n) * scalarTypeBytes(t));
    for (int64_t i = 0; i < n; ++i) {
      const double v = f32.at(i);
      const int16_t s16 = int16_t(v - 100.0);
      const uint16_t u16 = uint16_t(v);
      if (t == ScalarType::U8) bytes[size_t(i)] = uint8_t(v);
      if (t == ScalarType::I16) std::memcpy(&bytes[2 * size_t(i)], &s16, 2);
      if (t == ScalarType::U16) std::memcpy(&bytes[2 * size_t(i)], &u16, 2);
    }
    return Volume(f32.geometry(), t, std::move(bytes), "typed");
  };
  for (const ScalarType t : {ScalarType::U8, ScalarType::I16, ScalarType::U16}) {
    const Volume typed = as(t);
    const Volume& reference = t == ScalarType::I16 ? f32Shifted : f32;
    const WindowLevel wl = t == ScalarType::I16 ? WindowLevel{255.0, 27.5} : kIdentity;
    for (const SliceAxis axis : kSliceAxes) {
      const SliceFrame f = sliceFrame(f32.geometry(), axis);
      for (int slice = 0; slice < f.slices; ++slice)
        EXPECT_EQ(renderSlice(typed, f, slice, wl), renderSlice(reference, f, slice, wl))
            << scalarTypeName(t) << " " << sliceAxisName(axis) << " " << slice;
    }
  }
}

// The mask of every third voxel, on every plane of every axis, against the pixel-to-voxel map.
TEST(OrthoSlice, MasksMatchThePixelMapOnEveryAxis) {
  const Volume v = analytic();
  std::vector<uint32_t> thirds;
  for (int64_t i = 0; i < v.geometry().voxelCount(); i += 3) thirds.push_back(uint32_t(i));
  for (const SliceAxis axis : kSliceAxes) {
    const SliceFrame f = sliceFrame(v.geometry(), axis);
    for (int slice = 0; slice < f.slices; ++slice) {
      const std::vector<uint8_t> mask = sliceMask(f, v.dims(), slice, thirds);
      for (int y = 0; y < f.height; ++y)
        for (int x = 0; x < f.width; ++x) {
          const glm::ivec3 vox = voxelAtPixel(f, slice, {x, y});
          EXPECT_EQ(mask[size_t(y * f.width + x)], v.index(vox.x, vox.y, vox.z) % 3 == 0 ? 1 : 0)
              << sliceAxisName(axis) << " slice " << slice << " pixel " << x << ", " << y;
        }
    }
  }
}

TEST(OrthoSlice, NonFiniteVoxelsAreBlack) {
  VolumeGeometry g;
  g.dims = {2, 1, 1};
  const Volume v = Volume::fromFloats(g, {std::numeric_limits<float>::quiet_NaN(), 200.0f}, "nan");
  const SliceFrame f = sliceFrame(g, SliceAxis::Axial);
  const std::vector<uint8_t> rgba = renderSlice(v, f, 0, kIdentity);
  EXPECT_EQ(rgba[4 * 1], 0);    // i = 0 is on the screen's right
  EXPECT_EQ(rgba[4 * 0], 200);  // i = 1 on the left
}

TEST(OrthoSlice, ASeedSphereCutsNearbyPlanesInAShrinkingCircle) {
  const Volume v = analytic();  // k spacing 3 mm
  const SliceFrame f = sliceFrame(v.geometry(), SliceAxis::Axial);
  Seed seed;
  seed.positionVoxel = {1.5f, 2.0f, 2.0f};
  seed.radiusMm = 5.0f;
  const std::optional<SeedSection> at = seedOnSlice(f, v.geometry(), seed, 2);
  ASSERT_TRUE(at);
  EXPECT_EQ(at->centerPixel, glm::vec2(2.0f, 2.5f));                              // x = 3 - 1.5 + 0.5, y = 4 - 2 + 0.5
  EXPECT_FLOAT_EQ(at->radiusPixels.x, 5.0f);                                      // 1 mm pixels
  EXPECT_FLOAT_EQ(at->radiusPixels.y, 2.5f);                                      // 2 mm pixels
  const std::optional<SeedSection> next = seedOnSlice(f, v.geometry(), seed, 3);  // 3 mm off: sqrt(25 - 9) = 4
  ASSERT_TRUE(next);
  EXPECT_FLOAT_EQ(next->radiusPixels.x, 4.0f);
  EXPECT_FLOAT_EQ(next->radiusPixels.y, 2.0f);
  EXPECT_FALSE(seedOnSlice(f, v.geometry(), seed, 4));  // 6 mm off
  EXPECT_FALSE(seedOnSlice(f, v.geometry(), seed, 0));
}

}  // namespace
}  // namespace seed
