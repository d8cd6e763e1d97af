// SPDX-License-Identifier: MIT
// `tf export` and `--tf`: a preset exported from a session renders, imported, the same bytes as
// the session's own transfer function; bad preset files exit 2 naming the file and JSON pointer.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::CliRun;

fs::path testDir() { return testing::cliTestDir("seedlings_cli_tf_", true); }

std::string bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

const std::string kSmall = testing::smallPhantomFlags(48, 40);

TEST(CliTf, ExportThenImportRendersTheSameImageBitForBit) {
  const fs::path dir = testDir();
  const std::string preset = (dir / "translucent.json").string();
  CliRun r = testing::runCli(dir, "tf export phantom translucent -o \"" + preset + "\"" + kSmall);
  ASSERT_EQ(r.code, 0) << r.err;
  const json p = json::parse(bytes(preset));
  ASSERT_TRUE(p.is_array() && p.size() == 1u) << p.dump();
  EXPECT_EQ(p[0]["Name"], "translucent");
  EXPECT_EQ(p[0]["ColorSpace"], "RGB");
  EXPECT_EQ(p[0]["Points"].size() % 4, 0u);
  EXPECT_EQ(p[0]["RGBPoints"].size() % 4, 0u);

  // The shipped session's active TF is "opaque": the preset must switch to "translucent".
  r = testing::runCli(dir, "render phantom" + kSmall + " -o \"" + (dir / "own.png").string() +
                               "\" --set /activeTransferFunction=translucent");
  ASSERT_EQ(r.code, 0) << r.err;
  r = testing::runCli(
      dir, "render phantom" + kSmall + " --tf \"" + preset + "\" -o \"" + (dir / "preset.png").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  r = testing::runCli(dir, "render phantom" + kSmall + " -o \"" + (dir / "opaque.png").string() + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(bytes(dir / "own.png"), bytes(dir / "preset.png"));
  EXPECT_NE(bytes(dir / "own.png"), bytes(dir / "opaque.png")) << "the test must tell the TFs apart";

  // grow takes it too, and a saved session holds the preset as its active TF.
  const std::string saved = (dir / "grown.json").string();
  r = testing::runCli(dir, "grow phantom" + kSmall + " --steps 200 --tf \"" + preset + "\" --save \"" + saved + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(bytes(saved));
  EXPECT_EQ(s["activeTransferFunction"], "translucent");
}

TEST(CliTf, RenamedPresetBecomesANewActiveTransferFunction) {
  const fs::path dir = testDir();
  const std::string preset = (dir / "p.json").string();
  ASSERT_EQ(testing::runCli(dir, "tf export phantom opaque -o \"" + preset + "\"").code, 0);
  json p = json::parse(bytes(preset));
  p[0]["Name"] = "from paraview";
  std::ofstream(preset) << p.dump();
  const std::string saved = (dir / "s.json").string();
  const CliRun r =
      testing::runCli(dir, "grow phantom" + kSmall + " --steps 100 --tf \"" + preset + "\" --save \"" + saved + "\"");
  ASSERT_EQ(r.code, 0) << r.err;
  const json s = json::parse(bytes(saved));
  EXPECT_EQ(s["activeTransferFunction"], "from paraview");
  EXPECT_EQ(s["transferFunctions"]["from paraview"], s["transferFunctions"]["opaque"]);
}

TEST(CliTf, BadPresetsAndNamesExitTwoWithFileAndPointer) {
  const fs::path dir = testDir();
  const std::string bad = (dir / "bad.json").string();
  std::ofstream(bad) << R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0.5, 9, 1, 0.5, 0]}])";
  for (const std::string& cmd :
       {"render phantom -o \"" + (dir / "x.png").string() + "\"", std::string("grow phantom")}) {
    SCOPED_TRACE(cmd);
    const CliRun r = testing::runCli(dir, cmd + kSmall + " --tf \"" + bad + "\"");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind(bad + ": /0/Points/3: sharpness 0.5 is not supported", 0), 0u) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "x.png"));
  CliRun r = testing::runCli(dir, "tf export phantom nosuch -o \"" + (dir / "p.json").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("/transferFunctions/nosuch: no such transfer function (known: opaque, translucent)"),
            std::string::npos)
      << r.err;
  r = testing::runCli(dir, "tf export phantom opaque -o \"" + (dir / "p.txt").string() + "\"");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("accepted: .json"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "p.json"));
  EXPECT_FALSE(fs::exists(dir / "p.txt"));
}

}  // namespace
}  // namespace seed
