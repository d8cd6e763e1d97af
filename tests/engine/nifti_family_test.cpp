// SPDX-License-Identifier: MIT
// NIfTI-2 (single and pair), NIfTI-1 pairs, ANALYZE 7.5 and 4-D NIfTI-1, written byte by byte
// here: analytic voxel values (v = i + 10 j + 100 k + 1000 frame), affines as nibabel gives
// them, frames, the time MIP, scaling, and hostile headers refused naming the field.
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/volume_io.h"
#include "engine/io/world_frame.h"
#include "engine/scene/dataset.h"
#include "engine/scene/session_json.h"
#include "tests/engine/nifti_bytes.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

using testing::Fields;
using testing::nifti1Header;
using testing::nifti2Header;
using testing::put;
using testing::voxels;

class NiftiFamily : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("seed_nifti_family_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path write(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir_ / name, std::ios::binary).write(bytes.data(), std::streamsize(bytes.size()));
    return dir_ / name;
  }
  fs::path single2(const Fields& f, const std::string& name = "v.nii") const {
    std::string b = nifti2Header(f);
    b.resize(size_t(f.voxOffset), '\0');
    return write(name, b + voxels(f));
  }
  void expectRefused(const fs::path& file, const std::string& field, const std::string& words,
                     const ReadOptions& options = {}) const {
    SCOPED_TRACE(file.filename().string());
    Result<Volume> v = readVolume(file, options);
    ASSERT_FALSE(v.ok()) << "read as " << v->dims().x << "x" << v->dims().y << "x" << v->dims().z;
    EXPECT_EQ(v.error().field, field) << v.error().message();
    EXPECT_NE(v.error().reason.find(words), std::string::npos) << v.error().message();
  }
  fs::path dir_;
};

void expectValues(const Volume& v, int frame) {
  for (int k = 0; k < v.dims().z; ++k)
    for (int j = 0; j < v.dims().y; ++j)
      for (int i = 0; i < v.dims().x; ++i)
        ASSERT_EQ(v.at(i, j, k), i + 10 * j + 100 * k + 1000 * frame) << i << "," << j << "," << k;
}

TEST_F(NiftiFamily, Nifti2SingleFileKeepsValuesAndTheSformAffine) {
  Fields f;
  Result<Volume> v = readVolume(single2(f));
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->dims(), glm::ivec3(4, 3, 2));
  EXPECT_EQ(v->type(), ScalarType::I16);
  expectValues(*v, 0);
  const glm::dmat4 a = rasFromVoxelAffine(v->geometry());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) EXPECT_DOUBLE_EQ(a[c][r], f.srow[4 * r + c]) << r << "," << c;
  EXPECT_EQ(v->geometry().frame, WorldFrame::Scanner);
  EXPECT_EQ(v->frames().count, 1);
}

TEST_F(NiftiFamily, FourDFramesTheTimeMipAndTheFourthAxis) {
  Fields f;
  f.dim[0] = 4, f.dim[4] = 3, f.pixdim[4] = 2.5;
  const fs::path file = single2(f, "bold.nii");
  for (int frame : {0, 2}) {
    ReadOptions o;
    o.frame = frame;
    Result<Volume> v = readVolume(file, o);
    ASSERT_TRUE(v.ok()) << v.error().message();
    expectValues(*v, frame);
    EXPECT_EQ(v->frames(), (FrameAxis{3, 2.5, "s", frame}));
  }
  ReadOptions mip;
  mip.frame = kFrameMip;
  Result<Volume> m = readVolume(file, mip);
  ASSERT_TRUE(m.ok()) << m.error().message();
  expectValues(*m, 2);  // values grow with the frame: the maximum is the last frame
  EXPECT_EQ(m->frames().chosen, kFrameMip);
  ReadOptions past;
  past.frame = 3;
  expectRefused(file, "frame", "the file has 3 frames (0 to 2, or mip)", past);
}

