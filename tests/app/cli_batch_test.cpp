// SPDX-License-Identifier: MIT
// seedlings-cli batch: a list of render and grow lines, run whole or as Slurm-style shards (the
// array variables set by hand), against the same commands run one by one.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::slurp;

std::string q(const fs::path& p) { return "\"" + p.string() + "\""; }

constexpr const char* kSmall = " --set /camera/width=32 --set /camera/height=32 --set /dataset/phantom/size=48";

// name -> column, rows in order (no quoted commas in the columns read here but the last).
struct Csv {
  std::map<std::string, size_t> col;
  std::vector<std::vector<std::string>> rows;
  const std::string& at(size_t row, const std::string& name) const { return rows.at(row).at(col.at(name)); }
};
Csv readCsv(const fs::path& file) {
  Csv t;
  std::ifstream in(file);
  std::string line;
  for (bool header = true; std::getline(in, line); header = false) {
    std::vector<std::string> cells(1);
    bool quoted = false;
    for (char c : line) {
      if (c == '"')
        quoted = !quoted;
      else if (c == ',' && !quoted)
        cells.emplace_back();
      else
        cells.back() += c;
    }
    if (header)
      for (size_t i = 0; i < cells.size(); ++i) t.col[cells[i]] = i;
    else
      t.rows.push_back(cells);
  }
  return t;
}

fs::path writeList(const fs::path& dir) {
  std::ofstream(dir / "list.txt") << "# two phantoms grown, one rendered, one missing session\n"
                                  << "grow phantom --every 400 --seed 20,21,5" << kSmall << "\n"
                                  << "\n"
                                  << "render phantom --mip" << kSmall << "\n"
                                  << "grow phantom --every 400 --set /dataset/phantom/seed=3 --seed 21,24,5" << kSmall
                                  << " --mask '{dir}/mask.nii.gz'\n"
                                  << "grow " << q(dir / "no-such-session.json") << "\n";
  return dir / "list.txt";
}

TEST(CliBatch, SummaryJoinsWhatEachLineReportsRunAlone) {
  const fs::path dir = testing::cliTestDir("seedlings_cli_batch_test_", true);
  const fs::path list = writeList(dir);
  const CliRun r = testing::runCli(dir, "batch " + q(list) + " -o " + q(dir / "out"));
  EXPECT_EQ(r.code, 2) << "an item with bad input makes the batch exit 2; out: " << r.out << r.err;
  const Csv s = readCsv(dir / "out" / "summary.csv");
  ASSERT_EQ(s.rows.size(), 4u);
  EXPECT_EQ(s.at(0, "command"), "grow");
  EXPECT_EQ(s.at(1, "command"), "render");
  EXPECT_EQ(s.at(0, "exit_code"), "0");
  EXPECT_EQ(s.at(1, "exit_code"), "0");
  EXPECT_EQ(s.at(2, "exit_code"), "0");
  EXPECT_EQ(s.at(3, "exit_code"), "2");
  EXPECT_NE(slurp(dir / "out" / "items" / "0003" / "log.txt").find("no-such-session.json"), std::string::npos);
  EXPECT_TRUE(fs::file_size(dir / "out" / "items" / "0001" / "render.png") > 100);
  EXPECT_TRUE(fs::exists(dir / "out" / "items" / "0002" / "mask.nii.gz")) << "{dir} is the item's folder";
  EXPECT_EQ(s.at(1, "dice"), "") << "a render has no Dice";

  // The oracle: the same grow lines run alone; the summary carries their last step.
  for (size_t item : {0u, 2u}) {
    // Each small phantom's root vessel (the shipped session's seed is the 128^3 phantom's).
    const std::string extra = item == 2 ? " --set /dataset/phantom/seed=3 --seed 21,24,5" : " --seed 20,21,5";
    const fs::path csv = dir / ("alone" + std::to_string(item) + ".csv");
    ASSERT_EQ(testing::runCli(dir, "grow phantom --every 400" + extra + kSmall + " --csv " + q(csv)).code, 0);
    const Csv alone = readCsv(csv);
    ASSERT_FALSE(alone.rows.empty());
    const size_t last = alone.rows.size() - 1;
    EXPECT_EQ(s.at(item, "voxels"), alone.at(last, "voxels")) << item;
    EXPECT_EQ(s.at(item, "dice"), alone.at(last, "dice")) << item;
    EXPECT_EQ(s.at(item, "recall"), alone.at(last, "recall")) << item;
    EXPECT_EQ(s.at(item, "steps"), std::to_string(alone.rows.size())) << item;
    EXPECT_GT(std::stod(s.at(item, "dice")), 0.0) << "the phantom has its own truth";
    EXPECT_GT(std::stod(s.at(item, "wall_ms")), std::stod(s.at(item, "grow_ms")));
  }
  EXPECT_NE(s.at(0, "dice"), s.at(2, "dice")) << "two different phantoms";
}

