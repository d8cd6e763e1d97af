// SPDX-License-Identifier: MIT
#include "engine/io/image.h"
#include "engine/render/reference_renderer.h"

#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace seed {
namespace {

namespace fs = std::filesystem;

// A fresh, empty folder per test, removed afterwards.
class TempFolder {
 public:
  explicit TempFolder(const std::string& tag) {
    path_ = fs::temp_directory_path() / ("seed_image_test_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempFolder() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Distinct values in every channel so a swapped R/B or a transposed layout shows up.
Image gradientImage(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      im.at(x, y) = glm::vec4(float(x) / float(w - 1), float(y) / float(h - 1),
                              0.25f + 0.5f * float((x * 7 + y * 3) % 11) / 10.0f, 1.0f - float(x + y) / float(w + h));
  return im;
}

Image noiseImage(int w, int h, uint32_t seed) {
  std::mt19937 rng(seed);
  Image im(w, h);
  for (glm::vec4& p : im.pixels)
    p = glm::vec4(float(rng() % 256) / 255.0f, float(rng() % 256) / 255.0f, float(rng() % 256) / 255.0f, 1.0f);
  return im;
}

TEST(CompareImages, IdenticalImagesHaveInfinitePsnr) {
  const Image a = gradientImage(17, 9);
  const ImageDifference d = compareImages(a, a);
  EXPECT_EQ(d.rmse, 0.0);
  EXPECT_EQ(d.maxAbs, 0.0);
  EXPECT_TRUE(std::isinf(d.psnrDb) && d.psnrDb > 0);
  EXPECT_EQ(d.fractionOver, 0.0);
  EXPECT_TRUE(d.finite);
}

TEST(CompareImages, KnownDeltaGivesExactMetrics) {
  // 4 pixels; one pixel's red channel differs by 0.5, another's blue by 0.25; alpha differs too
  // but must not count. rmse = sqrt((0.25 + 0.0625) / 12); PSNR = 20 log10(1/rmse).
  Image a(2, 2), b(2, 2);
  for (glm::vec4& p : a.pixels) p = glm::vec4(0.25f, 0.5f, 0.5f, 1.0f);
  b = a;
  b.at(1, 0).r += 0.5f;
  b.at(0, 1).b -= 0.25f;
  b.at(1, 1).a = 0.0f;
  const ImageDifference d = compareImages(a, b, 0.3);
  const double expectedRmse = std::sqrt((0.25 + 0.0625) / 12.0);
  EXPECT_NEAR(d.rmse, expectedRmse, 1e-12);
  EXPECT_NEAR(d.maxAbs, 0.5, 1e-12);
  EXPECT_NEAR(d.psnrDb, 20.0 * std::log10(1.0 / expectedRmse), 1e-9);
  EXPECT_DOUBLE_EQ(d.fractionOver, 0.25);  // only the 0.5 delta exceeds 0.3
  EXPECT_DOUBLE_EQ(compareImages(a, b, 0.2).fractionOver, 0.5);
  EXPECT_DOUBLE_EQ(compareImages(a, b, 0.5).fractionOver, 0.0);  // strictly over
  EXPECT_TRUE(d.finite);
}

TEST(CompareImages, NonFiniteValuesAreFlaggedAndFailTolerances) {
  Image a = gradientImage(5, 5);
  Image b = a;
  b.at(2, 3).g = std::numeric_limits<float>::quiet_NaN();
  ImageDifference d = compareImages(a, b);
  EXPECT_FALSE(d.finite);
  EXPECT_FALSE(d.rmse < 1.0);  // any stated tolerance fails
  EXPECT_GT(d.fractionOver, 0.0);
  Image c = a;
  c.at(0, 0).a = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(compareImages(c, a).finite);
}

TEST(Png, RoundTripWithinOneQuantizationStep) {
  TempFolder folder("roundtrip");
  const Image im = gradientImage(31, 13);
  for (bool withAlpha : {false, true}) {
    const fs::path file = folder.path() / (withAlpha ? "rgba.png" : "rgb.png");
    ASSERT_TRUE(writePng(im, file, withAlpha).ok());
    Result<Image> back = readPng(file);
    ASSERT_TRUE(back.ok()) << back.error().message();
    ASSERT_EQ(back->width, 31);
    ASSERT_EQ(back->height, 13);
    // Rounding to nearest gives <= 0.5/255; allow a full step.
    const ImageDifference d = compareImages(im, *back);
    EXPECT_LE(d.maxAbs, 1.0 / 255.0 + 1e-6) << "withAlpha=" << withAlpha;
    for (int y = 0; y < im.height; ++y)
      for (int x = 0; x < im.width; ++x) {
        const float expectedAlpha = withAlpha ? im.at(x, y).a : 1.0f;
        ASSERT_NEAR(back->at(x, y).a, expectedAlpha, 1.0 / 255.0 + 1e-6) << x << "," << y;
      }
  }
}

TEST(Png, ChannelOrderIsRgbAndValuesAreClamped) {
  TempFolder folder("order");
  Image im(3, 1);
  im.at(0, 0) = glm::vec4(1, 0, 0, 1);
  im.at(1, 0) = glm::vec4(0, 0, 1, 1);
  im.at(2, 0) = glm::vec4(2.0f, -1.0f, std::numeric_limits<float>::quiet_NaN(), 1);
  const fs::path file = folder.path() / "order.png";
  ASSERT_TRUE(writePng(im, file).ok());
  Result<Image> back = readPng(file);
  ASSERT_TRUE(back.ok());
  EXPECT_EQ(back->at(0, 0), glm::vec4(1, 0, 0, 1));
  EXPECT_EQ(back->at(1, 0), glm::vec4(0, 0, 1, 1));
  EXPECT_EQ(back->at(2, 0), glm::vec4(1, 0, 0, 1));  // clamped high, clamped low, NaN -> 0
}

TEST(Png, MissingFolderFailsCleanly) {
  TempFolder folder("missing");
  const fs::path file = folder.path() / "no_such_folder" / "out.png";
  Status s = writePng(gradientImage(4, 4), file);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().file, file.string());
  EXPECT_NE(s.error().reason.find("folder"), std::string::npos) << s.error().reason;
  EXPECT_FALSE(fs::exists(folder.path() / "no_such_folder"));
}

TEST(Png, ReadingMissingOrCorruptFileIsAnError) {
  TempFolder folder("read");
  Result<Image> missing = readPng(folder.path() / "absent.png");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, (folder.path() / "absent.png").string());
  const fs::path junk = folder.path() / "junk.png";
  std::ofstream(junk) << "this is not a png";
  EXPECT_FALSE(readPng(junk).ok());
}

TEST(Png, OverwriteReplacesAndLeavesNoTemporaries) {
  TempFolder folder("overwrite");
  const fs::path file = folder.path() / "out.png";
  ASSERT_TRUE(writePng(gradientImage(8, 8), file).ok());
  const Image second = noiseImage(8, 8, 3);
  ASSERT_TRUE(writePng(second, file).ok());
  Result<Image> back = readPng(file);
  ASSERT_TRUE(back.ok());
  EXPECT_LE(compareImages(second, *back).maxAbs, 1.0 / 255.0 + 1e-6);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(folder.path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "out.png");
  }
  EXPECT_EQ(entries, 1);
}

// The write fails part way (a file size limit makes write(2) return EFBIG; we run as root, so a
// read-only folder would not stop us). The older file must survive byte for byte.
TEST(Png, FailedWriteLeavesExistingFileIntact) {
  TempFolder folder("failed");
  const fs::path file = folder.path() / "keep.png";
  ASSERT_TRUE(writePng(gradientImage(16, 16), file).ok());
  const std::string before = readBytes(file);
  ASSERT_FALSE(before.empty());
  const rlim_t limitBytes = 4096;
  ASSERT_LT(before.size(), limitBytes);

  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit limit{limitBytes, limitBytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) ::_exit(3);
    // Incompressible 256x256 RGB: far larger than the limit once encoded.
    Status s = writePng(noiseImage(256, 256, 7), file);
    ::_exit(s.ok() ? 1 : 0);
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "writePng should report the failed write";
  EXPECT_EQ(readBytes(file), before);
  int entries = 0;
  for (const auto& e : fs::directory_iterator(folder.path())) {
    ++entries;
    EXPECT_EQ(e.path().filename(), "keep.png") << "temporary left behind";
  }
  EXPECT_EQ(entries, 1);
}

TEST(Png, EmptyImageIsAnError) {
  TempFolder folder("empty");
  EXPECT_FALSE(writePng(Image(), folder.path() / "empty.png").ok());
  EXPECT_FALSE(fs::exists(folder.path() / "empty.png"));
}

TEST(Hconcat, PlacesImagesSideBySide) {
  const Image a = gradientImage(3, 4);
  const Image b = noiseImage(5, 4, 1);
  const Image c = hconcat(a, b);
  ASSERT_EQ(c.width, 8);
  ASSERT_EQ(c.height, 4);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 3; ++x) EXPECT_EQ(c.at(x, y), a.at(x, y));
    for (int x = 0; x < 5; ++x) EXPECT_EQ(c.at(3 + x, y), b.at(x, y));
  }
}

}  // namespace
}  // namespace seed
