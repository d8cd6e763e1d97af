// SPDX-License-Identifier: MIT
#pragma once
// Linear RGBA float images, their comparison metrics and image files (the format follows the
// file's extension).
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"

namespace seed {

struct Image {
  int width = 0, height = 0;
  std::vector<glm::vec4> pixels;  // row-major, y = 0 at the top; rgb premultiplied over background
  Image() = default;
  Image(int w, int h) : width(w), height(h), pixels(size_t(w) * h, glm::vec4(0.0f)) {}
  glm::vec4& at(int x, int y) { return pixels[size_t(y) * width + x]; }
  const glm::vec4& at(int x, int y) const { return pixels[size_t(y) * width + x]; }
};

struct ImageDifference {
  double rmse = 0;          // over rgb channels, in [0,1] units
  double maxAbs = 0;        // largest |delta| over rgb
  double psnrDb = 0;        // 20 log10(1 / rmse); +inf when identical
  double fractionOver = 0;  // fraction of pixels whose max rgb |delta| exceeds `threshold`
  bool finite = true;       // false if either image holds NaN/Inf
};
// SEED_CHECKs equal sizes.
ImageDifference compareImages(const Image& a, const Image& b, double threshold = 2.0 / 255.0);

// Image file formats, picked by the extension (case-insensitive): .png, .jpg/.jpeg (quality 95,
// no alpha), .tif/.tiff, .bmp.
enum class ImageFormat { Png, Jpeg, Tiff, Bmp };
inline constexpr const char* kImageExtensions = ".png, .jpg, .jpeg, .tif, .tiff, .bmp";
// The format `file`'s extension names, else Error{file, "", "unknown image extension ...;
// accepted: <kImageExtensions>"}. Cheap: callers check output paths before any work.
Result<ImageFormat> imageFormatFor(const std::filesystem::path& file);
const char* imageFormatName(ImageFormat format);  // "png", "jpeg", "tiff", "bmp"

// 8-bit sRGB-free (linear values clamped to [0,1]) file in the format of its extension; RGB or
// with alpha (dropped for JPEG). Written to a temporary name and renamed, so a failure leaves an
// older file intact.
Status writeImage(const Image& image, const std::filesystem::path& file, bool withAlpha = false);
// PNG data whatever the extension (frame sequences, plots).
Status writePng(const Image& image, const std::filesystem::path& file, bool withAlpha = false);
// Any of the formats above (by content, not by name); gray, RGB or RGBA, 8 or 16 bit.
Result<Image> readImage(const std::filesystem::path& file);
inline Result<Image> readPng(const std::filesystem::path& file) { return readImage(file); }
// Side by side, for comparisons (heights must match).
Image hconcat(const Image& a, const Image& b);

}  // namespace seed
