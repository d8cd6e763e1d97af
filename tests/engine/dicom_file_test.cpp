// SPDX-License-Identifier: MIT
// A single .dcm given (its series read from its folder, or that slice alone) and a DICOMDIR
// (GDCM's gdcmgendir writes it): each gives the same volume as the folder it indexes.
#include <unistd.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/volume_io.h"
#include "engine/scene/dataset.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

class DicomFile : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("seed_dicom_file_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  fs::path dir_;
};

// 5 slices of 4x3 uint16, value i + 10 j + 100 k + 1, 0.5 x 0.75 x 2 mm.
Volume slices() {
  VolumeGeometry g;
  g.dims = {4, 3, 5};
  g.spacingMm = {0.5, 0.75, 2.0};
  g.originMm = {10, -20, 30};
  std::vector<uint8_t> bytes(size_t(g.voxelCount()) * 2);
  for (int k = 0; k < 5; ++k)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 4; ++i) {
        const uint16_t v = uint16_t(i + 10 * j + 100 * k + 1);
        std::memcpy(&bytes[size_t((k * 3 + j) * 4 + i) * 2], &v, 2);
      }
  return Volume(g, ScalarType::U16, std::move(bytes), "slices");
}

void expectSame(const Volume& a, const Volume& b) {
  ASSERT_EQ(a.dims(), b.dims());
  EXPECT_EQ(a.bytes(), b.bytes());
  for (int d = 0; d < 3; ++d) {
    EXPECT_NEAR(a.spacingMm()[d], b.spacingMm()[d], 1e-6);
    EXPECT_NEAR(a.geometry().originMm[d], b.geometry().originMm[d], 1e-6);
  }
}

TEST_F(DicomFile, OneFileReadsTheSeriesOfItsFolderAndSaysSo) {
  const fs::path series = dir_ / "series";
  ASSERT_TRUE(writeDicomFolder(slices(), series).ok());
  Result<Volume> folder = readVolume(series);
  ASSERT_TRUE(folder.ok()) << folder.error().message();
  EXPECT_EQ(folder->dims(), glm::ivec3(4, 3, 5));
  Result<Volume> one = readVolume(series / "slice_00002.dcm");
  ASSERT_TRUE(one.ok()) << one.error().message();
  expectSame(*one, *folder);
  // The dataset layer names what it did, for the CLI's stderr and the GUI's status line.
  DatasetSpec spec;
  spec.source = (series / "slice_00002.dcm").string();
  std::vector<std::string> notices;
  ASSERT_TRUE(loadDataset(spec, dir_, {}, &notices).ok());
  ASSERT_EQ(notices.size(), 1u);
  EXPECT_NE(notices[0].find("read the series that holds it from its folder (5 slices)"), std::string::npos)
      << notices[0];
}

TEST_F(DicomFile, AFileAloneIsOneSlice) {
  const fs::path series = dir_ / "series";
  ASSERT_TRUE(writeDicomFolder(slices(), series).ok());
  fs::create_directories(dir_ / "alone");
  fs::copy_file(series / "slice_00003.dcm", dir_ / "alone" / "x.dcm");
  Result<Volume> one = readVolume(dir_ / "alone" / "x.dcm");
  ASSERT_TRUE(one.ok()) << one.error().message();
  EXPECT_EQ(one->dims(), glm::ivec3(4, 3, 1));
  EXPECT_EQ(one->at(2, 1, 0), 2 + 10 + 300 + 1);
}

TEST_F(DicomFile, DicomdirIsFollowedToItsSeries) {
  if (std::system("command -v gdcmgendir >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "gdcmgendir missing (libgdcm-tools: scripts/install-deps.sh --test)";
  // A DICOM medium: files named as ISO 9660 wants (8 upper-case characters, no extension),
  // explicit VR and with the patient/study IDs gdcmgendir requires, indexed by a DICOMDIR.
  const fs::path written = dir_ / "written", medium = dir_ / "medium";
  ASSERT_TRUE(writeDicomFolder(slices(), written).ok());
  fs::create_directories(medium);
  int n = 0;
  for (const auto& e : fs::directory_iterator(written)) {
    const fs::path to = medium / ("IM" + std::to_string(100000 + n++));
    const std::string fix = "gdcmconv --explicit '" + e.path().string() + "' '" + to.string() +
                            "' && gdcmanon --dumb --replace 0010,0020=P1 --replace 0020,0010=S1 --replace "
                            "0008,0050=A1 '" +
                            to.string() + "' '" + to.string() + "' >/dev/null 2>&1";
    ASSERT_EQ(std::system(fix.c_str()), 0) << fix;
  }
  const std::string gen = "cd '" + medium.string() + "' && gdcmgendir -i . -o DICOMDIR >/dev/null 2>&1";
  ASSERT_EQ(std::system(gen.c_str()), 0) << gen;
  Result<Volume> viaDir = readVolume(dir_ / "medium" / "DICOMDIR");
  ASSERT_TRUE(viaDir.ok()) << viaDir.error().message();
  Result<Volume> folder = readVolume(written);
  ASSERT_TRUE(folder.ok()) << folder.error().message();
  expectSame(*viaDir, *folder);
  // A missing referenced file is named.
  fs::remove(medium / "IM100002");
  Result<Volume> broken = readVolume(dir_ / "medium" / "DICOMDIR");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().file.find("IM100002"), std::string::npos) << broken.error().message();
}

}  // namespace
}  // namespace seed
