// SPDX-License-Identifier: MIT
// What seedlings-cli says: subcommand errors, --version, each subcommand's --help (only options it
// takes, with defaults), and the --json reports, read back with a real JSON parser.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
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

fs::path testDir() { return testing::cliTestDir("seedlings_cli_output_", false); }
CliRun cli(const std::string& args) { return testing::runCli(testDir(), args); }

// The shipped phantom session's seed is the 128^3 phantom's root; (20, 20, 5) lies in the 48^3 one's vessel.
constexpr const char* kSmall =
    " --set /camera/width=32 --set /camera/height=32 --set /dataset/phantom/size=48 --set "
    "/seedlings/0/growth/seedVoxel=[20,21,5]";

// The "Subcommands:" section of the top-level help.
std::vector<std::string> subcommands() {
  const CliRun r = cli("--help");
  std::vector<std::string> out;
  const size_t at = r.out.find("Subcommands:");
  if (at == std::string::npos) return out;
  const std::regex row(R"(^  ([a-z][a-z-]*)\s)");
  std::string rest = r.out.substr(at);
  std::smatch m;
  std::istringstream in(rest);
  std::getline(in, rest);  // the "Subcommands:" line
  for (std::string line; std::getline(in, line) && !line.empty();)
    if (std::regex_search(line, m, row)) out.push_back(m[1]);
  return out;
}

TEST(CliOutput, UnknownSubcommandSaysSoAndListsTheValidOnes) {
  const CliRun r = cli("bogus");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("unknown subcommand 'bogus'"), std::string::npos) << r.err;
  for (const char* name : {"info", "render", "grow", "tune", "accuracy", "scaling"})
    EXPECT_NE(r.err.find(name), std::string::npos) << name << " not listed: " << r.err;
  const CliRun none = cli("");
  EXPECT_EQ(none.code, 2);
  EXPECT_NE(none.err.find("a subcommand is required: info, render"), std::string::npos) << none.err;
}

// A folder without DICOM: our one line, and nothing from ITK or GDCM before it.
TEST(CliOutput, InfoOnAFolderWithoutDicomPrintsOnlyOurError) {
  const fs::path empty = testDir() / "no_dicom_here";
  fs::create_directories(empty);
  const CliRun r = cli("info \"" + empty.string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err.rfind(empty.string() + ": ", 0), 0u) << r.err;
  EXPECT_EQ(r.err.find("WARNING"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.find(": : "), std::string::npos) << "an empty field: " << r.err;
}

TEST(CliOutput, VersionIsTheProjectVersion) {
  const CliRun r = cli("--version");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::regex_search(r.out, std::regex(R"(^seedlings-cli \d+\.\d+\.\d+)"))) << r.out;
}

