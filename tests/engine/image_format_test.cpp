// SPDX-License-Identifier: MIT
// Output formats follow the extension: the bytes written are that format (magic numbers), read
// back to the image, and an unknown extension is refused before anything is written.
#include <unistd.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>

#include "engine/io/image.h"
#include "engine/io/video_writer.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

fs::path freshDir(const std::string& tag) {
  const fs::path dir = fs::temp_directory_path() / ("seed_format_test_" + tag + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string readBytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Smooth in x and y (JPEG keeps it within a few levels), distinct per channel.
Image rampImage(int w, int h) {
  Image im(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) im.at(x, y) = glm::vec4(float(x) / float(w - 1), float(y) / float(h - 1), 0.5f, 1.0f);
  return im;
}

float quantized(float v) { return float(int(v * 255.0f + 0.5f)) / 255.0f; }

struct Magic {
  const char* extension;
  ImageFormat format;
  std::string head;  // the file's first bytes
  bool lossless;
};

std::vector<Magic> imageMagics() {
  return {{".png", ImageFormat::Png, "\x89PNG\r\n\x1a\n", true},
          {".jpg", ImageFormat::Jpeg, "\xff\xd8\xff", false},
          {".jpeg", ImageFormat::Jpeg, "\xff\xd8\xff", false},
          {".JPG", ImageFormat::Jpeg, "\xff\xd8\xff", false},
          {".tif", ImageFormat::Tiff, std::string("II*\0", 4), true},
          {".tiff", ImageFormat::Tiff, std::string("II*\0", 4), true},
          {".bmp", ImageFormat::Bmp, "BM", true}};
}

TEST(ImageFormat, EachExtensionWritesItsFormatAndReadsBack) {
  const fs::path dir = freshDir("images");
  const Image im = rampImage(40, 24);
  for (const Magic& m : imageMagics()) {
    SCOPED_TRACE(m.extension);
    const fs::path file = dir / (std::string("out") + m.extension);
    Result<ImageFormat> f = imageFormatFor(file);
    ASSERT_TRUE(f.ok());
    EXPECT_EQ(*f, m.format);
    ASSERT_TRUE(writeImage(im, file).ok());
    const std::string bytes = readBytes(file);
    ASSERT_GE(bytes.size(), m.head.size());
    // TIFF may be big-endian ("MM\0*") too; OpenCV's libtiff writes little-endian on x86.
    EXPECT_EQ(bytes.substr(0, m.head.size()), m.head);
    Result<Image> back = readImage(file);
    ASSERT_TRUE(back.ok()) << back.error().message();
    ASSERT_EQ(back->width, 40);
    ASSERT_EQ(back->height, 24);
    float worst = 0;
    for (size_t i = 0; i < im.pixels.size(); ++i)
      for (int c = 0; c < 3; ++c) {
        const float want = m.lossless ? quantized(im.pixels[i][c]) : im.pixels[i][c];
        worst = std::max(worst, std::abs(back->pixels[i][c] - want));
      }
    // Lossless: the 8-bit value (1e-6: k * (1/255) against k / 255 in float, far below the
    // 1/255 of one level). JPEG at quality 95 on a smooth ramp: a few levels.
    EXPECT_LE(worst, m.lossless ? 1e-6f : 8.0f / 255.0f);
  }
}

TEST(ImageFormat, JpegIsNotPngWhateverTheCallerAsksForAlpha) {
  const fs::path dir = freshDir("alpha");
  ASSERT_TRUE(writeImage(rampImage(8, 8), dir / "a.jpg", /*withAlpha=*/true).ok());
  EXPECT_EQ(readBytes(dir / "a.jpg").substr(0, 3), "\xff\xd8\xff");
  ASSERT_TRUE(writeImage(rampImage(8, 8), dir / "a.tiff", /*withAlpha=*/true).ok());
  EXPECT_EQ(readBytes(dir / "a.tiff").substr(0, 4), std::string("II*\0", 4));
}

TEST(ImageFormat, UnknownExtensionIsRefusedListingTheAcceptedOnesAndWritesNothing) {
  const fs::path dir = freshDir("unknown");
  for (const char* name : {"x.gif", "x.webp", "x", "x.png.txt"}) {
    SCOPED_TRACE(name);
    Result<ImageFormat> f = imageFormatFor(dir / name);
    ASSERT_FALSE(f.ok());
    const std::string message = f.error().message();
    for (const char* ext : {".png", ".jpg", ".jpeg", ".tif", ".tiff", ".bmp"})
      EXPECT_NE(message.find(ext), std::string::npos) << message;
    Status st = writeImage(rampImage(4, 4), dir / name);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error(), f.error());
  }
  EXPECT_TRUE(fs::is_empty(dir)) << "no file and no temporary";
  // PNG data whatever the name, for callers that mean PNG (frame sequences).
  ASSERT_TRUE(writePng(rampImage(4, 4), dir / "frame.dat").ok());
  EXPECT_EQ(readBytes(dir / "frame.dat").substr(0, 4), "\x89PNG");
}

bool contains(const std::string& bytes, const std::string& what) { return bytes.find(what) != std::string::npos; }

TEST(VideoFormat, EachExtensionWritesItsContainerAndCodec) {
  const fs::path dir = freshDir("videos");
  for (const char* ext : {".mp4", ".avi", ".mkv", ".MP4"}) {
    SCOPED_TRACE(ext);
    const fs::path file = dir / (std::string("v") + ext);
    Result<VideoWriter> v = VideoWriter::open(file, 33, 24, 30.0);  // odd width: padded
    ASSERT_TRUE(v.ok()) << v.error().message();
    for (int i = 0; i < 6; ++i) ASSERT_TRUE(v->write(rampImage(33, 24)).ok());
    ASSERT_TRUE(v->finish().ok());  // finish() decodes the file back: 6 frames
    const std::string bytes = readBytes(file);
    ASSERT_GT(bytes.size(), 64u);
    Result<VideoFormat> format = videoFormatFor(file);
    ASSERT_TRUE(format.ok());
    switch (*format) {
      case VideoFormat::Mp4:
        EXPECT_EQ(bytes.substr(4, 4), "ftyp");  // ISO base media: a box named ftyp first
        EXPECT_EQ(v->codec(), "h264") << "Debian's FFmpeg has libx264";
        EXPECT_TRUE(contains(bytes, "avc1")) << "the H.264 sample entry";
        break;
      case VideoFormat::Avi:
        EXPECT_EQ(bytes.substr(0, 4), "RIFF");
        EXPECT_EQ(bytes.substr(8, 4), "AVI ");
        EXPECT_EQ(v->codec(), "mjpeg");
        EXPECT_TRUE(contains(bytes, "MJPG")) << "the stream's handler";
        EXPECT_TRUE(contains(bytes, "\xff\xd8\xff")) << "JPEG frames";
        break;
      case VideoFormat::Mkv:
        EXPECT_EQ(bytes.substr(0, 4), "\x1a\x45\xdf\xa3");  // EBML
        EXPECT_TRUE(contains(bytes, "matroska"));
        EXPECT_EQ(v->codec(), "h264");
        EXPECT_TRUE(contains(bytes, "V_MPEG4/ISO/AVC")) << "the Matroska codec id of H.264";
        break;
    }
  }
}

TEST(VideoFormat, UnknownExtensionIsRefusedListingTheAcceptedOnesAndWritesNothing) {
  const fs::path dir = freshDir("video_unknown");
  for (const char* name : {"v.webm", "v.gif", "v"}) {
    SCOPED_TRACE(name);
    Result<VideoWriter> v = VideoWriter::open(dir / name, 16, 16, 30.0);
    ASSERT_FALSE(v.ok());
    const std::string message = v.error().message();
    for (const char* ext : {".mp4", ".avi", ".mkv"}) EXPECT_NE(message.find(ext), std::string::npos) << message;
    EXPECT_EQ(v.error(), videoFormatFor(dir / name).error());
  }
  EXPECT_TRUE(fs::is_empty(dir));
}

}  // namespace
}  // namespace seed
