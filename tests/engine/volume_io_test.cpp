// SPDX-License-Identifier: MIT
#include "engine/io/volume_io.h"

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

void writeFile(const fs::path& file, const std::string& bytes) {
  std::ofstream out(file, std::ios::binary);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

std::string readFileBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

template <typename T>
std::string asBytes(const std::vector<T>& values) {
  return std::string(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
}

bool contains(const std::string& haystack, const std::string& needle) {
  return haystack.find(needle) != std::string::npos;
}

// A rotation about an oblique axis, so a transposed or dropped direction matrix is caught.
glm::dmat3 obliqueDirection() {
  const double c = std::cos(0.3), s = std::sin(0.3);
  const glm::dmat3 aboutZ(glm::dvec3(c, s, 0), glm::dvec3(-s, c, 0), glm::dvec3(0, 0, 1));
  const double c2 = std::cos(0.2), s2 = std::sin(0.2);
  const glm::dmat3 aboutX(glm::dvec3(1, 0, 0), glm::dvec3(0, c2, s2), glm::dvec3(0, -s2, c2));
  return aboutX * aboutZ;
}

VolumeGeometry testGeometry(glm::ivec3 dims) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = {0.75, 1.25, 2.5};
  g.originMm = {-10.5, 20.25, 3.0};
  g.direction = obliqueDirection();
  return g;
}

// Values that use the whole range of each type (sign bit, > 32767 for u16, NaN and tiny floats).
Volume makeVolume(ScalarType type, glm::ivec3 dims, const VolumeGeometry* geometry = nullptr) {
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

void expectGeometryNear(const VolumeGeometry& a, const VolumeGeometry& b, double tol) {
  EXPECT_EQ(a.dims, b.dims);
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(a.spacingMm[d], b.spacingMm[d], tol) << "spacing " << d;
    EXPECT_NEAR(a.originMm[d], b.originMm[d], tol * 10) << "origin " << d;
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a.direction[d][r], b.direction[d][r], tol) << d << "," << r;
  }
}

// Byte equality also proves NaN payloads and the sign of -0 survive.
void expectSameVoxels(const Volume& a, const Volume& b) {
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
void writeMha(const fs::path& file, const std::string& headerLines, const std::string& voxels) {
  writeFile(file, "ObjectType = Image\n" + headerLines + "ElementByteOrderMSB = False\n" + "ElementDataFile = LOCAL\n" +
                      voxels);
}

TEST_F(VolumeIo, RoundTripsEveryTypeThroughEveryItkFormat) {
  // NIfTI stores pixdim and the quaternion as float32: 1e-5 covers that rounding.
  for (const char* ext : {".nii", ".nii.gz", ".nrrd", ".mha"}) {
    for (ScalarType type : {ScalarType::U8, ScalarType::I16, ScalarType::U16, ScalarType::F32}) {
      SCOPED_TRACE(std::string(ext) + " " + scalarTypeName(type));
      const Volume v = makeVolume(type, {7, 5, 4});
      const fs::path file = path(std::string("v_") + scalarTypeName(type) + ext);
      const Status written = writeVolume(v, file);
      ASSERT_TRUE(written.ok()) << written.error().message();
      Result<Volume> back = readVolume(file);
      ASSERT_TRUE(back.ok()) << back.error().message();
      expectGeometryNear(back->geometry(), v.geometry(), 1e-5);
      expectSameVoxels(*back, v);
      EXPECT_EQ(back->nonFiniteCount(), v.nonFiniteCount());
    }
  }
  // Only the targets remain: temporary names were renamed away.
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 16);
}

TEST_F(VolumeIo, NanVoxelsSurviveInFloatFiles) {
  const Volume v = makeVolume(ScalarType::F32, {9, 4, 3});
  ASSERT_GT(v.nonFiniteCount(), 0);
  ASSERT_TRUE(writeVolume(v, path("nan.nii.gz")).ok());
  Result<Volume> back = readVolume(path("nan.nii.gz"));
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_TRUE(std::isnan(back->at(3)));
  EXPECT_FALSE(std::isnan(back->at(4)));
  EXPECT_EQ(back->nonFiniteCount(), v.nonFiniteCount());
  EXPECT_EQ(back->minValue(), v.minValue());
  EXPECT_EQ(back->maxValue(), v.maxValue());
}