// Each option a subcommand's help mentions (options list, footer, examples) must be one it takes.
// Probe: the subcommand with placeholders for what it requires, then OPTION placeholder
// --zz-probe. CLI11 stops before anything runs: it names every argument it did not expect (the
// probe always; OPTION and its placeholder only when the subcommand does not take OPTION), or,
// when OPTION's value must be a number, says so naming OPTION.
TEST(CliOutput, EachSubcommandHelpListsOnlyOptionsItTakes) {
  const std::vector<std::string> subs = subcommands();
  ASSERT_EQ(subs.size(), 12u);
  const std::regex optionToken(R"((^|[\s,\[(])(--?[a-z][a-z-]*))");
  const std::regex requiredPositional(R"(^  ([A-Z][A-Z_]*) \S+ REQUIRED)");
  const std::regex requiredOption(R"(^  (?:-[a-z],)?(--[a-z-]+) \S+ REQUIRED)");
  for (std::string sub : subs) {
    if (sub == "tf") sub = "tf export";  // a group: its one subcommand takes the options
    SCOPED_TRACE(sub);
    const CliRun help = cli(sub + " --help");
    ASSERT_EQ(help.code, 0) << help.err;
    std::string base = sub;
    std::set<std::string> options;
    bool takesSession = false;
    std::istringstream in(help.out);
    for (std::string line; std::getline(in, line);) {
      std::smatch m;
      if (std::regex_search(line, m, requiredPositional)) {
        base += " placeholder";
        takesSession = takesSession || m[1] == "SESSION";
      }
      if (std::regex_search(line, m, requiredOption)) base += " " + m[1].str() + " placeholder";
      for (std::sregex_iterator it(line.begin(), line.end(), optionToken), end; it != end; ++it)
        options.insert((*it)[2]);
    }
    if (help.out.find("SESSION") != std::string::npos) {
      EXPECT_TRUE(takesSession) << "help mentions SESSION, which " << sub << " does not take:\n" << help.out;
    }
    options.erase("--help");
    EXPECT_FALSE(options.empty());
    for (const std::string& option : options) {
      // Short aliases (-o) are probed by their long name; required ones are in every probe.
      if (option.rfind("--", 0) != 0 || base.find(" " + option + " ") != std::string::npos) continue;
      const CliRun r = cli(base + " " + option + " placeholder --zz-probe");
      EXPECT_EQ(r.code, 2) << option << ": the probe must stop the run: " << r.err;
      const size_t unexpected = r.err.find("not expected");
      if (unexpected == std::string::npos) {
        EXPECT_NE(r.err.find(option), std::string::npos) << option << ": " << r.err;
        continue;
      }
      EXPECT_NE(r.err.find("--zz-probe", unexpected), std::string::npos) << r.err;
      EXPECT_EQ(r.err.find(option + " ", unexpected), std::string::npos)
          << sub << " --help mentions " << option << ", which it does not take: " << r.err;
    }
  }
  // The probe catches an option a subcommand does not take.
  const CliRun bad = cli("scaling -o placeholder --set --zz-probe");
  EXPECT_NE(bad.err.find("--set"), std::string::npos) << bad.err;
}

TEST(CliOutput, HelpShowsDefaults) {
  const CliRun bench = cli("bench --help");
  EXPECT_TRUE(std::regex_search(bench.out, std::regex(R"(--repeats [^\n]*=5\b)"))) << bench.out;
  const CliRun accuracy = cli("accuracy --help");
  EXPECT_TRUE(std::regex_search(accuracy.out, std::regex(R"(--size [^\n]*=192\b)"))) << accuracy.out;
  EXPECT_TRUE(std::regex_search(accuracy.out, std::regex(R"(--repeats [^\n]*=3\b)"))) << accuracy.out;
}

TEST(CliOutput, RenderAndGrowJsonSummaries) {
  const fs::path dir = testDir();
  const CliRun render = cli("render phantom --json -o \"" + (dir / "p.png").string() + "\"" + kSmall);
  ASSERT_EQ(render.code, 0) << render.err;
  const json r = json::parse(render.out);  // the whole of stdout is one document
  EXPECT_EQ(r["output"], (dir / "p.png").string());
  EXPECT_EQ(r["width"], 32);
  EXPECT_EQ(r["height"], 32);
  EXPECT_EQ(r["mode"], "composite");
  EXPECT_GT(r["ms"].get<double>(), 0.0);

  const CliRun grow =
      cli("grow phantom --json --every 100 --csv \"" + (dir / "g.csv").string() + "\"" + std::string(kSmall));
  ASSERT_EQ(grow.code, 0) << grow.err;
  const json g = json::parse(grow.out);
  EXPECT_GT(g["voxels"].get<int64_t>(), 200);
  EXPECT_EQ(g["csv"], (dir / "g.csv").string());
  const std::string csv = testing::slurp(dir / "g.csv");
  EXPECT_EQ(g["recorded_steps"].get<int64_t>(), int64_t(std::count(csv.begin(), csv.end(), '\n')) - 1);
  EXPECT_GE(g["vs_truth"]["dice"].get<double>(), 0.0);
  EXPECT_LE(g["vs_truth"]["dice"].get<double>(), 1.0);
}

