// SPDX-License-Identifier: MIT
#include "engine/io/volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>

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

bool VoxelBytes::operator==(const VoxelBytes& o) const {
  return size_ == o.size_ && (size_ == 0 || std::memcmp(data_, o.data_, size_) == 0);
}

Volume::Volume(VolumeGeometry geometry, ScalarType type, std::vector<uint8_t> bytes, std::string name)
    : geometry_(geometry), type_(type), owned_(std::move(bytes)), name_(std::move(name)) {
  data_ = owned_.data();
  size_ = owned_.size();
  SEED_CHECK(geometry_.dims.x >= 1 && geometry_.dims.y >= 1 && geometry_.dims.z >= 1);
  SEED_CHECK_EQ(size_, size_t(geometry_.voxelCount()) * scalarTypeBytes(type_));
  computeStatistics();
}

Volume::Volume(VolumeGeometry geometry, ScalarType type, std::shared_ptr<const void> owner, const uint8_t* data,
               size_t size, std::string name)
    : geometry_(geometry), type_(type), shared_(std::move(owner)), data_(data), size_(size), name_(std::move(name)) {
  SEED_CHECK(geometry_.dims.x >= 1 && geometry_.dims.y >= 1 && geometry_.dims.z >= 1);
  SEED_CHECK_EQ(size_, size_t(geometry_.voxelCount()) * scalarTypeBytes(type_));
  computeStatistics();
}

Volume Volume::fromFloats(VolumeGeometry geometry, const std::vector<float>& values, std::string name) {
  std::vector<uint8_t> bytes(values.size() * sizeof(float));
  std::memcpy(bytes.data(), values.data(), bytes.size());
  return Volume(geometry, ScalarType::F32, std::move(bytes), std::move(name));
}

double Volume::at(int64_t i) const {
  const uint8_t* p = data_;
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

namespace {

template <typename T>
T load(const uint8_t* p, int64_t i) {
  T v;
  std::memcpy(&v, p + i * int64_t(sizeof(T)), sizeof(T));
  return v;
}

// Range over finite voxels and a 256-bin histogram, in the native type (one pass each).
template <typename T>
void statisticsOf(const uint8_t* p, int64_t n, double& lo, double& hi, int64_t& nonFinite, Histogram& h) {
  lo = std::numeric_limits<double>::infinity();
  hi = -lo;
  nonFinite = 0;
  T tlo = std::numeric_limits<T>::max(), thi = std::numeric_limits<T>::lowest();
  for (int64_t i = 0; i < n; ++i) {
    const T v = load<T>(p, i);
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) {
        ++nonFinite;
        continue;
      }
    }
    tlo = v < tlo ? v : tlo;
    thi = v > thi ? v : thi;
  }
  if (nonFinite < n) {
    lo = double(tlo);
    hi = double(thi);
  } else {
    lo = hi = 0;
  }
  h.minValue = lo;
  h.maxValue = hi;
  h.counts.assign(256, 0);
  const double scale = hi > lo ? 256.0 / (hi - lo) : 0.0;
  for (int64_t i = 0; i < n; ++i) {
    const double v = double(load<T>(p, i));
    if constexpr (std::is_floating_point_v<T>) {
      if (!std::isfinite(v)) continue;
    }
    const int b = std::min(255, int((v - lo) * scale));
    ++h.counts[size_t(b)];
  }
}

}  // namespace

void Volume::computeStatistics() {
  const int64_t n = geometry_.voxelCount();
  switch (type_) {
    case ScalarType::U8:
      return statisticsOf<uint8_t>(data_, n, min_, max_, nonFinite_, histogram_);
    case ScalarType::I16:
      return statisticsOf<int16_t>(data_, n, min_, max_, nonFinite_, histogram_);
    case ScalarType::U16:
      return statisticsOf<uint16_t>(data_, n, min_, max_, nonFinite_, histogram_);
    case ScalarType::F32:
      return statisticsOf<float>(data_, n, min_, max_, nonFinite_, histogram_);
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