TEST_F(VolumeIo, DenRoundTripAndHeaderLayout) {
  const Volume v = makeVolume(ScalarType::U8, {6, 5, 3});
  ASSERT_TRUE(writeVolume(v, path("a.den")).ok());
  const std::string raw = readFileBytes(path("a.den"));
  ASSERT_EQ(raw.size(), 62u + 90u);
  int16_t version, mapLen[3];
  int32_t mapLength;
  std::memcpy(&version, raw.data(), 2);
  std::memcpy(mapLen, raw.data() + 50, 6);
  std::memcpy(&mapLength, raw.data() + 58, 4);
  EXPECT_EQ(version, 1);
  EXPECT_EQ(mapLen[0], 6);
  EXPECT_EQ(mapLen[1], 5);
  EXPECT_EQ(mapLen[2], 3);
  EXPECT_EQ(mapLength, 90);
  Result<Volume> back = readVolume(path("a.den"));
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(back->dims(), glm::ivec3(6, 5, 3));
  EXPECT_EQ(back->spacingMm(), glm::dvec3(1.0));
  expectSameVoxels(*back, v);

  const Status wrongType = writeVolume(makeVolume(ScalarType::I16, {2, 2, 2}), path("b.den"));
  ASSERT_FALSE(wrongType.ok());
  EXPECT_EQ(wrongType.error().field, "type");
  EXPECT_FALSE(fs::exists(path("b.den")));
}

// A header written on a big-endian machine: map_version reads 0x0100, every field is swapped.
TEST_F(VolumeIo, DenByteSwappedHeaderIsSwapped) {
  std::string header(62, '\0');
  auto putBe16 = [&](int field, int v) {
    header[2 * field] = char((v >> 8) & 0xff);
    header[2 * field + 1] = char(v & 0xff);
  };
  putBe16(0, 1);
  putBe16(25, 3);
  putBe16(26, 2);
  putBe16(27, 2);
  header[58] = 0, header[59] = 0, header[60] = 0, header[61] = 12;
  writeFile(path("be.den"), header + std::string("ABCDEFGHIJKL"));
  Result<Volume> v = readVolume(path("be.den"));
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->dims(), glm::ivec3(3, 2, 2));
  EXPECT_EQ(v->at(1, 0, 0), 'B');
  EXPECT_EQ(v->at(2, 1, 1), 'L');
}

TEST_F(VolumeIo, DenBadInputsNameTheField) {
  const Volume v = makeVolume(ScalarType::U8, {10, 10, 10});
  ASSERT_TRUE(writeVolume(v, path("good.den")).ok());
  const std::string good = readFileBytes(path("good.den"));

  writeFile(path("cut.den"), good.substr(0, 62 + 400));
  Result<Volume> cut = readVolume(path("cut.den"));
  ASSERT_FALSE(cut.ok());
  EXPECT_EQ(cut.error().file, path("cut.den").string());
  EXPECT_EQ(cut.error().field, "voxels");
  EXPECT_TRUE(contains(cut.error().reason, "truncated")) << cut.error().reason;
  EXPECT_TRUE(contains(cut.error().reason, "1000")) << cut.error().reason;
  EXPECT_TRUE(contains(cut.error().reason, "400")) << cut.error().reason;

  writeFile(path("short.den"), good.substr(0, 30));
  Result<Volume> shortHeader = readVolume(path("short.den"));
  ASSERT_FALSE(shortHeader.ok());
  EXPECT_EQ(shortHeader.error().field, "header");

  std::string magic = good;
  magic[0] = 7;
  writeFile(path("magic.den"), magic);
  Result<Volume> badMagic = readVolume(path("magic.den"));
  ASSERT_FALSE(badMagic.ok());
  EXPECT_EQ(badMagic.error().field, "map_version");
  EXPECT_TRUE(contains(badMagic.error().reason, "got 7")) << badMagic.error().reason;

  std::string length = good;
  length[58] = char(0xe9);  // map_length 1001 instead of 1000
  writeFile(path("length.den"), length);
  Result<Volume> badLength = readVolume(path("length.den"));
  ASSERT_FALSE(badLength.ok());
  EXPECT_EQ(badLength.error().field, "map_length");

  std::string zero = good;
  zero[50] = 0;  // map_len[0] = 0
  writeFile(path("zero.den"), zero);
  Result<Volume> zeroDim = readVolume(path("zero.den"));
  ASSERT_FALSE(zeroDim.ok());
  EXPECT_EQ(zeroDim.error().field, "map_len[0]");

  Result<Volume> overBudget = readVolume(path("good.den"), ReadOptions{999});
  ASSERT_FALSE(overBudget.ok());
  EXPECT_EQ(overBudget.error().field, "dims");
  EXPECT_TRUE(contains(overBudget.error().reason, "1000 bytes")) << overBudget.error().reason;
  EXPECT_TRUE(contains(overBudget.error().reason, "999 bytes")) << overBudget.error().reason;
}

