// SPDX-License-Identifier: MIT
// DICOM folders with several series from the command line: `info` lists them, `--series` and
// /dataset/series pick one, the default (the largest) is named on stderr, and nothing of GDCM's
// reaches the terminal. The folder is made at test time (writeDicomFolder, two series merged).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/volume_io.h"
#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::CliRun;

Volume ramp(glm::ivec3 dims, int offset) {
  VolumeGeometry g;
  g.dims = dims;
  std::vector<uint8_t> bytes(size_t(g.voxelCount()));
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = uint8_t(offset + int(i % 50));
  return Volume(g, ScalarType::U8, std::move(bytes), "ramp");
}

class CliDicom : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = fs::temp_directory_path() / ("seedlings_cli_dicom_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_ / "mixed");
    const std::pair<const char*, glm::ivec3> parts[] = {{"big", {12, 10, 7}}, {"small", {8, 6, 4}}};
    for (const auto& [name, dims] : parts) {
      const fs::path dir = root_ / name;
      Status st = writeDicomFolder(ramp(dims, 10), dir, {std::string(name) + " series", "MR"});
      ASSERT_TRUE(st.ok()) << st.error().message();
      for (const auto& f : fs::directory_iterator(dir))
        fs::copy_file(f.path(), root_ / "mixed" / (std::string(name) + "_" + f.path().filename().string()));
    }
    Result<std::vector<DicomSeries>> all = listDicomSeries(root_ / "mixed");
    ASSERT_TRUE(all.ok()) << all.error().message();
    ASSERT_EQ(all->size(), 2u);
    big_ = (*all)[0].uid;
    small_ = (*all)[1].uid;
    // GDCM's messages go to this file (read by gdcmLogFile() in the child processes).
    ::setenv("SEEDLINGS_GDCM_LOG", (root_ / "gdcm.log").c_str(), 1);
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }
  static fs::path dir() { return testing::cliTestDir("seedlings_cli_dicom_", true); }
  static std::string mixed() { return "\"" + (root_ / "mixed").string() + "\""; }
  static fs::path root_;
  static std::string big_, small_;
};
fs::path CliDicom::root_;
std::string CliDicom::big_, CliDicom::small_;

TEST_F(CliDicom, InfoListsEverySeriesAndMarksTheOneRead) {
  const fs::path d = dir();
  CliRun r = testing::runCli(d, "info " + mixed());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("series     2 in this folder"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("* " + big_ + "  \"big series\"  MR  7 slices  12 x 10 x 7"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  " + small_ + "  \"small series\"  MR  4 slices  8 x 6 x 4"), std::string::npos) << r.out;
  r = testing::runCli(d, "info " + mixed() + " --json --series " + small_);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["dims"], json::parse("[8, 6, 4]"));
  EXPECT_EQ(j["series_read"], small_);
  ASSERT_EQ(j["series"].size(), 2u);
  EXPECT_EQ(j["series"][0]["uid"], big_);
  EXPECT_EQ(j["series"][0]["description"], "big series");
  EXPECT_EQ(j["series"][0]["modality"], "MR");
  EXPECT_EQ(j["series"][0]["slices"], 7);
  EXPECT_EQ(j["series"][1]["dims"], json::parse("[8, 6, 4]"));
  EXPECT_TRUE(r.err.empty()) << "a chosen series needs no notice: " << r.err;
}

TEST_F(CliDicom, TheDefaultIsNamedOnStderrAndTheSessionFieldPicksAnother) {
  const fs::path d = dir();
  CliRun r = testing::runCli(d, "info " + mixed() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["dims"], json::parse("[12, 10, 7]"));
  EXPECT_EQ(r.err, (root_ / "mixed").string() + ": 2 DICOM series; reading the largest, " + big_ +
                       " (\"big series\", MR, 7 slices); --series UID or /dataset/series picks another (seedlings-cli "
                       "info " +
                       (root_ / "mixed").string() + " lists them)\n");
  // The session field, in a session file.
  r = testing::runCli(d, "session " + mixed() + " --series " + small_ + " -o \"" + (d / "s.json").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  r = testing::runCli(d, "info \"" + (d / "s.json").string() + "\" --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(json::parse(r.out)["dims"], json::parse("[8, 6, 4]"));
  EXPECT_TRUE(r.err.empty()) << r.err;
  r = testing::runCli(d, "info " + mixed() + " --series 9.9.9");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("series: no series \"9.9.9\" in this folder (have: " + big_ + ", " + small_ + ")"),
            std::string::npos)
      << r.err;
}

// GDCM warns on every slice our writer makes ("No PhotometricInterpretation found, default to
// MONOCHROME2"): before issue 11 those lines reached the terminal.
TEST_F(CliDicom, GdcmWarningsGoToTheLogNotTheTerminal) {
  const fs::path d = dir();
  const fs::path log = root_ / "gdcm.log";
  fs::remove(log);
  const CliRun r = testing::runCli(d, "grow phantom" + testing::smallPhantomFlags(16, 16, 32) +
                                          " --steps 20 --mask \"" + (d / "m.dcmdir").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("Warning"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("gdcm"), std::string::npos) << r.err;
  EXPECT_NE(testing::slurp(log).find("PhotometricInterpretation"), std::string::npos) << "GDCM's warning is in " << log;
  // Reading it back: the series named nowhere but in the log.
  const CliRun info = testing::runCli(d, "info \"" + (d / "m.dcmdir").string() + "\" --json");
  ASSERT_EQ(info.code, 0) << info.err;
  EXPECT_TRUE(info.err.empty()) << info.err;
}

}  // namespace
}  // namespace seed
