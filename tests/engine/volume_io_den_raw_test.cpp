// SPDX-License-Identifier: MIT
// VolPack .den and raw volumes: round trips, byte order, and bad inputs that name their field.
#include "engine/io/volume_io.h"

#include "tests/engine/volume_io_test_util.h"

namespace seed {
namespace {

// Its own suite name: the fixture's class is defined in each file's anonymous namespace.
class VolumeIoDenRaw : public VolumeIo {};

TEST_F(VolumeIoDenRaw, DenRoundTripAndHeaderLayout) {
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
TEST_F(VolumeIoDenRaw, DenByteSwappedHeaderIsSwapped) {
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

TEST_F(VolumeIoDenRaw, DenBadInputsNameTheField) {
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

TEST_F(VolumeIoDenRaw, RawLittleEndianWithHeader) {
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

TEST_F(VolumeIoDenRaw, RawBigEndianIsSwapped) {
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

TEST_F(VolumeIoDenRaw, RawBadInputsNameTheField) {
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

}  // namespace
}  // namespace seed
