// SPDX-License-Identifier: MIT
#include "engine/studies/scaling.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(Scaling, SweepsReportGrowingWorkAndWriteTheirFiles) {
  ScalingOptions o;
  o.imageSizes = {32, 64, 128};
  o.volumeSizes = {24, 48};
  o.seedlingSizes = {50, 200};
  o.imageSize = 64;
  o.volumeSize = 32;
  o.repeats = 1;
  auto r = measureScaling(o);
  ASSERT_TRUE(r.ok()) << r.error().message();
  std::map<std::string, std::vector<ScalingPoint>> by;
  for (const auto& p : r->points) by[p.sweep].push_back(p);
  ASSERT_EQ(by["image"].size(), 3u);
  ASSERT_EQ(by["volume"].size(), 2u);
  ASSERT_EQ(by["seedling"].size(), 2u);
  // Kept samples grow with the image area (about 4x per doubling; at least 2x here).
  EXPECT_GT(by["image"][1].samplesKept, 2 * by["image"][0].samplesKept);
  EXPECT_GT(by["image"][2].samplesKept, 2 * by["image"][1].samplesKept);
  EXPECT_GT(by["volume"][1].samplesKept, by["volume"][0].samplesKept);
  EXPECT_GT(by["seedling"][1].distanceMs, 0.0);
  for (const auto& p : r->points) EXPECT_TRUE(p.peakMiB == -1 || p.peakMiB > 1) << p.sweep;
  for (const auto& p : r->points) {  // per stage: phantom, build, composite
    if (p.sweep == "seedling") continue;
    for (double m : {p.peakLoadMiB, p.peakBuildMiB, p.peakCompositeMiB}) EXPECT_TRUE(m == -1 || m > 1) << p.sweep;
    if (p.peakMiB > 0) {
      EXPECT_EQ(p.peakMiB, std::max(p.peakBuildMiB, p.peakCompositeMiB));
    }
    EXPECT_GT(p.loadMs, 0.0);
  }
  EXPECT_EQ(r->fits.size(), 7u);
  const auto dir = std::filesystem::temp_directory_path() / "seedlings_scaling_test";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(writeScalingReport(*r, dir).ok());
  for (const char* f : {"scaling.md", "scaling.csv", "scaling_image.png", "scaling_volume.png", "scaling_seedling.png"})
    EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
  std::ifstream csv(dir / "scaling.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_NE(header.find("peak_load_mib,peak_build_mib,peak_composite_mib"), std::string::npos) << header;
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace seed
