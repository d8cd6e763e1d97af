// SPDX-License-Identifier: MIT
#include "engine/render/ortho_slice.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "engine/base/check.h"
#include "engine/io/world_frame.h"

namespace seed {
namespace {

// A patient direction as (RAS axis, sign).
struct Direction {
  int axis;
  int sign;
};

Direction fromLetter(char c) {
  switch (c) {
    case 'R':
      return {0, +1};
    case 'L':
      return {0, -1};
    case 'A':
      return {1, +1};
    case 'P':
      return {1, -1};
    case 'S':
      return {2, +1};
    case 'I':
      return {2, -1};
  }
  SEED_CHECK(!"axisCodes gives only R L A P S I");
  return {0, 1};
}

// The screen directions of each view: image x grows toward `right`, image y toward the opposite
// of `up`; `normal` is the letter the wheel moves toward.
struct ViewDirections {
  Direction right, up, normal;
};
ViewDirections viewDirections(SliceAxis a) {
  switch (a) {
    case SliceAxis::Axial:
      return {{0, -1}, {1, +1}, {2, +1}};  // R | L, A up, toward S
    case SliceAxis::Coronal:
      return {{0, -1}, {2, +1}, {1, +1}};  // R | L, S up, toward A
    case SliceAxis::Sagittal:
      return {{1, -1}, {2, +1}, {0, +1}};  // A | P, S up, toward R
  }
  return {{0, -1}, {1, +1}, {2, +1}};
}

}  // namespace

const char* sliceAxisName(SliceAxis a) {
  switch (a) {
    case SliceAxis::Axial:
      return "axial";
    case SliceAxis::Coronal:
      return "coronal";
    case SliceAxis::Sagittal:
      return "sagittal";
  }
  return "?";
}

SliceFrame sliceFrame(const VolumeGeometry& g, SliceAxis axis) {
  const std::string codes = axisCodes(g);  // each voxel axis's nearest patient direction
  Direction of[3];
  for (int i = 0; i < 3; ++i) of[i] = fromLetter(codes[size_t(i)]);
  const auto voxelAxisAlong = [&](int rasAxis) {
    for (int i = 0; i < 3; ++i)
      if (of[i].axis == rasAxis) return i;
    SEED_CHECK(!"axisCodes matches each RAS axis once");
    return 0;
  };
  const ViewDirections d = viewDirections(axis);
  SliceFrame f;
  f.axis = axis;
  f.columnAxis = voxelAxisAlong(d.right.axis);
  f.rowAxis = voxelAxisAlong(d.up.axis);
  f.normalAxis = voxelAxisAlong(d.normal.axis);
  f.columnFlip = of[f.columnAxis].sign != d.right.sign;
  f.rowFlip = of[f.rowAxis].sign == d.up.sign;  // rows grow downwards, away from `up`
  f.normalSign = of[f.normalAxis].sign == d.normal.sign ? 1 : -1;
  f.width = g.dims[f.columnAxis];
  f.height = g.dims[f.rowAxis];
  f.slices = g.dims[f.normalAxis];
  f.pixelWidthMm = g.spacingMm[f.columnAxis];
  f.pixelHeightMm = g.spacingMm[f.rowAxis];
  // The letters from the actual directions (nearest letter, so oblique grids say what they show).
  const glm::dmat3 r = orthonormalDirection(g.direction);
  const glm::dvec3 alongX = r[f.columnAxis] * (f.columnFlip ? -1.0 : 1.0);
  const glm::dvec3 alongY = r[f.rowAxis] * (f.rowFlip ? -1.0 : 1.0);
  f.labels = {directionLetter(-alongX), directionLetter(alongX), directionLetter(-alongY), directionLetter(alongY)};
  return f;
}

glm::ivec3 voxelAtPixel(const SliceFrame& f, int slice, glm::ivec2 p) {
  glm::ivec3 v(0);
  v[f.normalAxis] = slice;
  v[f.columnAxis] = f.columnFlip ? f.width - 1 - p.x : p.x;
  v[f.rowAxis] = f.rowFlip ? f.height - 1 - p.y : p.y;
  return v;
}

glm::vec2 pixelOfVoxel(const SliceFrame& f, glm::vec3 v) {
  const float c = v[f.columnAxis], r = v[f.rowAxis];
  return {(f.columnFlip ? float(f.width - 1) - c : c) + 0.5f, (f.rowFlip ? float(f.height - 1) - r : r) + 0.5f};
}

std::vector<uint8_t> sliceMask(const SliceFrame& f, const glm::ivec3& dims, int slice,
                               const std::vector<uint32_t>& voxels) {
  std::vector<uint8_t> mask(size_t(f.width) * size_t(f.height), 0);
  const int64_t row = dims.x, plane = int64_t(dims.x) * dims.y, total = plane * dims.z;
  for (const uint32_t index : voxels) {
    if (int64_t(index) >= total) continue;  // not of this grid
    // The coordinate across the plane first: one division rejects most voxels.
    const int64_t across = f.normalAxis == 2 ? index / plane : f.normalAxis == 1 ? (index / row) % dims.y : index % row;
    if (across != slice) continue;
    const int64_t rest = index % plane;
    const glm::ivec3 v(int(rest % row), int(rest / row), int(index / plane));
    const int x = f.columnFlip ? f.width - 1 - v[f.columnAxis] : v[f.columnAxis];
    const int y = f.rowFlip ? f.height - 1 - v[f.rowAxis] : v[f.rowAxis];
    mask[size_t(y) * size_t(f.width) + size_t(x)] = 1;
  }
  return mask;
}

namespace {

// The plane's grey values: pixel (x, y) reads voxel origin + x * dx + y * dy (linear indices).
template <class T>
void greyPlane(const uint8_t* bytes, int64_t origin, int64_t dx, int64_t dy, int width, int height,
               const WindowLevel& wl, uint8_t* rgba) {
  for (int y = 0; y < height; ++y) {
    int64_t at = origin + int64_t(y) * dy;
    uint8_t* p = rgba + 4 * size_t(y) * size_t(width);
    for (int x = 0; x < width; ++x, at += dx, p += 4) {
      T value;
      std::memcpy(&value, bytes + size_t(at) * sizeof(T), sizeof(T));
      p[0] = p[1] = p[2] = windowedGrey(double(value), wl);
      p[3] = 255;
    }
  }
}

}  // namespace

std::vector<uint8_t> renderSlice(const Volume& volume, const SliceFrame& f, int slice, const WindowLevel& wl,
                                 const std::vector<SliceOverlay>& overlays) {
  SEED_CHECK(f.width == volume.dims()[f.columnAxis] && f.height == volume.dims()[f.rowAxis]);
  slice = std::clamp(slice, 0, f.slices - 1);
  const size_t n = size_t(f.width) * size_t(f.height);
  std::vector<uint8_t> rgba(4 * n);
  const glm::ivec3 first = voxelAtPixel(f, slice, {0, 0});
  const int64_t origin = volume.index(first.x, first.y, first.z);
  const auto step = [&](glm::ivec2 pixel) {
    const glm::ivec3 v = voxelAtPixel(f, slice, pixel);
    return volume.index(v.x, v.y, v.z) - origin;
  };
  // Steps of one pixel right and down (a one-pixel-wide image never takes the first).
  const int64_t dx = f.width > 1 ? step({1, 0}) : 0, dy = f.height > 1 ? step({0, 1}) : 0;
  const uint8_t* bytes = volume.bytes().data();
  switch (volume.type()) {
    case ScalarType::U8:
      greyPlane<uint8_t>(bytes, origin, dx, dy, f.width, f.height, wl, rgba.data());
      break;
    case ScalarType::I16:
      greyPlane<int16_t>(bytes, origin, dx, dy, f.width, f.height, wl, rgba.data());
      break;
    case ScalarType::U16:
      greyPlane<uint16_t>(bytes, origin, dx, dy, f.width, f.height, wl, rgba.data());
      break;
    case ScalarType::F32:
      greyPlane<float>(bytes, origin, dx, dy, f.width, f.height, wl, rgba.data());
      break;
  }
  for (const SliceOverlay& o : overlays) {
    if (!o.voxels || o.voxels->empty()) continue;
    const std::vector<uint8_t> mask = sliceMask(f, volume.dims(), slice, *o.voxels);
    const float s = std::clamp(o.strength, 0.0f, 1.0f);
    const glm::vec3 tint = 255.0f * glm::clamp(o.tint, glm::vec3(0.0f), glm::vec3(1.0f));
    for (size_t i = 0; i < n; ++i) {
      if (!mask[i]) continue;
      for (int c = 0; c < 3; ++c)
        rgba[4 * i + size_t(c)] = uint8_t(std::lround((1.0f - s) * float(rgba[4 * i + size_t(c)]) + s * tint[c]));
    }
  }
  return rgba;
}

std::optional<SeedSection> seedOnSlice(const SliceFrame& f, const VolumeGeometry& g, const Seed& seed, int slice) {
  const double offsetMm = std::abs(double(seed.positionVoxel[f.normalAxis]) - slice) * g.spacingMm[f.normalAxis];
  const double r = seed.radiusMm;
  if (!(offsetMm <= r) || r <= 0) return std::nullopt;
  const double cut = std::sqrt(r * r - offsetMm * offsetMm);
  SeedSection s;
  s.centerPixel = pixelOfVoxel(f, seed.positionVoxel);
  s.radiusPixels = {float(cut / f.pixelWidthMm), float(cut / f.pixelHeightMm)};
  return s;
}

}  // namespace seed
