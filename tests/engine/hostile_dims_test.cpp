// SPDX-License-Identifier: MIT
// Zero, negative, absurd and too-long dimensions in every format, crafted here byte by byte:
// each is refused naming the header field, never read as a smaller (or bigger) volume.
#include <unistd.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/volume_io.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

class HostileDims : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("seed_hostile_dims_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path path(const std::string& name) const { return dir_ / name; }
  void write(const std::string& name, const std::string& bytes) const {
    std::ofstream(path(name), std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
  }
  std::string read(const std::string& name) const {
    std::ifstream in(path(name), std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
  // Reads `name` and expects an Error on `field` whose reason holds `words`.
  void expectRefused(const std::string& name, const std::string& field, const std::string& words) const {
    SCOPED_TRACE(name);
    Result<Volume> v = readVolume(path(name));
    ASSERT_FALSE(v.ok()) << "read as " << v->dims().x << "x" << v->dims().y << "x" << v->dims().z;
    EXPECT_EQ(v.error().file, path(name).string());
    EXPECT_EQ(v.error().field, field) << v.error().message();
    EXPECT_NE(v.error().reason.find(words), std::string::npos) << v.error().message();
  }
  fs::path dir_;
};

Volume smallVolume() {
  VolumeGeometry g;
  g.dims = {4, 3, 2};
  std::vector<uint8_t> bytes(24);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = uint8_t(i + 1);
  return Volume(g, ScalarType::U8, std::move(bytes), "small");
}

std::string withInt16(std::string bytes, size_t offset, int16_t v) {
  char b[2];
  std::memcpy(b, &v, 2);
  return bytes.replace(offset, 2, b, 2);  // (a memcpy into the short string: GCC 12 false -Wstringop-overflow)
}

TEST_F(HostileDims, Nifti) {
  ASSERT_TRUE(writeVolume(smallVolume(), path("good.nii")).ok());
  const std::string good = read("good.nii");
  ASSERT_TRUE(readVolume(path("good.nii")).ok());
  // dim[i] is the int16 at byte 40 + 2 i of the 348-byte header.
  write("dim0_zero.nii", withInt16(good, 40, 0));
  expectRefused("dim0_zero.nii", "dim[0]", "from 1 to 7, got 0");
  write("dim0_nine.nii", withInt16(good, 40, 9));
  expectRefused("dim0_nine.nii", "dim[0]", "got 9");
  write("dim1_zero.nii", withInt16(good, 42, 0));
  expectRefused("dim1_zero.nii", "dim[1]", ">= 1, got 0");
  write("dim2_negative.nii", withInt16(good, 44, -3));
  expectRefused("dim2_negative.nii", "dim[2]", ">= 1, got -3");
  write("dim3_beyond_data.nii", withInt16(good, 46, 20000));
  expectRefused("dim3_beyond_data.nii", "voxels", "truncated");
}

TEST_F(HostileDims, Nrrd) {
  const std::string data(24, '\7');
  auto nrrd = [&](const std::string& dimension, const std::string& sizes) {
    return "NRRD0004\ntype: uchar\ndimension: " + dimension + "\nsizes: " + sizes +
           "\nencoding: raw\nendian: little\n\n" + data;
  };
  write("good.nrrd", nrrd("3", "4 3 2"));
  ASSERT_TRUE(readVolume(path("good.nrrd")).ok());
  write("zero.nrrd", nrrd("3", "4 0 2"));
  expectRefused("zero.nrrd", "sizes[1]", ">= 1, got 0");
  write("negative.nrrd", nrrd("3", "4 3 -2"));
  expectRefused("negative.nrrd", "sizes[2]", ">= 1, got -2");
  write("absurd.nrrd", nrrd("3", "4 3 99999999999999"));
  expectRefused("absurd.nrrd", "sizes[2]", "too large");
  write("count.nrrd", nrrd("3", "4 3"));
  expectRefused("count.nrrd", "sizes", "2 values");
  write("dimension.nrrd", nrrd("0", ""));
  expectRefused("dimension.nrrd", "dimension", "from 1 to 16, got '0'");
  write("beyond.nrrd", nrrd("3", "4 3 200"));
  expectRefused("beyond.nrrd", "voxels", "");
}

TEST_F(HostileDims, MetaImage) {
  const std::string data(24, '\7');
  auto mha = [&](const std::string& ndims, const std::string& dimSize) {
    return "ObjectType = Image\nNDims = " + ndims + "\nDimSize = " + dimSize +
           "\nElementType = MET_UCHAR\nElementByteOrderMSB = False\nElementDataFile = LOCAL\n" + data;
  };
  write("good.mha", mha("3", "4 3 2"));
  ASSERT_TRUE(readVolume(path("good.mha")).ok());
  write("zero.mha", mha("3", "0 3 2"));
  expectRefused("zero.mha", "DimSize[0]", ">= 1, got 0");
  write("negative.mha", mha("3", "4 -3 2"));
  expectRefused("negative.mha", "DimSize[1]", ">= 1, got -3");
  write("absurd.mha", mha("3", "4 3 4294967296"));
  expectRefused("absurd.mha", "DimSize[2]", "too large");
  write("word.mha", mha("3", "4 three 2"));
  expectRefused("word.mha", "DimSize[1]", "whole number");
  write("beyond.mha", mha("3", "4 3 200"));
  expectRefused("beyond.mha", "voxels", "truncated");
}

TEST_F(HostileDims, VolPackDen) {
  ASSERT_TRUE(writeVolume(smallVolume(), path("good.den")).ok());
  const std::string good = read("good.den");
  // map_len[0..2] are the int16 fields 25..27; map_length the int32 at byte 58.
  write("zero.den", withInt16(good, 50, 0));
  expectRefused("zero.den", "map_len[0]", ">= 1, got 0");
  write("negative.den", withInt16(good, 52, -3));
  expectRefused("negative.den", "map_len[1]", ">= 1, got -3");
  std::string absurd = withInt16(withInt16(withInt16(good, 50, 32767), 52, 32767), 54, 32767);
  const int32_t length = 24;
  std::memcpy(&absurd[58], &length, 4);
  write("absurd.den", absurd);
  expectRefused("absurd.den", "map_length", "inconsistent");
  std::string beyond = withInt16(good, 54, 200);
  const int32_t claimed = 4 * 3 * 200;
  std::memcpy(&beyond[58], &claimed, 4);
  write("beyond.den", beyond);
  expectRefused("beyond.den", "voxels", "truncated");
}

TEST_F(HostileDims, Raw) {
  write("a.raw", std::string(24, '\1'));
  RawSpec spec;
  for (glm::ivec3 dims : {glm::ivec3(0, 3, 2), glm::ivec3(4, -3, 2)}) {
    spec.dims = dims;
    Result<Volume> v = readRawVolume(path("a.raw"), spec);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().field, dims.x == 0 ? "dims[0]" : "dims[1]");
  }
  spec.dims = {2147483647, 2147483647, 2147483647};  // the product overflows int64
  Result<Volume> absurd = readRawVolume(path("a.raw"), spec);
  ASSERT_FALSE(absurd.ok());
  EXPECT_EQ(absurd.error().field, "dims");
  spec.dims = {4, 3, 200};
  Result<Volume> beyond = readRawVolume(path("a.raw"), spec);
  ASSERT_FALSE(beyond.ok());
  EXPECT_EQ(beyond.error().field, "voxels");
}

// A US element's offset: the tag (group, element), then "US" and a 2-byte length (explicit VR)
// or a 4-byte length 2 (implicit VR); the value follows at offset + 8 either way.
size_t findUs(const std::string& bytes, uint16_t group, uint16_t element) {
  const std::string tag{char(group & 0xff), char(group >> 8), char(element & 0xff), char(element >> 8)};
  const size_t at = bytes.find(tag + "US" + std::string("\x02\x00", 2));
  return at != std::string::npos ? at : bytes.find(tag + std::string("\x02\x00\x00\x00", 4));
}

TEST_F(HostileDims, Dicom) {
  ASSERT_TRUE(writeVolume(smallVolume(), path("good.dcmdir")).ok());
  ASSERT_TRUE(readVolume(path("good.dcmdir")).ok());
  struct Case {
    uint16_t element;  // (0028,0010) Rows, (0028,0011) Columns
    uint16_t value;
  };
  // The good folder with one US element of every slice set to `c.value`, read back.
  auto readPatched = [&](const std::string& name, const Case c) {
    const fs::path dir = path(name + std::to_string(c.element) + "_" + std::to_string(c.value) + ".dcmdir");
    fs::create_directories(dir);
    for (const auto& e : fs::directory_iterator(path("good.dcmdir"))) {
      std::ifstream in(e.path(), std::ios::binary);
      std::string bytes(std::istreambuf_iterator<char>(in), {});
      const size_t at = findUs(bytes, 0x0028, c.element);
      EXPECT_NE(at, std::string::npos);
      if (at != std::string::npos) std::memcpy(&bytes[at + 8], &c.value, 2);
      std::ofstream(dir / e.path().filename(), std::ios::binary) << bytes;
    }
    Result<Volume> v = readVolume(dir);
    EXPECT_FALSE(v.ok()) << "read as " << v->dims().x << "x" << v->dims().y << "x" << v->dims().z;
    if (!v.ok()) {
      EXPECT_EQ(v.error().file.rfind(dir.string(), 0), 0u) << v.error().message();
    }
    return v.ok() ? Error{"", "", ""} : v.error();
  };
  // Zero: GDCM's series scan skips such a slice, so the folder holds no series.
  for (const Case c : {Case{0x0010, 0}, Case{0x0011, 0}}) {
    SCOPED_TRACE(std::to_string(c.element) + " = " + std::to_string(c.value));
    EXPECT_EQ(readPatched("bad", c).reason, "directory holds no DICOM series");
  }
  // Rows or Columns beyond the pixel data (GDCM zero-padded 60000 rows of a 4x3 slice): refused,
  // naming the slice, the field and both sizes.
  for (const Case c : {Case{0x0010, 60000}, Case{0x0011, 9}}) {
    SCOPED_TRACE(std::to_string(c.element) + " = " + std::to_string(c.value));
    const Error e = readPatched("past", c);
    EXPECT_EQ(e.field, "Rows (0028,0010)") << e.message();
    EXPECT_NE(e.reason.find("bytes of pixel data; (7fe0,0010) holds"), std::string::npos) << e.message();
  }
}

}  // namespace
}  // namespace seed
