// SPDX-License-Identifier: MIT
// Inputs found by the fuzzers (tests/fuzz), each with the Error it must give. The same inputs,
// in the fuzzers' own format, are under tests/fuzz/regressions/.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "engine/io/volume_io.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

class FuzzRegression : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("seed_fuzz_regression_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write(const std::string& name, const std::string& bytes) const {
    const fs::path file = dir_ / name;
    std::ofstream out(file, std::ios::binary);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    return file;
  }
  fs::path dir_;
};

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The bytes of tests/fuzz/regressions/volume/NAME, in the fuzzer's format (byte 0 picks the
// extension in fuzz::kVolumeExtensions; the file follows).
std::string volumeRegression(const std::string& name) {
  std::ifstream in(fs::path(SEEDLINGS_SOURCE_DIR) / "tests/fuzz/regressions/volume" / name, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// fuzz_raw: dims 2^30 x 2^30 x 2^30 overflowed int64 in VolumeGeometry::voxelCount() (UBSan).
// The byte count now saturates and the budget refuses it.
TEST_F(FuzzRegression, RawDimsOverflowingInt64AreOverBudget) {
  RawSpec spec;
  spec.dims = {1 << 30, 1 << 30, 1 << 30};
  spec.type = ScalarType::F32;
  const fs::path file = write("huge.raw", std::string(8, '\0'));
  ReadOptions options;
  options.memoryBudgetBytes = 64ull << 20;
  Result<Volume> v = readRawVolume(file, spec, options);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().field, "dims") << v.error().message();
  EXPECT_TRUE(contains(v.error().reason, "over the memory budget")) << v.error().message();
}

// 2^21 x 2^21 x 2^22 voxels = 2^64: the unchecked product wrapped to 0, which passed the budget
// and, with an empty file, matched the "expected" size of 0 bytes.
TEST_F(FuzzRegression, RawDimsWrappingToZeroAreOverBudget) {
  RawSpec spec;
  spec.dims = {1 << 21, 1 << 21, 1 << 22};
  const fs::path file = write("empty.raw", "");
  Result<Volume> v = readRawVolume(file, spec);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().field, "dims") << v.error().message();
  EXPECT_TRUE(contains(v.error().reason, "2097152x2097152x4194304")) << v.error().message();
}

// fuzz_volume (MetaImage): the same 2^64-voxel header; teem refuses it for NRRD, MetaIO does not,
// so the check in the ITK reader's header validation is what stops it.
TEST_F(FuzzRegression, MetaImageDimsWrappingToZeroAreOverBudget) {
  const fs::path file = write("wrap.mha",
                              "ObjectType = Image\nNDims = 3\nDimSize = 2097152 2097152 4194304\n"
                              "ElementType = MET_UCHAR\nElementDataFile = LOCAL\nab");
  Result<Volume> v = readVolume(file);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().field, "dims") << v.error().message();
  EXPECT_TRUE(contains(v.error().reason, "over the memory budget")) << v.error().message();
}

// fuzz_volume (DICOM folder, byte 0 = 7). GDCM allocates an element's declared length while it
// scans a folder, before our code sees anything (libFuzzer's malloc limit caught both):
// - a 705-byte slice whose element (5474,7079) claims 540,876,901 bytes;
// - a slice whose meta group is not valid explicit VR, so GDCM re-reads it as implicit VR, where
//   (0002,0100) claims 3,744,945,664 bytes.
// The length walk now refuses the folder first. Inputs: tests/fuzz/regressions/volume/, byte 0
// dropped.
TEST_F(FuzzRegression, DicomElementsClaimingGigabytesAreRefusedBeforeGdcm) {
  const std::pair<const char*, const char*> cases[] = {
      {"dicom_element_claims_540mb", "element (5474,7079) at byte 626 claims 540876901 bytes"},
      {"dicom_meta_implicit_claims_3_7gb", "element (0002,0100) at byte 132 claims 3744945664 bytes"},
      // GDCM asserted (the process aborted) on these four: a meta group length past the end of
      // the file, an unknown VR ("WI") in the meta group, and files that end with their meta
      // (exactly, or two bytes later).
      {"dicom_meta_length_past_eof_gdcm_assert", "file meta group length 238 at byte 132 runs past the end"},
      {"dicom_meta_unknown_vr_gdcm_assert", "element (0002,0000) at byte 132 claims 281685 bytes"},
      {"dicom_meta_only_gdcm_assert", "file ends with its file meta group: no data set follows"},
      {"dicom_meta_then_two_bytes_gdcm_assert", "file ends with its file meta group: no data set follows"}};
  for (const auto& [name, reason] : cases) {
    SCOPED_TRACE(name);
    const std::string bytes = volumeRegression(name);
    ASSERT_GT(bytes.size(), 132u);
    ASSERT_EQ(bytes[0], 7);
    const fs::path series = dir_ / name;
    fs::create_directories(series);
    const fs::path slice = write(std::string(name) + "/in.dcm", bytes.substr(1));
    Result<Volume> v = readVolume(series);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().file, slice.string());
    EXPECT_TRUE(contains(v.error().reason, reason)) << v.error().message();
  }
}