TEST_F(VolumeIo, RawLittleEndianWithHeader) {
  std::vector<uint16_t> values(4 * 3 * 2);
  for (size_t i = 0; i < values.size(); ++i) values[i] = uint16_t(1000 * i + 7);
  writeFile(path("a.raw"), std::string(10, 'H') + asBytes(values));
  RawSpec spec;
  spec.dims = {4, 3, 2};
  spec.type = ScalarType::U16;
  spec.spacingMm = {0.5, 0.5, 3.0};
  spec.headerBytes = 10;
  Result<Volume> v = readRawVolume(path("a.raw"), spec);
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->dims(), glm::ivec3(4, 3, 2));
  EXPECT_EQ(v->spacingMm(), glm::dvec3(0.5, 0.5, 3.0));
  EXPECT_EQ(v->type(), ScalarType::U16);
  for (int i = 0; i < 24; ++i) EXPECT_EQ(v->at(i), 1000.0 * i + 7) << i;
}

TEST_F(VolumeIo, RawBigEndianIsSwapped) {
  // Big-endian int16 -2, 300 and float32 1.5, -0.25 written byte by byte.
  writeFile(path("i16.raw"), std::string("\xff\xfe\x01\x2c", 4));
  RawSpec spec;
  spec.dims = {2, 1, 1};
  spec.type = ScalarType::I16;
  spec.bigEndian = true;
  Result<Volume> i16 = readRawVolume(path("i16.raw"), spec);
  ASSERT_TRUE(i16.ok()) << i16.error().message();
  EXPECT_EQ(i16->at(0), -2.0);
  EXPECT_EQ(i16->at(1), 300.0);
  spec.bigEndian = false;
  Result<Volume> little = readRawVolume(path("i16.raw"), spec);
  ASSERT_TRUE(little.ok());
  EXPECT_EQ(little->at(0), double(int16_t(0xfeff)));

  writeFile(path("f32.raw"), std::string("\x3f\xc0\x00\x00\xbe\x80\x00\x00", 8));
  spec.type = ScalarType::F32;
  spec.bigEndian = true;
  Result<Volume> f32 = readRawVolume(path("f32.raw"), spec);
  ASSERT_TRUE(f32.ok()) << f32.error().message();
  EXPECT_EQ(f32->at(0), 1.5);
  EXPECT_EQ(f32->at(1), -0.25);
}

