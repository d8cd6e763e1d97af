// SPDX-License-Identifier: MIT
#include "engine/io/volume_frames.h"

#include <cmath>
#include <cstring>
#include <type_traits>

#include "engine/base/check.h"

namespace seed::detail {
namespace {

template <typename T>
void maxOf(const uint8_t* frame, uint8_t* acc, int64_t n) {
  for (int64_t i = 0; i < n; ++i) {
    T a, b;
    std::memcpy(&a, acc + i * sizeof(T), sizeof(T));
    std::memcpy(&b, frame + i * sizeof(T), sizeof(T));
    if constexpr (std::is_floating_point_v<T>) {
      a = std::fmax(a, b);  // a NaN loses to any number
    } else {
      a = b > a ? b : a;
    }
    std::memcpy(acc + i * sizeof(T), &a, sizeof(T));
  }
}

}  // namespace

std::optional<Error> checkFrameChoice(const std::string& name, int chosen, int64_t count) {
  if (chosen == kFrameMip || (chosen >= 0 && chosen < count)) return std::nullopt;
  if (count == 1)
    return Error{name, "frame",
                 "this file has one frame (a 3-D volume); frame " + std::to_string(chosen) + " does not exist"};
  return Error{name, "frame",
               "frame " + std::to_string(chosen) + " is out of range: the file has " + std::to_string(count) +
                   " frames (0 to " + std::to_string(count - 1) + ", or mip)"};
}

std::vector<uint8_t> pickFrame(std::vector<uint8_t> all, ScalarType type, int64_t frameVoxels, int count, int chosen) {
  const size_t frameBytes = size_t(frameVoxels) * scalarTypeBytes(type);
  SEED_CHECK_EQ(all.size(), frameBytes * size_t(count));
  if (count == 1) return all;
  if (chosen >= 0) {
    SEED_CHECK(chosen < count);
    return std::vector<uint8_t>(all.begin() + std::ptrdiff_t(frameBytes * size_t(chosen)),
                                all.begin() + std::ptrdiff_t(frameBytes * size_t(chosen + 1)));
  }
  SEED_CHECK_EQ(chosen, kFrameMip);
  std::vector<uint8_t> acc(all.begin(), all.begin() + std::ptrdiff_t(frameBytes));
  for (int f = 1; f < count; ++f) maxInto(type, all.data() + frameBytes * size_t(f), acc.data(), frameVoxels);
  return acc;
}

void maxInto(ScalarType type, const uint8_t* frame, uint8_t* acc, int64_t n) {
  switch (type) {
    case ScalarType::U8:
      return maxOf<uint8_t>(frame, acc, n);
    case ScalarType::I16:
      return maxOf<int16_t>(frame, acc, n);
    case ScalarType::U16:
      return maxOf<uint16_t>(frame, acc, n);
    case ScalarType::F32:
      return maxOf<float>(frame, acc, n);
  }
}

std::vector<uint8_t> framesFromInterleaved(const std::vector<uint8_t>& interleaved, ScalarType type,
                                           int64_t frameVoxels, int count) {
  const size_t width = scalarTypeBytes(type);
  SEED_CHECK_EQ(interleaved.size(), size_t(frameVoxels) * size_t(count) * width);
  std::vector<uint8_t> out(interleaved.size());
  for (int64_t v = 0; v < frameVoxels; ++v)
    for (int f = 0; f < count; ++f)
      std::memcpy(&out[(size_t(f) * size_t(frameVoxels) + size_t(v)) * width],
                  &interleaved[(size_t(v) * size_t(count) + size_t(f)) * width], width);
  return out;
}

std::string niftiTimeUnits(int32_t xyztUnits) {
  switch (xyztUnits & 0x38) {
    case 8:
      return "s";
    case 16:
      return "ms";
    case 24:
      return "us";
    case 32:
      return "Hz";
    case 40:
      return "ppm";
    case 48:
      return "rad/s";
    default:
      return "";
  }
}

}  // namespace seed::detail