// fuzz_volume (.nii.gz, byte 0 = 105): a gzip stream that is not NIfTI. ITK's reader factory asked
// every registered IO whether it could read the file, GDCM's among them, and GDCM parsed it as
// DICOM, allocating 1.6 GB on the way. Single files now go to the reader their extension names.
TEST_F(FuzzRegression, NiftiIsNeverProbedByGdcm) {
  const std::string bytes = volumeRegression("niigz_probed_by_gdcm_oom");
  ASSERT_GT(bytes.size(), 100u);
  ASSERT_EQ(bytes[0] % 8, 1);  // ".nii.gz" in fuzz::kVolumeExtensions
  const fs::path file = write("in.nii.gz", bytes.substr(1));
  Result<Volume> v = readVolume(file);
  ASSERT_FALSE(v.ok());
  EXPECT_TRUE(contains(v.error().reason, "not a readable NIfTI file")) << v.error().message();
}

// fuzz_volume (MetaImage): "NDims = 3666...6". MetaIO saturates it to 2^31 - 1 and loops over
// every axis: `seedlings-cli info` hung for minutes (libFuzzer's 10 s timeout). NDims is now
// checked before MetaIO reads the header.
TEST_F(FuzzRegression, MetaImageWithAHugeNDimsIsRefusedAtOnce) {
  const fs::path file = write("ndims.mha",
                              "ObjectType = Image\nNDims = 36666666666666666666666666\nDimSize = 2 2 2\n"
                              "ElementType = MET_UCHAR\nElementDataFile = LOCAL\nabcdefgh");
  const auto t0 = std::chrono::steady_clock::now();
  Result<Volume> v = readVolume(file);
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().field, "NDims") << v.error().message();
  EXPECT_LT(std::chrono::steady_clock::now() - t0, std::chrono::seconds(5));
  for (const char* bad : {"0", "17", "-3", "3.5", "x"}) {
    const fs::path f = write(std::string("ndims_") + bad + ".mha",
                             std::string("ObjectType = Image\nNDims = ") + bad +
                                 "\nDimSize = 2 2 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\nabcdefgh");
    Result<Volume> r = readVolume(f);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().field, "NDims") << bad << ": " << r.error().message();
  }
  // The shipped input, byte 0 dropped.
  const std::string bytes = volumeRegression("mha_ndims_huge_hangs_metaio");
  ASSERT_GT(bytes.size(), 1u);
  Result<Volume> shipped = readVolume(write("shipped.mha", bytes.substr(1)));
  ASSERT_FALSE(shipped.ok());
  EXPECT_EQ(shipped.error().field, "NDims");
}

// fuzz_volume (NIfTI): a NaN in srow_y. ITK's NIfTI reader hands the orientation to vnl's SVD,
// which aborts the process on non-finite input. Orientation fields are now checked first.
// The second input has the magic "n+2", which nifticlib reads as NIfTI-1 all the same.
TEST_F(FuzzRegression, NiftiWithNonFiniteOrientationIsRefusedBeforeItk) {
  for (const char* name : {"nii_nan_srow_aborts_vnl", "nii_wrong_magic_nan_srow_aborts_vnl"}) {
    SCOPED_TRACE(name);
    const std::string bytes = volumeRegression(name);
    ASSERT_GT(bytes.size(), 348u);
    ASSERT_EQ(bytes[0] % 8, 0);  // ".nii"
    Result<Volume> v = readVolume(write(std::string(name) + ".nii", bytes.substr(1)));
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().field, "srow_y[3]") << v.error().message();
    EXPECT_TRUE(contains(v.error().reason, "must be finite")) << v.error().message();
  }
}

// fuzz_volume (NIfTI): vox_offset -1.7e38 made the float-to-integer conversion of the data
// offset undefined (UBSan).
TEST_F(FuzzRegression, NiftiVoxOffsetOutOfRangeIsAnError) {
  const std::string bytes = volumeRegression("nii_vox_offset_out_of_range_ubsan");
  ASSERT_GT(bytes.size(), 348u);
  Result<Volume> v = readVolume(write("offset.nii", bytes.substr(1)));
  ASSERT_FALSE(v.ok());
  EXPECT_EQ(v.error().field, "vox_offset") << v.error().message();
}

// Crashes inside ITK that no check of ours stops yet: MetaIO divides by zero on one MetaImage
// header, GDCM asserts while re-reading a meta group as implicit VR. ITK's readers run in a
// child process, so each ends as an Error naming the signal and the caller carries on.
TEST_F(FuzzRegression, CrashesInsideItkEndAsErrors) {
  const std::tuple<const char*, const char*, const char*> cases[] = {
      {"mha_metaio_divides_by_zero", ".mha", "signal 8"}, {"dicom_compat_meta_gdcm_assert", ".dcm", "signal 6"}};
  for (const auto& [name, ext, signal] : cases) {
    SCOPED_TRACE(name);
    const std::string bytes = volumeRegression(name);
    ASSERT_GT(bytes.size(), 1u);
    fs::path input;
    if (std::string(ext) == ".dcm") {
      fs::create_directories(dir_ / name);
      write(std::string(name) + "/in.dcm", bytes.substr(1));
      input = dir_ / name;
    } else {
      input = write(std::string(name) + ext, bytes.substr(1));
    }
    Result<Volume> v = readVolume(input);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().file, input.string());
    EXPECT_TRUE(contains(v.error().reason, std::string("the reader crashed on this input (") + signal))
        << v.error().message();
  }
}

}  // namespace
}  // namespace seed