TEST_F(VolumeIo, RawBadInputsNameTheField) {
  writeFile(path("a.raw"), std::string(100, '\1'));
  RawSpec spec;
  spec.dims = {10, 10, 1};
  ASSERT_TRUE(readRawVolume(path("a.raw"), spec).ok());

  spec.dims = {10, 11, 1};
  Result<Volume> truncated = readRawVolume(path("a.raw"), spec);
  ASSERT_FALSE(truncated.ok());
  EXPECT_EQ(truncated.error().field, "voxels");
  EXPECT_TRUE(contains(truncated.error().reason, "truncated")) << truncated.error().reason;
  EXPECT_TRUE(contains(truncated.error().reason, "110")) << truncated.error().reason;
  EXPECT_TRUE(contains(truncated.error().reason, "has 100 bytes")) << truncated.error().reason;

  spec.dims = {9, 10, 1};
  Result<Volume> trailing = readRawVolume(path("a.raw"), spec);
  ASSERT_FALSE(trailing.ok());
  EXPECT_EQ(trailing.error().field, "voxels");
  EXPECT_TRUE(contains(trailing.error().reason, "10 trailing bytes")) << trailing.error().reason;

  spec.dims = {10, 10, 0};
  Result<Volume> zeroDim = readRawVolume(path("a.raw"), spec);
  ASSERT_FALSE(zeroDim.ok());
  EXPECT_EQ(zeroDim.error().field, "dims[2]");

  spec.dims = {10, 10, 1};
  spec.spacingMm = {1.0, -1.0, 1.0};
  Result<Volume> negative = readRawVolume(path("a.raw"), spec);
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.error().field, "spacing[1]");

  spec.spacingMm = {1.0, 1.0, 1.0};
  Result<Volume> budget = readRawVolume(path("a.raw"), spec, ReadOptions{50});
  ASSERT_FALSE(budget.ok());
  EXPECT_EQ(budget.error().field, "dims");

  Result<Volume> missing = readRawVolume(path("nope.raw"), spec);
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().reason, "no such file");
}

TEST_F(VolumeIo, MissingFileAndUnknownExtension) {
  Result<Volume> missing = readVolume(path("absent.nii.gz"));
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error(), (Error{path("absent.nii.gz").string(), "", "no such file"}));

  writeFile(path("data.xyz"), "hello");
  Result<Volume> unknown = readVolume(path("data.xyz"));
  ASSERT_FALSE(unknown.ok());
  EXPECT_EQ(unknown.error().file, path("data.xyz").string());
  EXPECT_TRUE(contains(unknown.error().reason, "unknown volume format '.xyz'")) << unknown.error().reason;

  const Status badWrite = writeVolume(makeVolume(ScalarType::U8, {2, 2, 2}), path("out.xyz"));
  ASSERT_FALSE(badWrite.ok());
  EXPECT_TRUE(contains(badWrite.error().reason, ".xyz")) << badWrite.error().reason;
  const Status noDir = writeVolume(makeVolume(ScalarType::U8, {2, 2, 2}), path("no/such/dir/a.nii"));
  EXPECT_FALSE(noDir.ok());
}

TEST_F(VolumeIo, AliasesResolveToDebianPaths) {
  EXPECT_EQ(resolveAlias("ch2"), fs::path("/usr/share/mricron/templates/ch2.nii.gz"));
  EXPECT_EQ(resolveAlias("brainsmall"), fs::path("/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"));
  EXPECT_EQ(resolveAlias("nonesuch"), fs::path());
}

TEST_F(VolumeIo, Ch2LoadsWithItsKnownGeometry) {
  const fs::path file = resolveAlias("ch2");
  if (!fs::exists(file)) GTEST_SKIP() << file << " missing (Debian package mricron-data)";
  Result<Volume> v = readVolume(file);
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->dims(), glm::ivec3(181, 217, 181));
  for (int d = 0; d < 3; ++d) EXPECT_NEAR(v->spacingMm()[d], 1.0, 1e-6);
  EXPECT_GT(v->maxValue(), v->minValue());
  EXPECT_EQ(v->nonFiniteCount(), 0);
}

TEST_F(VolumeIo, BrainsmallMatchesARawReadOfItsVoxels) {
  const fs::path file = resolveAlias("brainsmall");
  if (!fs::exists(file)) GTEST_SKIP() << file << " missing (Debian package libvolpack1-dev)";
  Result<Volume> v = readVolume(file);
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->dims(), glm::ivec3(128, 128, 84));
  EXPECT_EQ(v->type(), ScalarType::U8);
  EXPECT_EQ(v->spacingMm(), glm::dvec3(1.0));
  // Oracle: the same bytes read as raw after the 62-byte header.
  RawSpec spec;
  spec.dims = {128, 128, 84};
  spec.headerBytes = 62;
  Result<Volume> raw = readRawVolume(file, spec);
  ASSERT_TRUE(raw.ok()) << raw.error().message();
  EXPECT_TRUE(v->bytes() == raw->bytes());
  EXPECT_GT(v->maxValue(), 0.0);
}