TEST_F(NiftiFamily, TimeMipIsTheMaximumOfEachVoxelOverFrames) {
  // Frame 1 holds the larger value on even voxels, frame 0 on odd ones.
  Fields f;
  f.dim[0] = 4, f.dim[4] = 2, f.datatype = 16, f.bitpix = 32;
  std::string b = nifti2Header(f);
  b.resize(544, '\0');
  std::vector<float> values(48);
  for (int i = 0; i < 24; ++i) values[size_t(i)] = float(i % 2 ? 50 + i : -i), values[size_t(24 + i)] = float(i);
  b.append(reinterpret_cast<const char*>(values.data()), values.size() * 4);
  ReadOptions mip;
  mip.frame = kFrameMip;
  Result<Volume> v = readVolume(write("mra.nii", b), mip);
  ASSERT_TRUE(v.ok()) << v.error().message();
  for (int i = 0; i < 24; ++i) EXPECT_EQ(v->at(i), std::max(values[size_t(i)], values[size_t(24 + i)])) << i;
}

TEST_F(NiftiFamily, ScaledVoxelsBecomeFloat) {
  Fields f;
  f.slope = 0.5, f.inter = 3;
  Result<Volume> v = readVolume(single2(f));
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_EQ(v->type(), ScalarType::F32);
  EXPECT_EQ(v->at(3, 2, 1), (3 + 20 + 100) * 0.5 + 3);
}

TEST_F(NiftiFamily, PairsReadFromEitherFile) {
  for (const std::string magic : {"ni1", "ni2"}) {
    Fields f;
    f.magic = magic, f.voxOffset = 0;
    const std::string header = magic == "ni1" ? nifti1Header(f) : nifti2Header(f);
    write(magic + ".hdr", header);
    write(magic + ".img", voxels(f));
    for (const std::string ext : {".hdr", ".img"}) {
      Result<Volume> v = readVolume(dir_ / (magic + ext));
      ASSERT_TRUE(v.ok()) << v.error().message();
      expectValues(*v, 0);
      EXPECT_DOUBLE_EQ(rasFromVoxelAffine(v->geometry())[3][1], 20.0);
    }
  }
}

TEST_F(NiftiFamily, AnalyzeUsesNibabelsDefaultOrientation) {
  // No orientation in ANALYZE: x flipped (LAS), centred on the grid, or at the SPM origin voxel.
  Fields f;
  f.magic = "", f.voxOffset = 0;
  write("a.hdr", nifti1Header(f));
  write("a.img", voxels(f));
  Result<Volume> v = readVolume(dir_ / "a.hdr");
  ASSERT_TRUE(v.ok()) << v.error().message();
  expectValues(*v, 0);
  EXPECT_EQ(axisCodes(v->geometry()), "LAS");
  const glm::dvec3 centre = rasFromVoxel(v->geometry(), glm::dvec3(1.5, 1.0, 0.5));
  EXPECT_NEAR(glm::length(centre), 0.0, 1e-9);
  EXPECT_EQ(v->geometry().frame, WorldFrame::Unknown);
  f.spmOrigin[0] = 2, f.spmOrigin[1] = 3, f.spmOrigin[2] = 1;  // 1-based voxel (1, 2, 0) at RAS 0
  write("a.hdr", nifti1Header(f));
  Result<Volume> spm = readVolume(dir_ / "a.hdr");
  ASSERT_TRUE(spm.ok()) << spm.error().message();
  EXPECT_NEAR(glm::length(rasFromVoxel(spm->geometry(), glm::dvec3(1, 2, 0))), 0.0, 1e-9);
}

TEST_F(NiftiFamily, FourDNifti1ThroughItkGivesFramesToo) {
  Fields f;
  f.magic = "n+1", f.voxOffset = 352, f.dim[0] = 4, f.dim[4] = 2, f.pixdim[4] = 0.5;
  f.xyzt = 2 + 16;  // ms
  std::string b = nifti1Header(f);
  b.resize(352, '\0');
  const fs::path file = write("bold1.nii", b + voxels(f));
  ReadOptions o;
  o.frame = 1;
  Result<Volume> v = readVolume(file, o);
  ASSERT_TRUE(v.ok()) << v.error().message();
  expectValues(*v, 1);
  EXPECT_EQ(v->frames(), (FrameAxis{2, 0.5, "ms", 1}));
  o.frame = 2;
  expectRefused(file, "frame", "out of range", o);
}