// tune --json: stdout is one JSON document (the text line goes to stderr), the same as summary.json.
TEST(CliOutput, TuneJsonStdoutIsPureJson) {
  const fs::path dir = testDir();
  const json spec = {{"base", {{"growth", {{"maxVoxels", 2000}}}}},
                     {"grid", {{"weights", {{1, 0, 0}}}, {"material", {{600, 2000}}}, {"eligibility", {0.3, 0.5}}}},
                     {"datasets",
                      {{{"name", "train"}, {"phantom", {{"size", 40}, {"seed", 1}}}},
                       {{"name", "test"}, {"role", "test"}, {"phantom", {{"size", 40}, {"seed", 9}}}}}}};
  std::ofstream(dir / "spec.json") << spec.dump(2);
  const CliRun r = cli("tune \"" + (dir / "spec.json").string() + "\" --json -o \"" + (dir / "out").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const json out = json::parse(r.out);  // throws (fails) on any text around the JSON
  EXPECT_EQ(out, json::parse(testing::slurp(dir / "out" / "summary.json")));
  EXPECT_EQ(out["configurations"], 2);
  EXPECT_EQ(out["rows"], 4);
  EXPECT_NE(r.err.find("4 rows"), std::string::npos) << r.err;
  // Without --json: text, no JSON.
  const CliRun text = cli("tune \"" + (dir / "spec.json").string() + "\" -o \"" + (dir / "out2").string() + "\"");
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("mean train Dice"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find('{'), std::string::npos) << text.out;
}

// Without --every a step is recorded every max(50, grown/40) voxels: 50 at a time up to 2,000,
// then 2.5% of the size, so a video's length grows with the log of what was actually grown.
TEST(CliOutput, GrowDefaultCadenceFollowsTheGrowth) {
  const fs::path dir = testDir();
  // A ball (position only, everything eligible): it grows exactly --steps voxels.
  const CliRun r = cli("grow phantom --weights 0,0,1 --eligibility 0 --seed 24,24,24 --steps 6000 --csv \"" +
                       (dir / "ball.csv").string() + "\"" + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream csv(testing::slurp(dir / "ball.csv"));
  std::string line;
  std::getline(csv, line);  // header
  std::vector<int64_t> steps;
  while (std::getline(csv, line)) steps.push_back(std::stoll(line.substr(0, line.find(','))));
  ASSERT_GE(steps.size(), 3u);
  EXPECT_EQ(steps.front(), 0);
  EXPECT_EQ(steps.back(), 6000);
  for (size_t i = 1; i + 1 < steps.size(); ++i)
    EXPECT_EQ(steps[i] - steps[i - 1], std::max<int64_t>(50, steps[i - 1] / 40)) << "row " << i;
  // 40 records to 2,000, then 40 ln(3) = 44 more to 6,000 (a fixed 50 would give 120).
  EXPECT_NEAR(double(steps.size()), 1 + 40 + 40 * std::log(3.0), 3.0);
}

// Floats print as their shortest decimal: the session's 0.04 step stays 0.04 in every report.
TEST(CliOutput, FloatsPrintShortest) {
  const std::string set = " --set /sampling/stepVoxels=0.04 --set /camera/width=8 --set /camera/height=8";
  const CliRun stats = cli("cache-stats sphere --json" + set);
  ASSERT_EQ(stats.code, 0) << stats.err;
  EXPECT_NE(stats.out.find("\"step_voxels\": 0.04"), std::string::npos) << stats.out;
  EXPECT_EQ(json::parse(stats.out)["step_voxels"].get<double>(), 0.04);
  const CliRun text = cli("cache-stats sphere" + set);
  ASSERT_EQ(text.code, 0) << text.err;
  EXPECT_NE(text.out.find("step 0.04 voxels"), std::string::npos) << text.out;
}

}  // namespace
}  // namespace seed