TEST_F(VolumeIo, DicomSeriesWrittenThenRead) {
  VolumeGeometry g;
  g.dims = {12, 10, 5};
  g.spacingMm = {0.8, 0.6, 2.5};
  g.originMm = {10.0, -5.0, 3.0};
  for (ScalarType type : {ScalarType::I16, ScalarType::U16, ScalarType::U8}) {
    SCOPED_TRACE(scalarTypeName(type));
    const Volume v = makeVolume(type, g.dims, &g);
    const fs::path dir = path(std::string("series_") + scalarTypeName(type) + ".dcmdir");
    const Status written = writeVolume(v, dir);
    ASSERT_TRUE(written.ok()) << written.error().message();
    EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 5);
    Result<Volume> back = readVolume(dir);
    ASSERT_TRUE(back.ok()) << back.error().message();
    // DICOM decimal strings carry ~16 significant digits; 1e-4 mm is far below any voxel.
    expectGeometryNear(back->geometry(), g, 1e-4);
    expectSameVoxels(*back, v);
  }
  const Status floats = writeVolume(makeVolume(ScalarType::F32, {2, 2, 2}), path("f.dcmdir"));
  ASSERT_FALSE(floats.ok());
  EXPECT_EQ(floats.error().field, "type");

  fs::create_directory(path("empty"));
  Result<Volume> empty = readVolume(path("empty"));
  ASSERT_FALSE(empty.ok());
  EXPECT_TRUE(contains(empty.error().reason, "no DICOM series")) << empty.error().reason;
}

