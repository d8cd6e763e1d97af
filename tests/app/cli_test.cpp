// SPDX-License-Identifier: MIT
// Runs the real seedlings-cli binary (SEEDLINGS_CLI) and checks exit codes, stdout and files.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image.h"
#include "engine/io/volume.h"
#include "engine/io/volume_io.h"

#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using testing::CliRun;
using testing::slurp;

fs::path testDir() { return testing::cliTestDir("seedlings_cli_test_", false); }
CliRun cli(const std::string& args) { return testing::runCli(testDir(), args); }

constexpr const char* kSmall = " --set /camera/width=40 --set /camera/height=24";

TEST(Cli, InfoJsonOnASmallVolume) {
  // v(i,j,k) = i + 10 j + 100 k on a 5x4x3 grid with anisotropic spacing: every statistic is known.
  VolumeGeometry g;
  g.dims = {5, 4, 3};
  g.spacingMm = {0.5, 1.0, 2.0};
  std::vector<float> values;
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) values.push_back(float(i + 10 * j + 100 * k));
  const fs::path file = testDir() / "grid.nii";
  ASSERT_TRUE(writeVolume(Volume::fromFloats(g, values, "grid"), file).ok());

  const CliRun r = cli("info \"" + file.string() + "\" --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["dims"], json::array({5, 4, 3}));
  EXPECT_EQ(j["spacing"], json::array({0.5, 1.0, 2.0}));
  EXPECT_EQ(j["type"], "float32");
  EXPECT_EQ(j["range"], json::array({0.0, 234.0}));
  EXPECT_EQ(j["nonfinite"], 0);
  // 60 sorted values; p50 is element round(0.5 * 59) = 30: the 11th of k = 1's block (100..134).
  EXPECT_EQ(j["percentiles"]["p50"], 120.0);
  EXPECT_EQ(j["percentiles"]["p1"], 1.0);     // element round(0.01 * 59) = 1
  EXPECT_EQ(j["percentiles"]["p99"], 233.0);  // element round(0.99 * 59) = 58

  const CliRun text = cli("info \"" + file.string() + "\"");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("5 x 4 x 3"), std::string::npos) << text.out;
}

TEST(Cli, MissingFileIsBadInput) {
  const CliRun r = cli("info /nonexistent/seedlings/head.nii --json");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/nonexistent/seedlings/head.nii"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;

  const CliRun s = cli("render /nonexistent/seedlings/s.json -o out.png");
  EXPECT_EQ(s.code, 2);
  EXPECT_NE(s.err.find("/nonexistent/seedlings/s.json: cannot open"), std::string::npos) << s.err;
}

TEST(Cli, BadSetValueIsBadInput) {
  const fs::path png = testDir() / "never.png";
  fs::remove(png);
  const CliRun r = cli("render slab -o \"" + png.string() + "\" --set /camera/width=0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("slab: /camera/width: must be in [1, 16384], got 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(png));

  const CliRun typo = cli("cache-stats slab --set /sampling/stepVoxel=2");
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("/sampling/stepVoxel: unknown field"), std::string::npos) << typo.err;

  const CliRun pointer = cli("bench slab --set camera/width=3");
  EXPECT_EQ(pointer.code, 2);
  EXPECT_NE(pointer.err.find("--set: camera/width"), std::string::npos) << pointer.err;

  const CliRun flag = cli("render slab --no-such-flag -o x.png");
  EXPECT_EQ(flag.code, 2);
}

TEST(Cli, HelpDocumentsExitCodes) {
  const CliRun r = cli("--help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("Exit codes: 0 success; 2 bad input"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 internal error"), std::string::npos) << r.out;
}

TEST(Cli, RenderWritesPngOfTheRequestedSize) {
  const fs::path dir = testDir();
  for (const char* extra : {"", " --reference", " --mip"}) {
    SCOPED_TRACE(extra);
    const fs::path png = dir / "out.png";
    fs::remove(png);
    const CliRun r = cli("render sphere -o \"" + png.string() + "\"" + kSmall + extra);
    ASSERT_EQ(r.code, 0) << r.err;
    Result<Image> image = readPng(png);
    ASSERT_TRUE(image.ok()) << image.error().message();
    EXPECT_EQ(image->width, 40);
    EXPECT_EQ(image->height, 24);
    // The sphere fills the middle of the frame; the corners show the black background.
    EXPECT_GT(image->at(20, 12).r, 0.05f);
    EXPECT_EQ(image->at(0, 0), glm::vec4(0, 0, 0, 1));
  }
}

TEST(Cli, CacheRenderMatchesReferenceRender) {
  // Same session through cache + compositor and through the oracle: the CLI must hand both the
  // same settings. Tolerance: 8-bit value/shading quantization in the cache, ~2/255 per pixel.
  const fs::path dir = testDir();
  const std::string common = std::string(" --set /camera/width=48 --set /camera/height=48") +
                             " --set /camera/azimuthDeg=30 --set /camera/elevationDeg=20";
  const fs::path a = dir / "cache.png", b = dir / "reference.png";
  ASSERT_EQ(cli("render phantom -o \"" + a.string() + "\"" + common).code, 0);
  ASSERT_EQ(cli("render phantom --reference -o \"" + b.string() + "\"" + common).code, 0);
  Result<Image> ia = readPng(a), ib = readPng(b);
  ASSERT_TRUE(ia.ok() && ib.ok());
  const ImageDifference d = compareImages(*ia, *ib);
  EXPECT_LT(d.rmse, 4.0 / 255.0);
  EXPECT_LT(d.fractionOver, 0.02);
}

