// SPDX-License-Identifier: MIT
// seedlings-cli grow / bench-grow / tune, run as the real binary on small phantoms.
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/grow/metrics.h"
#include "engine/io/image.h"
#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/scene/session.h"
#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

using testing::CliRun;
using testing::slurp;

fs::path testDir() { return testing::cliTestDir("seedlings_cli_grow_test_", true); }
CliRun run(const fs::path& dir, const std::string& args) { return testing::runCli(dir, args); }

// A 48^3 phantom seen at 32x32: every run takes well under a second.
const std::string kSmall = testing::smallPhantomFlags(32, 32);

using Table = std::vector<std::vector<std::string>>;
Table readCsv(const fs::path& file, std::string* header = nullptr) {
  std::ifstream in(file);
  std::string line;
  Table rows;
  if (std::getline(in, line) && header) *header = line;
  while (std::getline(in, line)) {
    std::vector<std::string> row;
    std::stringstream s(line);
    std::string item;
    while (std::getline(s, item, ',')) row.push_back(item);
    if (!line.empty() && line.back() == ',') row.emplace_back();
    rows.push_back(row);
  }
  return rows;
}

VesselPhantomParams smallPhantom() {
  VesselPhantomParams p;
  p.size = 48;
  return p;
}

TEST(CliGrow, MaskMatchesLastCsvRowAndRoundTrips) {
  const fs::path dir = testDir();
  const CliRun r = run(dir, std::string("grow phantom") + kSmall + " --csv \"" + (dir / "s.csv").string() +
                                "\" --mask \"" + (dir / "m.nii.gz").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const Table rows = readCsv(dir / "s.csv");
  ASSERT_GE(rows.size(), 2u);
  const int64_t lastVoxels = std::stoll(rows.back()[1]);
  EXPECT_GT(lastVoxels, 100);
  Result<Volume> mask = readVolume(dir / "m.nii.gz");
  ASSERT_TRUE(mask.ok()) << mask.error().message();
  EXPECT_EQ(mask->type(), ScalarType::U8);
  EXPECT_EQ(mask->dims(), glm::ivec3(48));
  std::vector<uint8_t> grown(size_t(mask->geometry().voxelCount()));
  for (size_t i = 0; i < grown.size(); ++i) grown[i] = uint8_t(mask->at(int64_t(i)));
  EXPECT_EQ(std::count_if(grown.begin(), grown.end(), [](uint8_t v) { return v != 0; }), lastVoxels);
  // The CSV's Dice is the mask's Dice against the phantom's truth.
  const OverlapScores s = scoreMasks(grown, makeVesselPhantom(smallPhantom()).mask);
  EXPECT_NEAR(std::stod(rows.back()[8]), s.dice, 1e-6);
  EXPECT_NEAR(std::stod(rows.back()[9]), s.precision, 1e-6);
  EXPECT_NEAR(std::stod(rows.back()[10]), s.recall, 1e-6);
  // The written mask as --truth: the same growth scores Dice 1.
  const fs::path again = dir / "again";
  fs::create_directories(again);
  const CliRun r2 = run(again, std::string("grow phantom") + kSmall + " --csv \"" + (again / "s.csv").string() +
                                   "\" --truth \"" + (dir / "m.nii.gz").string() + "\"");
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(readCsv(again / "s.csv").back()[8], "1.000000");
}

TEST(CliGrow, CsvColumnsAndRecordedSteps) {
  const fs::path dir = testDir();
  // Position only, eligibility 0: every voxel is eligible, so the growth never stops early.
  const CliRun r = run(dir, std::string("grow phantom") + kSmall +
                                " --weights 0,0,1 --eligibility 0 --seed 20,20,20 --steps 300 --every 100 --csv \"" +
                                (dir / "s.csv").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  std::string header;
  const Table rows = readCsv(dir / "s.csv", &header);
  EXPECT_EQ(header,
            "step,voxels,queue_size,priority,grow_ms,distance_ms,composite_ms,rays_touched,dice,precision,recall");
  ASSERT_EQ(rows.size(), 4u) << "steps 0, 100, 200, 300";
  for (size_t i = 0; i < rows.size(); ++i) {
    SCOPED_TRACE(i);
    ASSERT_EQ(rows[i].size(), 11u);
    EXPECT_EQ(std::stoll(rows[i][0]), int64_t(100 * i));
    EXPECT_EQ(std::stoll(rows[i][1]), int64_t(100 * i));
    EXPECT_GE(std::stod(rows[i][4]), 0.0);
    if (i > 0) {
      EXPECT_GT(std::stoll(rows[i][2]), 0) << "queue";
      EXPECT_GT(std::stoll(rows[i][7]), 0) << "rays touched";
      EXPECT_LE(std::stoll(rows[i][7]), 32 * 32);
    }
  }
}

TEST(CliGrow, VideoHasTheRecordedFrameCount) {
  const fs::path dir = testDir();
  const CliRun r =
      run(dir, std::string("grow phantom") + kSmall + " --every 150 --mip --video \"" + (dir / "g.mp4").string() +
                   "\" --csv \"" + (dir / "s.csv").string() + "\" --frames \"" + (dir / "frames").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const size_t frames = readCsv(dir / "s.csv").size();
  ASSERT_GE(frames, 3u);
  size_t pngs = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) pngs += e.path().extension() == ".png";
  EXPECT_EQ(pngs, frames);
  Result<Image> first = readPng(dir / "frames" / "frame_000000.png");
  ASSERT_TRUE(first.ok());
  EXPECT_EQ(first->width, 64) << "--mip puts a MIP beside each frame";
  EXPECT_EQ(first->height, 32);
  ASSERT_TRUE(fs::exists(dir / "g.mp4"));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  if (std::system("ffprobe -version >/dev/null 2>&1") != 0) GTEST_SKIP() << "ffprobe not installed";
  const std::string probe =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,nb_read_frames,width,height -of json \"" +
      (dir / "g.mp4").string() + "\" > \"" + (dir / "probe.json").string() + "\"";
  ASSERT_EQ(std::system(probe.c_str()), 0);
  const json p = json::parse(slurp(dir / "probe.json"));
  ASSERT_EQ(p["streams"].size(), 1u);
  EXPECT_EQ(p["streams"][0]["codec_name"], "h264");
  EXPECT_EQ(p["streams"][0]["width"], 64);
  EXPECT_EQ(std::stoul(p["streams"][0]["nb_read_frames"].get<std::string>()), frames);
}

TEST(CliGrow, VesselPresetNamesTheDropoutSlabsItFound) {
  // The phantom's dropouts are 2-slice slabs across k; without dropouts none is named.
  const fs::path dir = testDir();
  for (int dropouts : {2, 0}) {
    const CliRun r = run(dir, "grow phantom --preset vessel --material 700,2000 --json" + kSmall +
                                  " --set /dataset/phantom/dropouts=" + std::to_string(dropouts));
    ASSERT_EQ(r.code, 0) << r.err;
    const json slabs = json::parse(r.out).at("dropout_slabs");
    ASSERT_EQ(slabs.size(), size_t(dropouts)) << r.out;
    for (const json& s : slabs) {
      EXPECT_EQ(s.at("axis"), "k");
      EXPECT_EQ(s.at("last").get<int>() - s.at("first").get<int>(), 1) << s;
    }
    if (dropouts > 0) {
      const CliRun text = run(dir, "grow phantom --preset vessel --material 700,2000" + kSmall);
      EXPECT_NE(text.out.find("dropout slabs found (0-based slices along the voxel axis): k "), std::string::npos)
          << text.out;
    }
  }
}

TEST(CliGrow, BadFlagsNameTheFlagOrField) {
  const fs::path dir = testDir();
  CliRun r = run(dir, std::string("grow phantom") + kSmall + " --seed 1,2");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--seed"), std::string::npos) << r.err;
  r = run(dir, std::string("grow phantom") + kSmall + " --weights 0,0,0");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--weights"), std::string::npos) << r.err;
  r = run(dir, std::string("grow phantom") + kSmall + " --seed 99,1,1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/seedlings/0/growth"), std::string::npos) << r.err;
}

TEST(CliGrow, BenchGrowReportsEveryKey) {
  const fs::path dir = testDir();
  // A ball seedling (position only, everything eligible), so growth lasts every frame.
  const CliRun r = run(dir, std::string("bench-grow phantom --json --frames 6 --jumps 5") + kSmall +
                                " --set '/seedlings/0={\"growth\": {\"seedVoxel\": [20, 20, 20], \"eligibility\": 0, "
                                "\"weights\": {\"classification\": 0, \"position\": 1}}}'");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* key : {"voxels_per_s", "grow_ns_per_voxel", "distance_ns_per_voxel", "recomposite_ms_per_frame",
                          "full_recomposite_ms", "speedup_vs_full", "jump_ms", "samples_visited_per_voxel",
                          "samples_changed_per_voxel", "dirty_rays_per_frame", "cpu_ns_per_voxel"})
    EXPECT_TRUE(j.contains(key) && j[key].get<double>() > 0) << key << ": " << r.out;
  EXPECT_EQ(j["jump_voxels"], 20000);
  EXPECT_EQ(j["frames"], 6);
  EXPECT_TRUE(j["dirty_equals_full_image"].get<bool>()) << "dirty re-composites keep the full image";
}