TEST_F(VolumeIo, DicomElementClaimingMoreThanTheFileIsRefusedBeforeGdcm) {
  // Every file our writer makes passes the length walk (explicit VR, sequences, pixel data).
  const Volume v = makeVolume(ScalarType::I16, {6, 5, 3});
  const fs::path dir = path("good.dcmdir");
  ASSERT_TRUE(writeVolume(v, dir).ok());
  for (const auto& f : fs::directory_iterator(dir))
    EXPECT_FALSE(detail::checkDicomElementLengths(f.path()).has_value()) << f.path();

  // One slice gets an element claiming 512 MiB, as fuzzing found (GDCM allocated it).
  const fs::path slice = dir / "slice_00001.dcm";
  std::string bytes;
  {
    std::ifstream in(slice, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::string pixelTag("\xe0\x7f\x10\x00", 4);
  const size_t at = bytes.rfind(pixelTag);
  ASSERT_NE(at, std::string::npos);
  // A private element (0019,1000) before the pixel data, length 0x20000000 (our writer's files
  // are implicit VR little endian: tag, then a 4-byte length).
  const std::string bad = std::string("\x19\x00\x00\x10", 4) + std::string("\x00\x00\x00\x20", 4);
  bytes.insert(at, bad);
  std::ofstream(slice, std::ios::binary | std::ios::trunc) << bytes;
  const auto e = detail::checkDicomElementLengths(slice);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->file, slice.string());
  EXPECT_TRUE(contains(e->reason, "element (0019,1000)")) << e->reason;
  EXPECT_TRUE(contains(e->reason, "claims 536870912 bytes")) << e->reason;
  Result<Volume> r = readVolume(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, slice.string());

  // Implicit VR without a preamble: the same claim is found.
  std::string implicit("\x08\x00\x16\x00", 4);
  implicit += std::string("\x04\x00\x00\x00", 4) + std::string("1.2\0", 4);
  implicit += std::string("\x10\x00\x10\x00", 4) + std::string("\xff\xff\xff\x0f", 4) + "DOE^J";
  std::ofstream(path("implicit.dcm"), std::ios::binary) << implicit;
  const auto ie = detail::checkDicomElementLengths(path("implicit.dcm"));
  ASSERT_TRUE(ie.has_value());
  EXPECT_TRUE(contains(ie->reason, "element (0010,0010)")) << ie->reason;

  // Explicit VR little endian behind a preamble, the common encoding of scanners' files.
  std::string expl(128, '\0');
  expl += "DICM";
  expl += std::string("\x02\x00\x10\x00UI\x14\x00", 8) + std::string("1.2.840.10008.1.2.1\0", 20);
  expl += std::string("\x10\x00\x10\x00PN\x04\x00", 8) + "DOE^";
  std::ofstream(path("explicit_ok.dcm"), std::ios::binary) << expl;
  EXPECT_FALSE(detail::checkDicomElementLengths(path("explicit_ok.dcm")).has_value());
  expl += std::string("\x19\x00\x00\x10OB\0\0", 8) + std::string("\x00\x00\x00\x20", 4) + "tiny";
  std::ofstream(path("explicit_bad.dcm"), std::ios::binary) << expl;
  const auto ee = detail::checkDicomElementLengths(path("explicit_bad.dcm"));
  ASSERT_TRUE(ee.has_value());
  EXPECT_TRUE(contains(ee->reason, "element (0019,1000) at byte 172 claims 536870912 bytes")) << ee->reason;

  // Files that do not look like DICOM are left to GDCM.
  std::ofstream(path("README.txt")) << "not a DICOM file, though its bytes would claim huge lengths";
  EXPECT_FALSE(detail::checkDicomElementLengths(path("README.txt")).has_value());
}

TEST_F(VolumeIo, TruncatedNiftiIsAnErrorNotACrash) {
  const Volume v = makeVolume(ScalarType::F32, {40, 40, 40});
  for (const char* name : {"cut.nii.gz", "cut.nii"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(writeVolume(v, path(name)).ok());
    const std::string whole = readFileBytes(path(name));
    writeFile(path(name), whole.substr(0, whole.size() / 2));
    Result<Volume> cut = readVolume(path(name));
    ASSERT_FALSE(cut.ok());
    EXPECT_EQ(cut.error().file, path(name).string());
    EXPECT_EQ(cut.error().field, "voxels") << cut.error().message();
  }
  writeFile(path("garbage.nii"), std::string(400, 'x'));
  Result<Volume> garbage = readVolume(path("garbage.nii"));
  ASSERT_FALSE(garbage.ok());
  EXPECT_EQ(garbage.error().file, path("garbage.nii").string());
}

TEST_F(VolumeIo, ZeroAndNegativeSpacingAreRefused) {
  const std::string voxels(24, '\5');
  writeMha(path("zero.mha"), "NDims = 3\nDimSize = 4 3 2\nElementSpacing = 1 0 1\nElementType = MET_UCHAR\n", voxels);
  Result<Volume> zero = readVolume(path("zero.mha"));
  ASSERT_FALSE(zero.ok());
  EXPECT_EQ(zero.error().field, "spacing[1]");
  EXPECT_TRUE(contains(zero.error().reason, "got 0")) << zero.error().reason;

  writeMha(path("neg.mha"), "NDims = 3\nDimSize = 4 3 2\nElementSpacing = 1 1 -2\nElementType = MET_UCHAR\n", voxels);
  Result<Volume> negative = readVolume(path("neg.mha"));
  ASSERT_FALSE(negative.ok());
  EXPECT_EQ(negative.error().field, "spacing[2]");
  EXPECT_TRUE(contains(negative.error().reason, "got -2")) << negative.error().reason;

  // NIfTI: pixdim[1] is the float at byte 80 of the 348-byte header.
  ASSERT_TRUE(writeVolume(makeVolume(ScalarType::U8, {4, 3, 2}), path("good.nii")).ok());
  const std::string good = readFileBytes(path("good.nii"));
  for (float bad : {0.0f, -1.5f}) {
    SCOPED_TRACE(bad);
    std::string patched = good;
    std::memcpy(&patched[80], &bad, 4);
    writeFile(path("bad.nii"), patched);
    Result<Volume> v = readVolume(path("bad.nii"));
    ASSERT_FALSE(v.ok()) << "spacing read as " << v->spacingMm().x;
    EXPECT_EQ(v.error().field, "pixdim[1]");
  }
}

TEST_F(VolumeIo, MultiComponentAndComplexVoxelsAreRefused) {
  writeMha(path("rgb.mha"), "NDims = 3\nDimSize = 2 2 2\nElementNumberOfChannels = 3\nElementType = MET_UCHAR\n",
           std::string(24, '\1'));
  Result<Volume> rgb = readVolume(path("rgb.mha"));
  ASSERT_FALSE(rgb.ok());
  EXPECT_EQ(rgb.error().field, "pixel type");
  EXPECT_TRUE(contains(rgb.error().reason, "3 components")) << rgb.error().reason;

  // NIfTI datatype (int16 at byte 70) 32 = complex64, bitpix (byte 72) 64.
  ASSERT_TRUE(writeVolume(makeVolume(ScalarType::F32, {2, 2, 2}), path("f.nii")).ok());
  std::string complex = readFileBytes(path("f.nii"));
  const int16_t datatype = 32, bitpix = 64;
  std::memcpy(&complex[70], &datatype, 2);
  std::memcpy(&complex[72], &bitpix, 2);
  complex += std::string(32, '\0');
  writeFile(path("complex.nii"), complex);
  Result<Volume> c = readVolume(path("complex.nii"));
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().field, "pixel type") << c.error().message();
  EXPECT_TRUE(contains(c.error().reason, "complex")) << c.error().reason;
}

TEST_F(VolumeIo, MemoryBudgetIsCheckedBeforeAllocating) {
  // 1000^3 float voxels declared, 4 bytes present: only a header check can answer without 4 GB.
  writeMha(path("huge.mha"), "NDims = 3\nDimSize = 1000 1000 1000\nElementType = MET_FLOAT\n", std::string(4, '\0'));
  Result<Volume> huge = readVolume(path("huge.mha"), ReadOptions{1 << 20});
  ASSERT_FALSE(huge.ok());
  EXPECT_EQ(huge.error().field, "dims");
  EXPECT_TRUE(contains(huge.error().reason, "4000000000 bytes")) << huge.error().reason;
  EXPECT_TRUE(contains(huge.error().reason, "1048576 bytes")) << huge.error().reason;

  ASSERT_TRUE(writeVolume(makeVolume(ScalarType::I16, {10, 10, 10}), path("small.nrrd")).ok());
  EXPECT_FALSE(readVolume(path("small.nrrd"), ReadOptions{1999}).ok());
  EXPECT_TRUE(readVolume(path("small.nrrd"), ReadOptions{2000}).ok());
}

TEST_F(VolumeIo, OtherScalarTypesAreConverted) {
  struct Case {
    const char* metType;
    std::string bytes;
    ScalarType expected;
    std::vector<double> values;
  };
  const std::vector<int8_t> i8{-128, -1, 0, 127};
  const std::vector<int32_t> i32{-70000, 0, 5, 16777216};
  const std::vector<uint32_t> u32{0, 1, 4000000000u, 65536};
  const std::vector<double> f64{0.5, -1e30, 3.25, std::nan("")};
  const std::vector<Case> cases{
      {"MET_CHAR", asBytes(i8), ScalarType::I16, {-128, -1, 0, 127}},
      {"MET_INT", asBytes(i32), ScalarType::F32, {-70000, 0, 5, 16777216}},
      {"MET_UINT", asBytes(u32), ScalarType::F32, {0, 1, double(float(4000000000u)), 65536}},
      {"MET_DOUBLE", asBytes(f64), ScalarType::F32, {0.5, double(float(-1e30)), 3.25, std::nan("")}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.metType);
    writeMha(path("c.mha"), std::string("NDims = 3\nDimSize = 2 2 1\nElementType = ") + c.metType + "\n", c.bytes);
    Result<Volume> v = readVolume(path("c.mha"));
    ASSERT_TRUE(v.ok()) << v.error().message();
    EXPECT_EQ(v->type(), c.expected);
    for (int i = 0; i < 4; ++i) {
      if (std::isnan(c.values[i]))
        EXPECT_TRUE(std::isnan(v->at(i)));
      else
        EXPECT_EQ(v->at(i), c.values[i]) << i;
    }
  }
}

TEST_F(VolumeIo, TwoDimensionalImageBecomesOneSlice) {
  writeMha(path("flat.mha"), "NDims = 2\nDimSize = 3 2\nElementSpacing = 0.5 0.25\nElementType = MET_USHORT\n",
           asBytes(std::vector<uint16_t>{1, 2, 3, 4, 5, 60000}));
  Result<Volume> v = readVolume(path("flat.mha"));
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->dims(), glm::ivec3(3, 2, 1));
  EXPECT_EQ(v->spacingMm(), glm::dvec3(0.5, 0.25, 1.0));
  EXPECT_EQ(v->at(2, 1, 0), 60000.0);

  writeMha(path("4d.mha"), "NDims = 4\nDimSize = 2 2 1 2\nElementType = MET_UCHAR\n", std::string(8, '\0'));
  Result<Volume> fourD = readVolume(path("4d.mha"));
  ASSERT_FALSE(fourD.ok());
  EXPECT_EQ(fourD.error().field, "dim[4]");
}