TEST(CliBatch, ShardsFromSlurmVariablesMergeToTheWholeRun) {
  const fs::path dir = testing::cliTestDir("seedlings_cli_batch_test_", true);
  const fs::path list = writeList(dir);
  testing::runCli(dir, "batch " + q(list) + " -o " + q(dir / "whole"));
  for (int task = 0; task < 3; ++task) {
    setenv("SLURM_ARRAY_TASK_ID", std::to_string(task).c_str(), 1);
    setenv("SLURM_ARRAY_TASK_COUNT", "3", 1);
    const CliRun r = testing::runCli(dir, "batch " + q(list) + " -o " + q(dir / "sharded"));
    unsetenv("SLURM_ARRAY_TASK_ID");
    unsetenv("SLURM_ARRAY_TASK_COUNT");
    EXPECT_EQ(r.code, task == 0 ? 2 : 0) << "item 3 (shard 0) has bad input: " << r.out;
  }
  const std::string merge = "batch " + q(list) + " -o " + q(dir / "sharded") + " --merge";
  const CliRun m = testing::runCli(dir, merge);
  EXPECT_EQ(m.code, 1) << "the merge reports the failed item: " << m.err;
  EXPECT_NE(m.err.find("items 3 failed"), std::string::npos) << m.err;
  const Csv whole = readCsv(dir / "whole" / "summary.csv"), merged = readCsv(dir / "sharded" / "summary.csv");
  ASSERT_EQ(merged.rows.size(), whole.rows.size());
  for (size_t i = 0; i < whole.rows.size(); ++i)
    for (const char* c : {"item", "command", "input", "exit_code", "voxels", "dice", "precision", "recall", "steps"})
      EXPECT_EQ(merged.at(i, c), whole.at(i, c)) << "item " << i << " " << c;
  EXPECT_EQ(merged.at(1, "output"), "shard-001-of-003/items/0001");
  EXPECT_TRUE(fs::exists(dir / "sharded" / merged.at(1, "output") / "render.png"));

  fs::remove_all(dir / "sharded" / "shard-002-of-003");
  const CliRun missing = testing::runCli(dir, merge);
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("missing shard 2 of 3"), std::string::npos) << missing.err;
}

TEST(CliBatch, ListErrorsNameTheLine) {
  const fs::path dir = testing::cliTestDir("seedlings_cli_batch_test_", true);
  std::ofstream(dir / "bad.txt") << "grow phantom\n# fine so far\ntune spec.json -o x\n";
  CliRun r = testing::runCli(dir, "batch " + q(dir / "bad.txt") + " -o " + q(dir / "out"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("line 3"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out" / "summary.csv")) << "nothing runs from a bad list";
  std::ofstream(dir / "quote.txt") << "render 'phantom -o x.png\n";
  r = testing::runCli(dir, "batch " + q(dir / "quote.txt") + " -o " + q(dir / "out"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unbalanced"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace seed
