// SPDX-License-Identifier: MIT
// DICOM folders with several series, made at test time: two series written by writeDicomFolder
// (each its own series UID, description and modality) merged into one folder.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/volume_io.h"
#include "engine/scene/dataset.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

Volume ramp(glm::ivec3 dims, int16_t offset) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = {0.9, 0.9, 2.0};
  std::vector<uint8_t> bytes(size_t(g.voxelCount()) * 2);
  for (int64_t i = 0; i < g.voxelCount(); ++i) {
    const int16_t v = int16_t(offset + i % 97);
    std::memcpy(bytes.data() + 2 * i, &v, 2);
  }
  return Volume(g, ScalarType::I16, std::move(bytes), "ramp");
}

// A folder holding series "big" (10x8, 6 slices, MR) and "small" (6x5, 3 slices, CT).
class DicomSeriesTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("seed_dicom_series_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "mixed");
    struct Part {
      const char* name;
      Volume volume;
      DicomSeriesTags tags;
    };
    for (const Part& p : {Part{"big", ramp({10, 8, 6}, 100), {"T1 axial", "MR"}},
                          Part{"small", ramp({6, 5, 3}, -50), {"scout", "CT"}}}) {
      const fs::path dir = root_ / p.name;
      Status st = writeDicomFolder(p.volume, dir, p.tags);
      ASSERT_TRUE(st.ok()) << st.error().message();
      for (const auto& f : fs::directory_iterator(dir))
        fs::copy_file(f.path(), root_ / "mixed" / (std::string(p.name) + "_" + f.path().filename().string()));
    }
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path root_;
};
fs::path DicomSeriesTest::root_;

TEST_F(DicomSeriesTest, ListsEverySeriesLargestFirst) {
  Result<std::vector<DicomSeries>> all = listDicomSeries(root_ / "mixed");
  ASSERT_TRUE(all.ok()) << all.error().message();
  ASSERT_EQ(all->size(), 2u);
  const DicomSeries& big = (*all)[0];
  const DicomSeries& small = (*all)[1];
  EXPECT_EQ(big.description, "T1 axial");
  EXPECT_EQ(big.modality, "MR");
  EXPECT_EQ(big.slices, 6);
  EXPECT_EQ(big.dims, glm::ivec3(10, 8, 6));
  EXPECT_EQ(small.description, "scout");
  EXPECT_EQ(small.modality, "CT");
  EXPECT_EQ(small.slices, 3);
  EXPECT_EQ(small.dims, glm::ivec3(6, 5, 3));
  EXPECT_NE(big.uid, small.uid);
  EXPECT_EQ(big.uid.find_first_not_of("0123456789."), std::string::npos) << "a DICOM UID: " << big.uid;
  // One series alone is listed alike.
  Result<std::vector<DicomSeries>> one = listDicomSeries(root_ / "small");
  ASSERT_TRUE(one.ok());
  ASSERT_EQ(one->size(), 1u);
  EXPECT_EQ((*one)[0], small);
}

TEST_F(DicomSeriesTest, ReadsTheLargestByDefaultAndAnyByUid) {
  Result<std::vector<DicomSeries>> all = listDicomSeries(root_ / "mixed");
  ASSERT_TRUE(all.ok());
  Result<Volume> byDefault = readVolume(root_ / "mixed");
  ASSERT_TRUE(byDefault.ok()) << byDefault.error().message();
  EXPECT_EQ(byDefault->dims(), glm::ivec3(10, 8, 6));
  EXPECT_TRUE(byDefault->bytes() == ramp({10, 8, 6}, 100).bytes());
  ReadOptions pick;
  pick.dicomSeries = (*all)[1].uid;
  Result<Volume> small = readVolume(root_ / "mixed", pick);
  ASSERT_TRUE(small.ok()) << small.error().message();
  EXPECT_EQ(small->dims(), glm::ivec3(6, 5, 3));
  EXPECT_TRUE(small->bytes() == ramp({6, 5, 3}, -50).bytes());
  pick.dicomSeries = "1.2.3.4";
  Result<Volume> none = readVolume(root_ / "mixed", pick);
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().field, "series");
  EXPECT_NE(none.error().reason.find("no series \"1.2.3.4\""), std::string::npos) << none.error().reason;
  EXPECT_NE(none.error().reason.find((*all)[0].uid), std::string::npos) << "lists the ones there";
  EXPECT_NE(none.error().reason.find((*all)[1].uid), std::string::npos);
}

