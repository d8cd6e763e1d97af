// SPDX-License-Identifier: MIT
// Masks coming in on the command line: --truth matched in world space (a shifted truth no longer
// scores Dice 1, a far one is refused naming the file), --label, --from-mask and --cut-mask.
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image.h"
#include "engine/io/volume_io.h"
#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::cliTestDir;
using testing::runCli;

const std::string kFlags = testing::smallPhantomFlags(48, 48, 64) + " --max-voxels 4000";

std::string q(const fs::path& p) { return "\"" + p.string() + "\""; }

// The phantom's grown set, as grow --mask writes it.
fs::path grownMask(const fs::path& dir) {
  const fs::path mask = dir / "grown.nii.gz";
  const testing::CliRun r = runCli(dir, "grow phantom --mask " + q(mask) + kFlags);
  EXPECT_EQ(r.code, 0) << r.err;
  return mask;
}

double diceAgainst(const fs::path& dir, const std::string& truthFlags, testing::CliRun* run = nullptr) {
  const testing::CliRun r = runCli(dir, "grow phantom --json" + truthFlags + kFlags);
  if (run) *run = r;
  if (r.code != 0) return -1;
  return json::parse(r.out)["vs_truth"]["dice"].get<double>();
}

fs::path shiftedCopy(const fs::path& mask, const fs::path& out, double dxMm) {
  auto v = readVolume(mask);
  EXPECT_TRUE(v.ok());
  VolumeGeometry g = v->geometry();
  g.originMm.x += dxMm;
  EXPECT_TRUE(writeVolume(Volume(g, v->type(), v->bytes(), "shifted"), out).ok());
  return out;
}

TEST(CliMask, TruthIsMatchedInWorldSpace) {
  const fs::path dir = cliTestDir("seed_mask_", true);
  const fs::path mask = grownMask(dir);
  EXPECT_DOUBLE_EQ(diceAgainst(dir, " --truth " + q(mask)), 1.0);
  const fs::path shifted = shiftedCopy(mask, dir / "shifted40.nii.gz", 40.0);
  testing::CliRun r;
  const double dice = diceAgainst(dir, " --truth " + q(shifted), &r);
  std::printf("truth shifted by 40 mm: dice %.4f (exit %d)\n", dice, r.code);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_LT(dice, 0.5);
  const fs::path far = shiftedCopy(mask, dir / "far.nii.gz", 1000.0);
  const testing::CliRun refused = runCli(dir, "grow phantom --truth " + q(far) + kFlags);
  EXPECT_EQ(refused.code, 2);
  EXPECT_NE(refused.err.find("far.nii.gz"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("does not overlap"), std::string::npos) << refused.err;
}

TEST(CliMask, LabelPicksOneLabelOfAMap) {
  const fs::path dir = cliTestDir("seed_mask_", true);
  const fs::path mask = grownMask(dir);
  auto v = readVolume(mask);
  ASSERT_TRUE(v.ok());
  // Label 2 is the grown set; label 5 a block in a corner.
  std::vector<uint8_t> bytes = v->bytes();
  for (uint8_t& b : bytes) b = b ? 2 : 0;
  for (int k = 0; k < 6; ++k)
    for (int j = 0; j < 6; ++j)
      for (int i = 0; i < 6; ++i) bytes[size_t(v->index(i, j, k))] = 5;
  const fs::path labels = dir / "labels.nrrd";
  ASSERT_TRUE(writeVolume(Volume(v->geometry(), ScalarType::U8, bytes, "labels"), labels).ok());
  EXPECT_DOUBLE_EQ(diceAgainst(dir, " --truth " + q(labels) + " --label 2"), 1.0);
  EXPECT_LT(diceAgainst(dir, " --truth " + q(labels)), 1.0);  // labels 2 and 5 together
  EXPECT_LT(diceAgainst(dir, " --truth " + q(labels) + " --label 5"), 0.01);
  testing::CliRun r;
  EXPECT_EQ(diceAgainst(dir, " --truth " + q(labels) + " --label 9", &r), -1);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("labels present: 2, 5"), std::string::npos) << r.err;
}

TEST(CliMask, LabelMapBecomesTheGrownSetOrACutAway) {
  const fs::path dir = cliTestDir("seed_mask_", true);
  const fs::path mask = grownMask(dir);
  auto v = readVolume(mask);
  ASSERT_TRUE(v.ok());
  int64_t n = 0;
  for (uint8_t b : v->bytes()) n += b != 0;
  ASSERT_GT(n, 100);
  // Imported with the budget at its size: the seedling's set is the map, written back unchanged.
  const fs::path again = dir / "again.nii.gz";
  const testing::CliRun r =
      runCli(dir, "grow phantom --from-mask " + q(mask) + " --mask " + q(again) +
                      testing::smallPhantomFlags(48, 48, 64) + " --max-voxels " + std::to_string(n) + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["voxels"], n);
  auto back = readVolume(again);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->bytes(), v->bytes());
  // A cut-away removes what the map covers. Label 4: the superior half of the phantom's grid
  // (label 1 elsewhere, not selected). Seen from anterior, the image's upper half goes dark and
  // its lower half stays as it was.
  std::vector<uint8_t> halves(v->bytes().size());
  const glm::ivec3 d = v->dims();
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) halves[size_t(v->index(i, j, k))] = k >= d.z / 2 ? 4 : 1;
  const fs::path map = dir / "halves.nii.gz";
  ASSERT_TRUE(writeVolume(Volume(v->geometry(), ScalarType::U8, halves, "halves"), map).ok());
  const std::string view = testing::smallPhantomFlags(64, 64, 64) + " --set /seedlings=[] --view anterior";
  ASSERT_EQ(runCli(dir, "render phantom -o " + q(dir / "plain.png") + view).code, 0);
  const testing::CliRun cut =
      runCli(dir, "render phantom -o " + q(dir / "cut.png") + " --cut-mask " + q(map) + " --label 4" + view);
  ASSERT_EQ(cut.code, 0) << cut.err;
  auto plain = readPng(dir / "plain.png"), cutImg = readPng(dir / "cut.png");
  ASSERT_TRUE(plain.ok() && cutImg.ok());
  auto rows = [](const Image& img, int y0, int y1) {
    double sum = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = 0; x < img.width; ++x) sum += img.at(x, y).r + img.at(x, y).g + img.at(x, y).b;
    return sum;
  };
  // Rows 0-27 see only voxels above the centre (k >= 32 + 4 at 1 mm), rows 36-63 only below it.
  const double topPlain = rows(*plain, 0, 28), topCut = rows(*cutImg, 0, 28);
  const double lowPlain = rows(*plain, 36, 64), lowCut = rows(*cutImg, 36, 64);
  std::printf("cut-away: upper rows %.2f -> %.2f, lower rows %.2f -> %.2f\n", topPlain, topCut, lowPlain, lowCut);
  EXPECT_GT(topPlain, 1.0);
  EXPECT_LT(topCut, 0.01 * topPlain);
  EXPECT_NEAR(lowCut, lowPlain, 0.01 * lowPlain);
}

}  // namespace
}  // namespace seed
