// SPDX-License-Identifier: MIT
#include "engine/io/file_kinds.h"

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace seed {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("seedlings_file_kinds_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(FileKinds, VolumeNamesAreTheReadersExtensions) {
  for (const char* name : {"a.nii", "a.NII.GZ", "b.hdr", "b.img", "b.img.gz", "c.nrrd", "c.nhdr", "d.mha", "d.mhd",
                           "e.mnc", "f.dcm", "g.den", "DICOMDIR", "dicomdir", "dir/x.nii.gz"})
    EXPECT_TRUE(isVolumeFileName(name)) << name;
  for (const char* name : {"a.json", "a.png", "a.nii.bak", "a.mgz", ".nii", "nii", "a.dcm.gz", "", "a.PAR"})
    EXPECT_FALSE(isVolumeFileName(name)) << name;
  EXPECT_TRUE(isSessionFileName("s.JSON"));
  EXPECT_FALSE(isSessionFileName("s.json.txt"));
  EXPECT_TRUE(isMaskFileName("m.nii.gz"));
  EXPECT_TRUE(isMaskFileName("m.nrrd"));
  EXPECT_FALSE(isMaskFileName("m.den")) << "u8 .den has no affine: not offered for masks";
  EXPECT_FALSE(isMaskFileName("m.png"));
}

TEST(FileKinds, DicomFoldersAreSniffedByPreambleOrName) {
  const fs::path d = freshDir("dicom");
  EXPECT_FALSE(looksLikeDicomFolder(d)) << "empty";
  std::ofstream(d / "notes.txt") << "hello";
  EXPECT_FALSE(looksLikeDicomFolder(d));
  {
    std::ofstream f(d / "IM0001", std::ios::binary);  // no extension, as scanners write them
    f << std::string(128, '\0') << "DICM" << std::string(16, 'x');
  }
  EXPECT_TRUE(looksLikeDicomFolder(d));
  const fs::path e = freshDir("dcmname");
  std::ofstream(e / "slice.DCM") << "x";
  EXPECT_TRUE(looksLikeDicomFolder(e));
  EXPECT_FALSE(looksLikeDicomFolder(d / "no-such-folder"));
  EXPECT_FALSE(looksLikeDicomFolder(d / "notes.txt")) << "a file is not a folder";
  fs::remove_all(d);
  fs::remove_all(e);
}

}  // namespace
}  // namespace seed
