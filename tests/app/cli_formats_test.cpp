// SPDX-License-Identifier: MIT
// Every output file's format follows its extension (render -o, grow --video), and an unknown
// extension exits 2 listing the accepted ones before any work: the input is not even opened.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "engine/io/image.h"
#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;

fs::path testDir() { return testing::cliTestDir("seedlings_cli_formats_", true); }

std::string head(const fs::path& file, size_t n) {
  std::ifstream in(file, std::ios::binary);
  std::string bytes(std::istreambuf_iterator<char>(in), {});
  return bytes.substr(0, n);
}

const std::string kSmall = testing::smallPhantomFlags(32, 24);

TEST(CliFormats, RenderWritesTheFormatItsExtensionNames) {
  const fs::path dir = testDir();
  struct Case {
    const char* name;
    std::string magic;
  };
  for (const Case& c :
       {Case{"r.png", "\x89PNG"}, Case{"r.jpg", "\xff\xd8\xff"}, Case{"r.jpeg", "\xff\xd8\xff"},
        Case{"r.tif", std::string("II*\0", 4)}, Case{"r.tiff", std::string("II*\0", 4)}, Case{"r.bmp", "BM"}}) {
    SCOPED_TRACE(c.name);
    const CliRun r = testing::runCli(dir, "render phantom" + kSmall + " -o \"" + (dir / c.name).string() + "\"");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(head(dir / c.name, c.magic.size()), c.magic);
    Result<Image> back = readImage(dir / c.name);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(back->width, 32);
    EXPECT_EQ(back->height, 24);
  }
  // Lossless formats hold the same pixels.
  Result<Image> png = readImage(dir / "r.png"), tif = readImage(dir / "r.tif"), bmp = readImage(dir / "r.bmp");
  ASSERT_TRUE(png.ok() && tif.ok() && bmp.ok());
  EXPECT_EQ(compareImages(*png, *tif).maxAbs, 0.0);
  EXPECT_EQ(compareImages(*png, *bmp).maxAbs, 0.0);
}

// The input does not exist: had the command opened it, the error would name it. The extension
// is checked first, so it names the output, and no file or temporary appears.
TEST(CliFormats, UnknownExtensionsExitTwoBeforeAnyWork) {
  const fs::path dir = testDir();
  const std::string missing = (dir / "no_such_session.json").string();
  struct Case {
    std::string args, output, accepted;
  };
  for (const Case& c : {Case{"render \"" + missing + "\" -o", "x.gif", ".png, .jpg, .jpeg, .tif, .tiff, .bmp"},
                        Case{"render \"" + missing + "\" -o", "x", ".png, .jpg, .jpeg, .tif, .tiff, .bmp"},
                        Case{"grow \"" + missing + "\" --video", "x.webm", ".mp4, .avi, .mkv"},
                        Case{"grow \"" + missing + "\" --video", "x.png", ".mp4, .avi, .mkv"}}) {
    SCOPED_TRACE(c.args + " " + c.output);
    const std::string out = (dir / c.output).string();
    const CliRun r = testing::runCli(dir, c.args + " \"" + out + "\"");
    EXPECT_EQ(r.code, 2);
    EXPECT_EQ(r.err.rfind(out + ": ", 0), 0u) << r.err;
    EXPECT_NE(r.err.find("accepted: " + c.accepted), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("no_such_session"), std::string::npos) << "the input was opened: " << r.err;
  }
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    EXPECT_TRUE(name == "stdout" || name == "stderr") << "left behind: " << name;
  }
}

TEST(CliFormats, GrowVideoContainerFollowsTheExtension) {
  const fs::path dir = testDir();
  struct Case {
    const char* name;
    size_t at;
    std::string magic;
  };
  for (const Case& c : {Case{"g.avi", 8, "AVI "}, Case{"g.mkv", 0, "\x1a\x45\xdf\xa3"}, Case{"g.mp4", 4, "ftyp"}}) {
    SCOPED_TRACE(c.name);
    const CliRun r = testing::runCli(
        dir, "grow phantom" + kSmall + " --steps 300 --every 100 --video \"" + (dir / c.name).string() + "\"");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(head(dir / c.name, c.at + c.magic.size()).substr(c.at), c.magic);
    EXPECT_EQ(r.err.find("mp4v"), std::string::npos) << "H.264 (or MJPEG for .avi) was written: " << r.err;
  }
}

}  // namespace
}  // namespace seed