// Rows of results.csv keyed by (config, dataset) -> every column (times are in timings.csv).
std::map<std::pair<int, std::string>, std::vector<std::string>> resultRows(const fs::path& file) {
  std::map<std::pair<int, std::string>, std::vector<std::string>> out;
  for (std::vector<std::string> row : readCsv(file)) out[{std::stoi(row[0]), row[1]}] = row;
  return out;
}

TEST(CliGrow, TuneShardsCoverTheSameRowsAndBestSessionReproduces) {
  const fs::path dir = testDir();
  json spec = {
      {"base", {{"growth", {{"maxVoxels", 6000}}}}},
      {"grid", {{"weights", {{1, 0, 0}, {0.5, 0, 0, 0.5}}}, {"material", {{600, 2000}}}, {"eligibility", {0.2, 0.5}}}},
      {"checkpointEvery", 200},
      {"datasets",
       {{{"name", "train1"}, {"phantom", {{"size", 48}, {"seed", 1}}}},
        {{"name", "train2"}, {"phantom", {{"size", 48}, {"seed", 2}, {"noiseSigma", 0.08}}}},
        {{"name", "test"}, {"role", "test"}, {"phantom", {{"size", 48}, {"seed", 9}}}}}}};
  std::ofstream(dir / "spec.json") << spec.dump(2);
  const std::string specArg = "tune \"" + (dir / "spec.json").string() + "\"";
  CliRun r = run(dir, specArg + " --jobs 2 -o \"" + (dir / "all").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(dir, specArg + " --shard 0/2 --jobs 1 -o \"" + (dir / "s").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run(dir, specArg + " --shard 1/2 -o \"" + (dir / "s").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const fs::path s0Dir = dir / "s" / "shard-000-of-002", s1Dir = dir / "s" / "shard-001-of-002";
  EXPECT_FALSE(fs::exists(s0Dir / "best_session.json")) << "a shard writes its rows only";
  const auto all = resultRows(dir / "all" / "results.csv");
  const auto s0 = resultRows(s0Dir / "results.csv"), s1 = resultRows(s1Dir / "results.csv");
  EXPECT_EQ(all.size(), 4u * 3u);
  auto both = s0;
  for (const auto& [key, row] : s1) EXPECT_TRUE(both.emplace(key, row).second) << "shards overlap";
  EXPECT_EQ(both, all);
  for (const auto& [key, row] : s0) EXPECT_EQ(key.first % 2, 0);

  // Merging the shards gives the unsharded results and the same choice.
  r = run(dir, specArg + " --merge \"" + s0Dir.string() + "\" \"" + s1Dir.string() + "\" -o \"" +
                   (dir / "merged").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(slurp(dir / "merged" / "results.csv"), slurp(dir / "all" / "results.csv")) << "byte for byte";
  EXPECT_EQ(slurp(dir / "merged" / "curves.csv"), slurp(dir / "all" / "curves.csv"));
  EXPECT_EQ(readCsv(dir / "merged" / "timings.csv").size(), all.size());
  EXPECT_EQ(slurp(dir / "merged" / "best_session.json"), slurp(dir / "all" / "best_session.json"));
  EXPECT_TRUE(fs::file_size(dir / "all" / "dice_vs_voxels.png") > 1000);

  // The best configuration by mean train Dice; its test row's Dice is what best_session grows.
  const json summary = json::parse(slurp(dir / "all" / "summary.json"));
  const int best = summary["best"]["config"];
  std::map<int, double> trainSum;
  for (const auto& [key, row] : all)
    if (row[2] == "train") trainSum[key.first] += std::stod(row[11]);
  for (const auto& [config, sum] : trainSum) EXPECT_LE(sum, trainSum[best] + 1e-9) << config;
  Result<Session> session = loadSession(dir / "all" / "best_session.json");
  ASSERT_TRUE(session.ok()) << session.error().message();
  ASSERT_EQ(session->seedlings.size(), 1u);
  EXPECT_EQ(session->dataset.phantom.seed, 9u);
  const CliRun g =
      run(dir, "grow \"" + (dir / "all" / "best_session.json").string() +
                   "\" --set /camera/width=32 --set /camera/height=32 --csv \"" + (dir / "best.csv").string() + "\"");
  ASSERT_EQ(g.code, 0) << g.err;
  const std::vector<std::string>& bestTest = all.at({best, "test"});
  EXPECT_NEAR(std::stod(readCsv(dir / "best.csv").back()[8]), std::stod(bestTest[11]), 1e-6);
  EXPECT_EQ(readCsv(dir / "best.csv").back()[1], bestTest[14]) << "voxels";
}

TEST(CliGrow, TuneSpecErrorsNameTheirPointer) {
  const fs::path dir = testDir();
  std::ofstream(dir / "spec.json") << R"({"datasets": [{"name": "a", "phantom": {"size": 4}}]})";
  const CliRun r = run(dir, "tune \"" + (dir / "spec.json").string() + "\" -o \"" + (dir / "out").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/datasets/0/phantom/size"), std::string::npos) << r.err;
  const CliRun s =
      run(dir, "tune \"" + (dir / "spec.json").string() + "\" --shard 2/2 -o \"" + (dir / "out").string() + "\"");
  EXPECT_EQ(s.code, 2);
}

}  // namespace
}  // namespace seed
