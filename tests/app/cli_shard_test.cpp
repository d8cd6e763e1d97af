// SPDX-License-Identifier: MIT
// seedlings-cli tune as a Slurm array task runs it, without Slurm: the array variables set by
// hand. The shards' merge must equal the unsharded run byte for byte, and a missing shard must
// fail the merge by name.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::CliRun;
using testing::slurp;

// Sets environment variables for the commands run in its lifetime (children inherit them).
class ScopedEnv {
 public:
  explicit ScopedEnv(std::vector<std::pair<std::string, std::string>> vars) : vars_(std::move(vars)) {
    for (const auto& [k, v] : vars_) setenv(k.c_str(), v.c_str(), 1);
  }
  ~ScopedEnv() {
    for (const auto& [k, v] : vars_) unsetenv(k.c_str());
  }

 private:
  std::vector<std::pair<std::string, std::string>> vars_;
};

std::string q(const fs::path& p) { return "\"" + p.string() + "\""; }

// 3 x 2 x 2 = 12 configurations on two 40^3 phantoms: a few seconds in all.
fs::path writeSpec(const fs::path& dir) {
  json spec = {{"base", {{"growth", {{"maxVoxels", 4000}}}}},
               {"grid",
                {{"weights", {{1, 0, 0}, {0.8, 0.2, 0}, {0.5, 0, 0.5}}},
                 {"material", {{600, 2000}, {800, 2000}}},
                 {"eligibility", {0.2, 0.5}}}},
               {"checkpointEvery", 300},
               {"datasets",
                {{{"name", "train"}, {"phantom", {{"size", 40}, {"seed", 1}}}},
                 {{"name", "test"}, {"role", "test"}, {"phantom", {{"size", 40}, {"seed", 5}}}}}}};
  std::ofstream(dir / "spec.json") << spec.dump(2);
  return dir / "spec.json";
}

TEST(CliShard, SlurmArrayShardsMergeToTheUnshardedRunByteForByte) {
  const fs::path dir = testing::cliTestDir("seedlings_cli_shard_test_", true);
  const fs::path spec = writeSpec(dir);
  CliRun r = testing::runCli(dir, "tune " + q(spec) + " -o " + q(dir / "all"));
  ASSERT_EQ(r.code, 0) << r.err;

  // --array=1-3 (1-based, MIN/MAX only): tasks 1, 2, 3 are shards 0, 1, 2 of 3.
  for (int task = 1; task <= 3; ++task) {
    ScopedEnv env(
        {{"SLURM_ARRAY_TASK_ID", std::to_string(task)}, {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_MAX", "3"}});
    r = testing::runCli(dir, "tune " + q(spec) + " --jobs 1 -o " + q(dir / "shards"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("from SLURM_ARRAY_TASK_ID"), std::string::npos) << r.out;
  }
  for (const char* name : {"shard-000-of-003", "shard-001-of-003", "shard-002-of-003"})
    EXPECT_TRUE(fs::exists(dir / "shards" / name / "results.csv")) << name;

  // An explicit --shard wins over the array variables.
  {
    ScopedEnv env({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "3"}});
    r = testing::runCli(dir, "tune " + q(spec) + " --shard 0/2 -o " + q(dir / "explicit"));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / "explicit" / "shard-000-of-002" / "results.csv"));
    EXPECT_FALSE(fs::exists(dir / "explicit" / "shard-002-of-003"));
  }

  r = testing::runCli(dir, "tune " + q(spec) + " --merge " + q(dir / "shards") + " -o " + q(dir / "merged"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* file : {"results.csv", "curves.csv", "best_session.json", "summary.json"})
    EXPECT_EQ(slurp(dir / "merged" / file), slurp(dir / "all" / file)) << file << " differs";
  EXPECT_GT(slurp(dir / "all" / "results.csv").size(), 500u);
  EXPECT_TRUE(fs::exists(dir / "merged" / "dice_vs_voxels.png"));
}

TEST(CliShard, AMissingShardFailsTheMergeByName) {
  const fs::path dir = testing::cliTestDir("seedlings_cli_shard_test_", true);
  const fs::path spec = writeSpec(dir);
  for (int task : {0, 2, 3}) {
    ScopedEnv env({{"SLURM_ARRAY_TASK_ID", std::to_string(task)}, {"SLURM_ARRAY_TASK_COUNT", "4"}});
    ASSERT_EQ(testing::runCli(dir, "tune " + q(spec) + " -o " + q(dir / "shards")).code, 0);
  }
  // A killed shard 1 left only its temporary folder behind.
  fs::create_directories(dir / "shards" / ".shard-001-of-004.tmp-99");
  const std::string merge = "tune " + q(spec) + " --merge " + q(dir / "shards") + " -o " + q(dir / "merged");
  CliRun r = testing::runCli(dir, merge);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("missing shard 1 of 4"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "merged" / "results.csv")) << "no partial results";

  // Folders named complete but short of rows (edited by hand) fail the coverage check.
  ASSERT_EQ(testing::runCli(dir, "tune " + q(spec) + " --shard 1/4 -o " + q(dir / "shards")).code, 0);
  ASSERT_EQ(testing::runCli(dir, merge).code, 0);
  const fs::path rows = dir / "shards" / "shard-001-of-004" / "results.csv";
  std::string text = slurp(rows);
  text.erase(text.find('\n') + 1);  // the header only
  std::ofstream(rows) << text;
  r = testing::runCli(dir, merge);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("3 of 12 have no results (1, 5, 9)"), std::string::npos) << r.err;

  // A sparse array cannot be mapped to shards: an error naming the variable.
  ScopedEnv env({{"SLURM_ARRAY_TASK_ID", "7"}, {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}});
  r = testing::runCli(dir, "tune " + q(spec) + " -o " + q(dir / "sparse"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("SLURM_ARRAY_TASK_ID"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace seed