TEST_F(NiftiFamily, HostileNifti2HeadersAreRefusedNamingTheField) {
  auto with = [&](auto change) {
    Fields f;
    change(f);
    return single2(f, "hostile.nii");
  };
  expectRefused(with([](Fields& f) { f.dim[0] = 0; }), "dim[0]", "from 1 to 7");
  expectRefused(with([](Fields& f) { f.dim[0] = 9; }), "dim[0]", "from 1 to 7");
  expectRefused(with([](Fields& f) { f.dim[2] = -3; }), "dim[2]", ">= 1, got -3");
  expectRefused(with([](Fields& f) { f.dim[2] = 0; }), "dim[2]", ">= 1, got 0");
  {
    Fields f;
    f.dim[1] = int64_t(1) << 40;
    std::string b = nifti2Header(f);
    b.resize(544, '\0');
    expectRefused(write("huge.nii", b), "dim[1]", "dimension too large");
  }
  {
    Fields f;
    f.dim[3] = 50;  // the header claims more slices than the file holds
    std::string b = nifti2Header(f);
    b.resize(544, '\0');
    Fields small;
    expectRefused(write("short.nii", b + voxels(small)), "voxels", "file truncated");
  }
  expectRefused(with([](Fields& f) { f.dim[0] = 5, f.dim[5] = 3; }), "dim[5]", "at most 4 dimensions");
  expectRefused(with([](Fields& f) { f.pixdim[2] = 0; }), "pixdim[2]", "> 0 and finite");
  expectRefused(with([](Fields& f) { f.pixdim[1] = std::nan(""); }), "pixdim[1]", "> 0 and finite");
  expectRefused(with([](Fields& f) { f.srow[5] = INFINITY; }), "srow_y[1]", "must be finite");
  expectRefused(with([](Fields& f) { f.datatype = 32, f.bitpix = 64; }), "datatype", "complex64");
  expectRefused(with([](Fields& f) { f.datatype = 4, f.bitpix = 8; }), "bitpix", "must be 16");
  expectRefused(with([](Fields& f) { f.magic = "ni2"; }), "magic", "pair header");
}

TEST_F(NiftiFamily, PairsWithoutTheirImgOrWithHostileHeadersAreRefused) {
  Fields f;
  f.magic = "", f.voxOffset = 0;
  write("lone.hdr", nifti1Header(f));
  const Result<Volume> lone = readVolume(dir_ / "lone.hdr");
  ASSERT_FALSE(lone.ok());
  EXPECT_NE(lone.error().file.find("lone.img"), std::string::npos) << lone.error().message();
  EXPECT_NE(lone.error().reason.find("ANALYZE 7.5"), std::string::npos) << lone.error().message();
  f.dim[1] = -4;
  write("neg.hdr", nifti1Header(f));
  write("neg.img", std::string(48, '\0'));
  expectRefused(dir_ / "neg.hdr", "dim[1]", ">= 1, got -4");
  Fields big;
  big.magic = "", big.voxOffset = 0, big.dim[3] = 200;
  write("big.hdr", nifti1Header(big));
  write("big.img", voxels(Fields{}));
  expectRefused(dir_ / "big.hdr", "voxels", "file truncated");
  write("junk.hdr", std::string(348, 'x'));
  expectRefused(dir_ / "junk.hdr", "sizeof_hdr", "348 or 540");
}

