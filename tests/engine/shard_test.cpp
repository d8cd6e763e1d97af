// SPDX-License-Identifier: MIT
#include "engine/studies/shard.h"
#include "tests/test_temp_dir.h"

#include <fstream>
#include <map>

#include <gtest/gtest.h>

namespace seed {
namespace {

namespace fs = std::filesystem;

EnvLookup envOf(std::map<std::string, std::string> vars) {
  return [vars = std::move(vars)](const char* name) -> const char* {
    auto it = vars.find(name);
    return it == vars.end() ? nullptr : it->second.c_str();
  };
}

TEST(Shard, ParsesIOverN) {
  EXPECT_EQ(*parseShard("0/1"), (Shard{0, 1}));
  EXPECT_EQ(*parseShard("3/4"), (Shard{3, 4}));
  for (const char* bad : {"", "4/4", "-1/4", "1/0", "1/", "/4", "1/4x", "x1/4", "1 /4", "1", "99999999999/4"})
    EXPECT_FALSE(parseShard(bad).ok()) << bad;
  EXPECT_EQ(parseShard("4/4").error().file, "--shard");
}

TEST(Shard, SlurmArrayVariablesGiveTheShard) {
  // Outside an array job: no shard.
  EXPECT_FALSE(shardFromSlurm(envOf({{"SLURM_JOB_ID", "7"}}))->has_value());
  // --array=0-3: task 2 of 4, from COUNT or from MAX/MIN.
  EXPECT_EQ(**shardFromSlurm(envOf({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}})), (Shard{2, 4}));
  EXPECT_EQ(**shardFromSlurm(
                envOf({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_MIN", "0"}, {"SLURM_ARRAY_TASK_MAX", "3"}})),
            (Shard{2, 4}));
  // --array=1-4 (1-based): task 4 is the last shard, 3 of 4.
  EXPECT_EQ(**shardFromSlurm(envOf({{"SLURM_ARRAY_TASK_ID", "4"},
                                    {"SLURM_ARRAY_TASK_MIN", "1"},
                                    {"SLURM_ARRAY_TASK_MAX", "4"},
                                    {"SLURM_ARRAY_TASK_COUNT", "4"}})),
            (Shard{3, 4}));
  // --array=0-9:3 (0, 3, 6, 9): task 6 is shard 2 of 4.
  EXPECT_EQ(**shardFromSlurm(envOf({{"SLURM_ARRAY_TASK_ID", "6"},
                                    {"SLURM_ARRAY_TASK_MIN", "0"},
                                    {"SLURM_ARRAY_TASK_MAX", "9"},
                                    {"SLURM_ARRAY_TASK_STEP", "3"}})),
            (Shard{2, 4}));
}

TEST(Shard, SlurmVariablesThatDoNotMapAreErrorsNamingTheVariable) {
  // A sparse array (--array=1,5): COUNT 2 but task 5 is not shard 0 or 1.
  auto sparse = shardFromSlurm(
      envOf({{"SLURM_ARRAY_TASK_ID", "5"}, {"SLURM_ARRAY_TASK_MIN", "1"}, {"SLURM_ARRAY_TASK_COUNT", "2"}}));
  ASSERT_FALSE(sparse.ok());
  EXPECT_EQ(sparse.error().file, "SLURM_ARRAY_TASK_ID");
  auto noCount = shardFromSlurm(envOf({{"SLURM_ARRAY_TASK_ID", "0"}}));
  ASSERT_FALSE(noCount.ok());
  EXPECT_EQ(noCount.error().file, "SLURM_ARRAY_TASK_COUNT");
  auto bad = shardFromSlurm(envOf({{"SLURM_ARRAY_TASK_ID", "x"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}));
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().file, "SLURM_ARRAY_TASK_ID");
}

TEST(Shard, AnExplicitFlagWinsOverSlurm) {
  const EnvLookup slurm = envOf({{"SLURM_ARRAY_TASK_ID", "2"}, {"SLURM_ARRAY_TASK_COUNT", "4"}});
  EXPECT_EQ(**resolveShard("1/3", slurm), (Shard{1, 3}));
  EXPECT_EQ(**resolveShard("", slurm), (Shard{2, 4}));
  EXPECT_FALSE(resolveShard("", envOf({}))->has_value());
  EXPECT_FALSE(resolveShard("3/3", slurm).ok());
}

TEST(Shard, FolderNamesRoundTripAndSortByIndex) {
  EXPECT_EQ(shardFolderName({2, 4}), "shard-002-of-004");
  EXPECT_EQ(shardFolderName({12, 1000}), "shard-012-of-1000");
  for (Shard s : {Shard{0, 1}, Shard{3, 4}, Shard{999, 1000}, Shard{1234, 5000}})
    EXPECT_EQ(parseShardFolderName(shardFolderName(s)), s);
  for (const char* bad : {"shard-2-of-4", "shard-004-of-004", "shard-001-of-004.tmp-12", ".shard-001-of-004.tmp-1",
                          "results", "shard-001-of-", "shard--of-004"})
    EXPECT_FALSE(parseShardFolderName(bad).has_value()) << bad;
}

fs::path freshDir(const std::string& name) { return seed::testing::testTempDir("seedlings_shard_" + name + "_"); }

TEST(Shard, PublishedFoldersAreCompleteAndMissingOnesAreNamed) {
  const fs::path dir = freshDir("publish");
  for (int i : {0, 2}) {
    const fs::path target = dir / shardFolderName({i, 4});
    auto tmp = makeTemporaryFolder(target);
    ASSERT_TRUE(tmp.ok()) << tmp.error().message();
    std::ofstream(*tmp / "rows.csv") << "shard " << i << "\n";
    EXPECT_FALSE(fs::exists(target)) << "nothing at the target until it is complete";
    ASSERT_TRUE(publishFolder(*tmp, target).ok());
    EXPECT_TRUE(fs::exists(target / "rows.csv"));
    EXPECT_FALSE(fs::exists(*tmp));
  }
  // A killed shard leaves only a temporary: it is not a shard folder.
  auto killed = makeTemporaryFolder(dir / shardFolderName({3, 4}));
  ASSERT_TRUE(killed.ok());
  const std::vector<ShardFolder> found = listShardFolders(dir);
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].shard, (Shard{0, 4}));
  EXPECT_EQ(found[1].shard, (Shard{2, 4}));
  const Status st = checkShardsComplete(found, dir);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().reason.find("missing shards 1, 3 of 4"), std::string::npos) << st.error().reason;
  // The retry of shard 3 removes the killed run's temporary, then completes it; a re-run of
  // shard 0 replaces the older folder whole.
  for (int i : {1, 3, 0}) {
    auto tmp = makeTemporaryFolder(dir / shardFolderName({i, 4}));
    ASSERT_TRUE(tmp.ok());
    std::ofstream(*tmp / "rows.csv") << "again " << i << "\n";
    ASSERT_TRUE(publishFolder(*tmp, dir / shardFolderName({i, 4})).ok());
  }
  EXPECT_FALSE(fs::exists(*killed));
  EXPECT_TRUE(checkShardsComplete(listShardFolders(dir), dir).ok());
  EXPECT_FALSE(checkShardsComplete(listShardFolders(dir), dir, 5).ok()) << "shard 4 of 5 missing";
  std::ifstream in(dir / shardFolderName({0, 4}) / "rows.csv");
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "again 0");
  int entries = 0;
  for ([[maybe_unused]] const auto& e : fs::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 4) << "no temporaries or old copies left behind";
}

TEST(Shard, MixedShardCountsOrNoShardsAreErrors) {
  const fs::path dir = freshDir("mixed");
  EXPECT_FALSE(checkShardsComplete(listShardFolders(dir), dir).ok());
  fs::create_directories(dir / shardFolderName({0, 2}));
  fs::create_directories(dir / shardFolderName({1, 2}));
  EXPECT_TRUE(checkShardsComplete(listShardFolders(dir), dir).ok());
  fs::create_directories(dir / shardFolderName({0, 3}));
  const Status st = checkShardsComplete(listShardFolders(dir), dir);
  ASSERT_FALSE(st.ok());
  EXPECT_NE(st.error().reason.find("different shard counts (2, 3)"), std::string::npos) << st.error().reason;
}

}  // namespace
}  // namespace seed