// The slices of "big" sorted by name (the writer numbers them along k).
std::vector<fs::path> slicesOf(const fs::path& dir) {
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(dir)) files.push_back(f.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST_F(DicomSeriesTest, AMissingMiddleSliceOrADuplicateIsRefusedNamingThePosition) {
  const fs::path dir = root_ / "gap";
  fs::remove_all(dir);
  fs::copy(root_ / "big", dir);
  std::vector<fs::path> files = slicesOf(dir);
  ASSERT_EQ(files.size(), 6u);
  fs::remove(files[3]);  // slices 2 and 4 now lie 4 mm apart, the others 2 mm
  Result<Volume> gap = readVolume(dir);
  ASSERT_FALSE(gap.ok()) << "loaded as " << gap->dims().z << " slices";
  EXPECT_EQ(gap.error().file, dir.string());
  EXPECT_EQ(gap.error().field, "Image Position (Patient) (0020,0032)");
  EXPECT_NE(gap.error().reason.find("lie 4 mm apart along the slice normal, the others 2 mm"), std::string::npos)
      << gap.error().reason;
  EXPECT_NE(gap.error().reason.find("a slice is missing"), std::string::npos) << gap.error().reason;
  // The end slices missing keep an even series: it reads, with 4 slices.
  fs::remove_all(dir);
  fs::copy(root_ / "big", dir);
  files = slicesOf(dir);
  fs::remove(files.front());
  fs::remove(files.back());
  Result<Volume> ends = readVolume(dir);
  ASSERT_TRUE(ends.ok()) << ends.error().message();
  EXPECT_EQ(ends->dims(), glm::ivec3(10, 8, 4));
  EXPECT_NEAR(ends->spacingMm().z, 2.0, 1e-6);
  fs::remove_all(dir);
}

TEST_F(DicomSeriesTest, AHalfTruncatedSliceIsRefused) {
  const fs::path dir = root_ / "truncated";
  fs::remove_all(dir);
  fs::copy(root_ / "big", dir);
  // A middle slice and an end slice: GDCM's scan drops the file either way; an end slice left no gap.
  for (const size_t at : {size_t(2), size_t(5)})
    for (const double kept : {0.2, 0.5, 0.8, 0.97}) {
      fs::remove_all(dir);
      fs::copy(root_ / "big", dir);
      const fs::path victim = slicesOf(dir)[at];
      fs::resize_file(victim, uintmax_t(double(fs::file_size(victim)) * kept));
      Result<Volume> v = readVolume(dir);
      ASSERT_FALSE(v.ok()) << "slice " << at << " cut to " << kept << ": loaded without it, " << v->dims().z
                           << " slices";
      EXPECT_EQ(v.error().file, victim.string()) << v.error().message();
      // Where the cut falls decides the reason: an element past the end (the length walk), no
      // parse, no series UID, or a file of the series that is no slice of it. Each names the file.
      EXPECT_FALSE(v.error().reason.empty());
    }
  fs::remove_all(dir);
}

TEST_F(DicomSeriesTest, DatasetNamesTheDefaultSeriesAndTakesTheSessionField) {
  DatasetSpec spec;
  spec.source = (root_ / "mixed").string();
  std::vector<std::string> notices;
  auto v = loadDataset(spec, fs::current_path(), {}, &notices);
  ASSERT_TRUE(v.ok()) << v.error().message();
  ASSERT_EQ(notices.size(), 1u);
  Result<std::vector<DicomSeries>> all = listDicomSeries(root_ / "mixed");
  ASSERT_TRUE(all.ok());
  EXPECT_NE(notices[0].find("2 DICOM series; reading the largest, " + (*all)[0].uid + " (\"T1 axial\", MR, 6 slices)"),
            std::string::npos)
      << notices[0];
  spec.series = (*all)[1].uid;
  notices.clear();
  v = loadDataset(spec, fs::current_path(), {}, &notices);
  ASSERT_TRUE(v.ok());
  EXPECT_EQ((*v)->dims(), glm::ivec3(6, 5, 3));
  EXPECT_TRUE(notices.empty()) << "a chosen series needs no notice";
  // One series: nothing to say.
  spec = DatasetSpec{};
  spec.source = (root_ / "big").string();
  ASSERT_TRUE(loadDataset(spec, fs::current_path(), {}, &notices).ok());
  EXPECT_TRUE(notices.empty());
  // The session field round-trips through --set on a volume path.
  Result<LoadedSession> ls =
      openSessionOrVolume((root_ / "mixed").string(), {"/dataset/series=\"" + (*all)[1].uid + "\""});
  ASSERT_TRUE(ls.ok()) << ls.error().message();
  EXPECT_EQ(ls->volume->dims(), glm::ivec3(6, 5, 3));
  EXPECT_EQ(ls->session.dataset.series, (*all)[1].uid);
  EXPECT_TRUE(ls->notices.empty());
}

}  // namespace
}  // namespace seed
