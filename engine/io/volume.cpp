// SPDX-License-Identifier: MIT
#include "engine/io/volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "engine/base/check.h"

namespace seed {

int64_t VolumeGeometry::voxelCount() const {
  if (dims.x < 1 || dims.y < 1 || dims.z < 1) return 0;
  int64_t n = dims.x;
  if (__builtin_mul_overflow(n, int64_t(dims.y), &n) || __builtin_mul_overflow(n, int64_t(dims.z), &n))
    return std::numeric_limits<int64_t>::max();
  return n;
}

uint64_t VolumeGeometry::byteCount(uint64_t bytesPerVoxel) const {
  uint64_t bytes;
  if (__builtin_mul_overflow(uint64_t(voxelCount()), bytesPerVoxel, &bytes))
    return std::numeric_limits<uint64_t>::max();
  return bytes;
}

const char* scalarTypeName(ScalarType t) {
  switch (t) {
    case ScalarType::U8:
      return "uint8";
    case ScalarType::I16:
      return "int16";
    case ScalarType::U16:
      return "uint16";
    case ScalarType::F32:
      return "float32";
  }
  return "?";
}

size_t scalarTypeBytes(ScalarType t) {
  switch (t) {
    case ScalarType::U8:
      return 1;
    case ScalarType::I16:
    case ScalarType::U16:
      return 2;
    case ScalarType::F32:
      return 4;
  }
  return 0;
}

Volume::Volume(VolumeGeometry geometry, ScalarType type, std::vector<uint8_t> bytes, std::string name)
    : geometry_(geometry), type_(type), bytes_(std::move(bytes)), name_(std::move(name)) {
  SEED_CHECK(geometry_.dims.x >= 1 && geometry_.dims.y >= 1 && geometry_.dims.z >= 1);
  SEED_CHECK_EQ(bytes_.size(), size_t(geometry_.voxelCount()) * scalarTypeBytes(type_));
  computeStatistics();
}

Volume Volume::fromFloats(VolumeGeometry geometry, const std::vector<float>& values, std::string name) {
  std::vector<uint8_t> bytes(values.size() * sizeof(float));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return Volume(geometry, ScalarType::F32, std::move(bytes), std::move(name));
}

double Volume::at(int64_t i) const {
  const uint8_t* p = bytes_.data();
  switch (type_) {
    case ScalarType::U8:
      return p[i];
    case ScalarType::I16: {
      int16_t v;
      std::memcpy(&v, p + 2 * i, 2);
      return v;
    }
    case ScalarType::U16: {
      uint16_t v;
      std::memcpy(&v, p + 2 * i, 2);
      return v;
    }
    case ScalarType::F32: {
      float v;
      std::memcpy(&v, p + 4 * i, 4);
      return v;
    }
  }
  return 0;
}

void Volume::computeStatistics() {
  const int64_t n = geometry_.voxelCount();
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  nonFinite_ = 0;
  for (int64_t i = 0; i < n; ++i) {
    const double v = at(i);
    if (!std::isfinite(v)) {
      ++nonFinite_;
      continue;
    }
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  if (nonFinite_ == n) lo = hi = 0;
  min_ = lo;
  max_ = hi;
  histogram_.minValue = lo;
  histogram_.maxValue = hi;
  histogram_.counts.assign(256, 0);
  const double scale = hi > lo ? 256.0 / (hi - lo) : 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const double v = at(i);
    if (!std::isfinite(v)) continue;
    const int b = std::min(255, int((v - lo) * scale));
    ++histogram_.counts[b];
  }
}

std::vector<float> Volume::toFloats() const {
  const int64_t n = geometry_.voxelCount();
  std::vector<float> out(n);
  for (int64_t i = 0; i < n; ++i) {
    const double v = at(i);
    out[i] = std::isfinite(v) ? float(v) : float(min_);
  }
  return out;
}

}  // namespace seed