TEST_F(NiftiFamily, FormatsWeDoNotReadAreNamed) {
  for (const auto& [name, format] : std::vector<std::pair<std::string, std::string>>{
           {"x+orig.HEAD", "AFNI"}, {"scan.PAR", "PAR/REC"}, {"brain.mgz", "MGH"}, {"pet.v", "ECAT"}}) {
    const fs::path file = write(name, "not really");
    const Result<Volume> v = readVolume(file);
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().reason.find(format), std::string::npos) << v.error().message();
  }
}

// MINC through ITK, on the files python3-nibabel ships (MINC 1 and 2 of one 4-D grid): the
// fourth axis as frames, MINC's RAS world, and the time MIP as the per-voxel maximum.
TEST_F(NiftiFamily, Minc4dFramesAndTheirMip) {
  const fs::path data = "/usr/lib/python3/dist-packages/nibabel/tests/data";
  if (!fs::exists(data / "minc1_4d.mnc")) GTEST_SKIP() << "python3-nibabel's test data missing";
  for (const char* name : {"minc1_4d.mnc", "minc2_4d.mnc"}) {
    SCOPED_TRACE(name);
    std::vector<Volume> frames;
    for (int f : {0, 1, kFrameMip}) {
      ReadOptions o;
      o.frame = f;
      Result<Volume> v = readVolume(data / name, o);
      ASSERT_TRUE(v.ok()) << v.error().message();
      frames.push_back(std::move(v).value());
    }
    const Volume& mip = frames[2];
    EXPECT_EQ(mip.dims(), glm::ivec3(20, 20, 10));
    EXPECT_EQ(mip.frames().count, 2);
    EXPECT_EQ(mip.frames().spacing, 1.0);  // the file's time step
    EXPECT_EQ(mip.spacingMm(), glm::dvec3(2.0));
    // x increases to the right from -20 mm, as MINC's xspace says (RAS, not LPS).
    EXPECT_NEAR(rasFromVoxel(mip.geometry(), glm::dvec3(0)).x, -20.0, 1e-9);
    EXPECT_EQ(axisCodes(mip.geometry()), "RAS");
    bool differ = false;
    for (int64_t i = 0; i < mip.geometry().voxelCount(); ++i) {
      ASSERT_EQ(mip.at(i), std::max(frames[0].at(i), frames[1].at(i))) << i;
      differ = differ || frames[0].at(i) != frames[1].at(i);
    }
    EXPECT_TRUE(differ) << "the two frames are the same: frame 1 was not read";
  }
}

// The session field: "frame" is N >= 0 or "mip", round-trips, and reaches the reader.
TEST_F(NiftiFamily, SessionFrameFieldIsValidatedAndRead) {
  Fields f;
  f.dim[0] = 4, f.dim[4] = 3;
  const fs::path file = single2(f, "bold.nii");
  Session s;
  s.dataset.source = file.string();
  for (int frame : {0, 2, kFrameMip}) {
    s.dataset.frame = frame;
    Result<Session> back = sessionFromJson(toJson(s), "s.json", false);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(back->dataset.frame, frame);
  }
  EXPECT_EQ(toJson(s)["dataset"]["frame"], "mip");
  for (const char* bad : {"-1", "1.5", "\"max\"", "true"}) {
    nlohmann::json j = toJson(s);
    j["dataset"]["frame"] = nlohmann::json::parse(bad);
    Result<Session> r = sessionFromJson(j, "s.json", false);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_EQ(r.error().field, "/dataset/frame") << r.error().message();
  }
  s.dataset.frame = 1;
  std::vector<std::string> notices;
  Result<std::shared_ptr<const Volume>> v = loadDataset(s.dataset, dir_, {}, &notices);
  ASSERT_TRUE(v.ok()) << v.error().message();
  expectValues(**v, 1);
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find("3 frames; read frame 1"), std::string::npos) << notices[0];
  Result<LoadedSession> opened = openSessionOrVolume(file.string(), {"/dataset/frame=\"mip\""});
  ASSERT_TRUE(opened.ok()) << opened.error().message();
  expectValues(*opened->volume, 2);
  EXPECT_EQ(opened->session.dataset.frame, kFrameMip);
}

}  // namespace
}  // namespace seed
