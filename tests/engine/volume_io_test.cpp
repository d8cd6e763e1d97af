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

#include "tests/engine/volume_io_test_util.h"

namespace seed {
namespace {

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

  // A fourth axis is frames (engine/io/volume_frames.h); a fifth is refused.
  writeMha(path("4d.mha"), "NDims = 4\nDimSize = 2 2 1 2\nElementType = MET_UCHAR\n",
           std::string("\1\2\3\4\5\6\7\10", 8));
  ReadOptions second;
  second.frame = 1;
  Result<Volume> fourD = readVolume(path("4d.mha"), second);
  ASSERT_TRUE(fourD.ok()) << fourD.error().message();
  EXPECT_EQ(fourD->frames().count, 2);
  EXPECT_EQ(fourD->at(0, 0, 0), 5.0);
  writeMha(path("5d.mha"), "NDims = 5\nDimSize = 2 2 1 1 2\nElementType = MET_UCHAR\n", std::string(8, '\0'));
  Result<Volume> fiveD = readVolume(path("5d.mha"));
  ASSERT_FALSE(fiveD.ok());
  EXPECT_EQ(fiveD.error().field, "dim[5]");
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
