// SPDX-License-Identifier: MIT
#pragma once
// The fixture and helpers of the volume IO tests (volume_io_test.cpp, volume_io_den_raw_test.cpp).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <thread>
#include <vector>
#include "engine/io/volume_io.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

// Each test gets a fresh directory; fixtures are written at run time, never committed.
class VolumeIo : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("seed_volume_io_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);  // kept on failure for inspection
  }
  fs::path path(const std::string& name) const { return dir_ / name; }
  fs::path dir_;
};

inline void writeFile(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

inline std::string readFileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <typename T>
inline std::string asBytes(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

inline bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A rotation about an oblique axis, so a transposed or dropped direction matrix is caught.
inline glm::dmat3 obliqueDirection() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  const glm::dmat3 aboutZ(glm::dvec3(c, s, 0), glm::dvec3(-s, c, 0), glm::dvec3(0, 0, 1));
  const double c2 = std::cos(0.2), s2 = std::sin(0.2);
  const glm::dmat3 aboutX(glm::dvec3(1, 0, 0), glm::dvec3(0, c2, s2), glm::dvec3(0, -s2, c2));
  return aboutX * aboutZ;
}

inline VolumeGeometry testGeometry(glm::ivec3 dims) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = {0.75, 1.25, 2.5};
  g.originMm = {-10.5, 20.25, 3.0};
  g.direction = obliqueDirection();
  return g;
}

// Values that use the whole range of each type (sign bit, > 32767 for u16, NaN and tiny floats).
inline Volume makeVolume(ScalarType type, glm::ivec3 dims, const VolumeGeometry* geometry = nullptr) {
  const VolumeGeometry g = geometry ? *geometry : testGeometry(dims);
  const int64_t n = g.voxelCount();
  std::vector<uint8_t> bytes(size_t(n) * scalarTypeBytes(type));
  for (int64_t i = 0; i < n; ++i) {
    switch (type) {
      case ScalarType::U8:
        bytes[i] = uint8_t((i * 37 + 11) % 256);
        break;
      case ScalarType::I16: {
        const int16_t v = int16_t((i * 7919) % 65536 - 32768);
        std::memcpy(&bytes[2 * i], &v, 2);
        break;
      }
      case ScalarType::U16: {
        const uint16_t v = uint16_t((i * 4099 + 40000) % 65536);
        std::memcpy(&bytes[2 * i], &v, 2);
        break;
      }
      case ScalarType::F32: {
        float v = float(std::sin(double(i)) * 1e3 + 1e-7 * double(i));
        if (i % 17 == 3) v = std::numeric_limits<float>::quiet_NaN();
        std::memcpy(&bytes[4 * i], &v, 4);
        break;
      }
    }
  }
  return Volume(g, type, std::move(bytes), "test");
}

inline void expectGeometryNear(const VolumeGeometry& a, const VolumeGeometry& b, double tol) {
  EXPECT_EQ(a.dims, b.dims);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(a.spacingMm[d], b.spacingMm[d], tol) << "spacing " << d;
    EXPECT_NEAR(a.originMm[d], b.originMm[d], tol * 10) << "origin " << d;
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a.direction[d][r], b.direction[d][r], tol) << d << "," << r;
  }
}

// Byte equality also proves NaN payloads and the sign of -0 survive.
inline void expectSameVoxels(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.type(), b.type());
  ASSERT_EQ(a.bytes().size(), b.bytes().size());
  EXPECT_TRUE(a.bytes() == b.bytes());
  int64_t firstDiff = -1;
  for (int64_t i = 0; i < a.geometry().voxelCount() && firstDiff < 0; ++i) {
    const double x = a.at(i), y = b.at(i);
    if (!(x == y || (std::isnan(x) && std::isnan(y)))) firstDiff = i;
  }
  EXPECT_EQ(firstDiff, -1) << "first differing voxel";
}

// A MetaImage with the voxels inline: the header is text, so bad fields are easy to write.
inline void writeMha(const fs::path& file, const std::string& headerLines, const std::string& voxels) {
  writeFile(file, "ObjectType = Image\n" + headerLines + "ElementByteOrderMSB = False\n" + "ElementDataFile = LOCAL\n" +
                      voxels);
}

}  // namespace
}  // namespace seed