TEST_F(VolumeIo, TruncatedNrrdAndMetaImageAreErrors) {
  const Volume v = makeVolume(ScalarType::I16, {20, 20, 20});
  for (const char* name : {"cut.nrrd", "cut.mha"}) {
    SCOPED_TRACE(name);
    ASSERT_TRUE(writeVolume(v, path(name)).ok());
    const std::string whole = readFileBytes(path(name));
    writeFile(path(name), whole.substr(0, whole.size() - 1000));
    Result<Volume> cut = readVolume(path(name));
    ASSERT_FALSE(cut.ok());
    EXPECT_EQ(cut.error().file, path(name).string());
    EXPECT_EQ(cut.error().field, "voxels") << cut.error().message();
  }
  // Detached header: the data file is one voxel short.
  writeFile(path("d.mhd"),
            "ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementType = MET_SHORT\n"
            "ElementDataFile = d.raw\n");
  writeFile(path("d.raw"), std::string(14, '\0'));
  Result<Volume> detached = readVolume(path("d.mhd"));
  ASSERT_FALSE(detached.ok());
  EXPECT_EQ(detached.error().field, "voxels");
  EXPECT_TRUE(contains(detached.error().reason, "16 voxel bytes")) << detached.error().reason;
  writeFile(path("d.raw"), std::string(16, '\0'));
  EXPECT_TRUE(readVolume(path("d.mhd")).ok());
}

