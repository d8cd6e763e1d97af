// SPDX-License-Identifier: MIT
#include "ui/recent_files.h"

#include <unistd.h>

#include <fstream>
#include <string>

#include <gtest/gtest.h>

namespace seed::ui {
namespace {

namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("seedlings_recent_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(RecentFiles, NewestFirstWithoutDuplicatesAndCapped) {
  RecentFiles r;
  addRecentFile(r, "/data/a.nii");
  addRecentFile(r, "/data/b.json");
  addRecentFile(r, "/data/./a.nii");
  EXPECT_EQ(r.paths, (std::vector<std::string>{"/data/a.nii", "/data/b.json"})) << "re-opened moves to the front";
  for (int i = 0; i < 20; ++i) addRecentFile(r, "/data/f" + std::to_string(i) + ".nii");
  EXPECT_EQ(int(r.paths.size()), kMaxRecent);
  EXPECT_EQ(r.paths.front(), "/data/f19.nii");
  removeRecentFile(r, 0);
  removeRecentFile(r, 99);
  EXPECT_EQ(r.paths.front(), "/data/f18.nii");
  RecentFiles rel;
  addRecentFile(rel, "x.nii");
  EXPECT_TRUE(fs::path(rel.paths[0]).is_absolute());
}

TEST(RecentFiles, RoundTripAndMissingOnes) {
  const fs::path d = scratch("roundtrip");
  std::ofstream(d / "here.nii") << "x";
  RecentFiles r;
  addRecentFile(r, d / "gone.nii");
  addRecentFile(r, d / "here.nii");
  addRecentFile(r, d / "odd\xff name.json");  // any bytes in a name survive the JSON
  const fs::path file = d / "config" / "recent.json";
  ASSERT_TRUE(saveRecentFiles(r, file));
  const RecentFiles back = loadRecentFiles(file);
  ASSERT_EQ(back.paths.size(), 3u);
  EXPECT_EQ(back.paths[1], r.paths[1]);
  EXPECT_EQ(back.paths[2], r.paths[2]);
  RecentFiles pruned = r;
  removeMissingRecentFiles(pruned);
  EXPECT_EQ(pruned.paths, (std::vector<std::string>{(d / "here.nii").string()}));
  std::ofstream(file) << "{ not json";
  EXPECT_TRUE(loadRecentFiles(file).paths.empty()) << "a broken file is an empty list";
  EXPECT_TRUE(loadRecentFiles(d / "none.json").paths.empty());
  fs::remove_all(d);
}

}  // namespace
}  // namespace seed::ui
