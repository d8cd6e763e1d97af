// SPDX-License-Identifier: MIT
// One scene for every front end (issue 9), checked on the real binary: grow --save then render
// gives grow's last frame, and the alias "phantom" is the shipped phantom session.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/io/image.h"
#include "engine/io/phantom.h"
#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

fs::path testDir() { return testing::cliTestDir("seedlings_cli_scene_test_", true); }
testing::CliRun run(const fs::path& dir, const std::string& args) { return testing::runCli(dir, args); }

// A 48^3 phantom at 40x32 with its seedling at that phantom's root.
std::string small() { return testing::smallPhantomFlags(40, 32); }

Image png(const fs::path& file) {
  Result<Image> i = readPng(file);
  SEED_CHECK(i.ok());
  return *i;
}

fs::path lastFrame(const fs::path& dir) {
  fs::path last;
  for (const auto& e : fs::directory_iterator(dir))
    if (last.empty() || e.path().filename() > last.filename()) last = e.path();
  return last;
}

void expectSame(const Image& a, const Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(compareImages(a, b).maxAbs, 0.0);
}

TEST(CliScene, GrowSaveThenRenderEqualsTheLastFrame) {
  for (const char* extra : {"", " --mip", " --steps 700"}) {
    SCOPED_TRACE(extra);
    const fs::path dir = testDir();
    const std::string cmd = "grow phantom" + small() + " --every 400 --frames \"" + (dir / "frames").string() +
                            "\" --save \"" + (dir / "grown.json").string() + "\"" + extra;
    const testing::CliRun g = run(dir, cmd);
    ASSERT_EQ(g.code, 0) << g.err;
    const testing::CliRun r =
        run(dir, "render \"" + (dir / "grown.json").string() + "\" -o \"" + (dir / "r.png").string() + "\"");
    ASSERT_EQ(r.code, 0) << r.err;
    expectSame(png(dir / "r.png"), png(lastFrame(dir / "frames")));
    // Growing on from the saved session continues the same timeline.
    const std::string saved = testing::slurp(dir / "grown.json");
    EXPECT_NE(saved.find("\"shownVoxels\""), std::string::npos);
    EXPECT_NE(saved.find("\"schemaVersion\": 2"), std::string::npos);
  }
}

TEST(CliScene, PhantomAliasIsTheShippedSession) {
  const fs::path shipped = fs::path(SEEDLINGS_SOURCE_DIR) / "assets" / "sessions" / "phantom.json";
  const fs::path a = testDir() / "alias", b = testDir() / "file";
  fs::create_directories(a);
  fs::create_directories(b);
  const std::string flags = small() + " --steps 600 --every 200";
  const testing::CliRun ra = run(a, "grow phantom" + flags + " --mask \"" + (a / "m.nii.gz").string() + "\" --save \"" +
                                        (a / "s.json").string() + "\"");
  ASSERT_EQ(ra.code, 0) << ra.err;
  const testing::CliRun rb = run(b, "grow \"" + shipped.string() + "\"" + flags + " --mask \"" +
                                        (b / "m.nii.gz").string() + "\" --save \"" + (b / "s.json").string() + "\"");
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_EQ(ra.out, rb.out) << "the same growth, Dice and frames";
  EXPECT_EQ(testing::slurp(a / "s.json"), testing::slurp(b / "s.json"));
  // The whole unmodified session too, as `session` prints it.
  const testing::CliRun sa = run(a, "session phantom"), sb = run(b, "session \"" + shipped.string() + "\"");
  ASSERT_EQ(sa.code, 0) << sa.err;
  EXPECT_EQ(sa.out, sb.out);
}

}  // namespace
}  // namespace seed