TEST_F(VolumeIo, DetachedNrrdHeaderReads) {
  writeFile(path("d.nhdr"),
            "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nspacings: 0.5 0.5 2\n"
            "endian: big\nencoding: raw\ndata file: d.raw\n\n");
  writeFile(path("d.raw"), std::string("\x00\x01\x00\x02\x00\x03\x00\x04\x00\x05\x00\x06\x00\x07\xff\xff", 16));
  Result<Volume> v = readVolume(path("d.nhdr"));
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->type(), ScalarType::I16);
  EXPECT_EQ(v->spacingMm(), glm::dvec3(0.5, 0.5, 2.0));
  EXPECT_EQ(v->at(0), 1.0);
  EXPECT_EQ(v->at(1, 1, 1), -1.0);
}

TEST_F(VolumeIo, ConcurrentReadsRegisterFactoriesOnce) {
  const Volume v = makeVolume(ScalarType::U16, {8, 8, 8});
  ASSERT_TRUE(writeVolume(v, path("c.nrrd")).ok());
  ASSERT_TRUE(writeVolume(v, path("c.nii")).ok());
  std::vector<std::thread> threads;
  std::atomic<int> good{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      Result<Volume> r = readVolume(path(t % 2 ? "c.nrrd" : "c.nii"));
      if (r.ok() && r->bytes() == v.bytes()) good.fetch_add(1);
    });
  for (std::thread& t : threads) t.join();
  EXPECT_EQ(good.load(), 4);
}

TEST_F(VolumeIo, ReadsAreTimedOnTheRealData) {
  // Not an assert on time: reports the cost of loading each Debian data set.
  for (const char* alias : {"ch2", "brainsmall"}) {
    const fs::path file = resolveAlias(alias);
    if (!fs::exists(file)) continue;
    const auto start = std::chrono::steady_clock::now();
    Result<Volume> v = readVolume(file);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(v.ok()) << v.error().message();
    std::printf("[ timing ] %s: %s %dx%dx%d read in %.1f ms\n", alias, scalarTypeName(v->type()), v->dims().x,
                v->dims().y, v->dims().z, ms);
  }
}

}  // namespace
}  // namespace seed