TEST(Cli, CacheStatsJson) {
  const CliRun r = cli(std::string("cache-stats sphere --json") + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"raw3_bytes", "encoded_bytes", "ratio", "samples_kept", "samples_skipped", "samples_total",
                          "runs", "kept_per_ray", "channels"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["samples_kept"].get<int64_t>() + j["samples_skipped"].get<int64_t>(), j["samples_total"].get<int64_t>());
  EXPECT_EQ(j["raw3_bytes"].get<int64_t>(), 3 * j["samples_total"].get<int64_t>());
  EXPECT_LE(j["kept_per_ray"]["min"].get<double>(), j["kept_per_ray"]["mean"].get<double>());
  EXPECT_LE(j["kept_per_ray"]["mean"].get<double>(), j["kept_per_ray"]["max"].get<double>());
  EXPECT_EQ(j["rays"], 40 * 24);
}

TEST(Cli, BenchJsonHasAllKeys) {
  const CliRun r = cli(std::string("bench sphere --json --repeats 2") + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"cache_build_ms", "recomposite_ms", "recomposite_opaque_ms", "recomposite_translucent_ms",
                          "reference_ms", "speedup", "cache_bytes", "raw3_bytes", "samples_total", "samples_kept",
                          "threads", "width", "height", "step_voxels"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].is_number()) << key << " = " << j[key].dump();
  }
  EXPECT_EQ(j["width"], 40);
  EXPECT_EQ(j["height"], 24);
  EXPECT_EQ(j["recomposite_ms"], j["recomposite_opaque_ms"]);  // "opaque" is the active TF
  EXPECT_NEAR(j["speedup"].get<double>(), j["reference_ms"].get<double>() / j["recomposite_ms"].get<double>(), 1e-9);
  EXPECT_LE(j["samples_kept"].get<int64_t>(), j["samples_total"].get<int64_t>());
  EXPECT_GE(j["threads"].get<int>(), 1);
}

TEST(Cli, SessionFileWithSet) {
  const fs::path dir = testDir();
  const fs::path session = fs::path(SEEDLINGS_SOURCE_DIR) / "assets" / "sessions" / "phantom.json";
  const fs::path png = dir / "phantom.png";
  const CliRun r = cli("render \"" + session.string() + "\" -o \"" + png.string() + "\"" + kSmall +
                       " --set /activeTransferFunction=translucent");
  ASSERT_EQ(r.code, 0) << r.err;
  Result<Image> image = readPng(png);
  ASSERT_TRUE(image.ok());
  EXPECT_EQ(image->width, 40);
  const CliRun bad = cli("render \"" + session.string() + "\" -o x.png --set /activeTransferFunction=glass");
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("phantom.json: /activeTransferFunction: no transfer function named \"glass\""),
            std::string::npos)
      << bad.err;
}

TEST(Cli, AccuracyApplyWritesOnlyTheChosenSamplingFields) {
  const fs::path dir = testDir();
  const fs::path file = dir / "sphere.json";
  json j = json::parse(cli("session sphere --set /sampling/stepVoxels=0.3 --set /sampling/earlyTermination=0.5").out);
  j["camera"]["width"] = 77;  // the study's --size must not leak into the file
  std::ofstream(file) << j.dump(2);
  const CliRun r = cli("accuracy \"" + file.string() + "\" -o \"" + (dir / "acc").string() +
                       "\" --size 24 --repeats 1 --apply --set /camera/height=5");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("step 0.3 -> "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(changed)"), std::string::npos) << r.out;
  json after = json::parse(slurp(file));
  const float step = after["sampling"]["stepVoxels"], term = after["sampling"]["earlyTermination"];
  // The choice is one of the swept settings, and nothing but these two fields changed.
  EXPECT_TRUE(step == 2 || step == 1 || step == 0.5f || step == 0.25f || step == 0.125f || step == 0.3f) << step;
  EXPECT_TRUE(term == 1 || term == 0.999f || term == 0.99f || term == 0.95f || term == 0.9f) << term;
  after["sampling"]["stepVoxels"] = j["sampling"]["stepVoxels"];
  after["sampling"]["earlyTermination"] = j["sampling"]["earlyTermination"];
  EXPECT_EQ(after, j);
  // Applying needs a file to write into.
  const CliRun alias = cli("accuracy sphere -o \"" + (dir / "acc").string() + "\" --size 8 --repeats 1 --apply");
  EXPECT_EQ(alias.code, 2);
  EXPECT_NE(alias.err.find("--apply: needs a session .json"), std::string::npos) << alias.err;
}

}  // namespace
}  // namespace seed
