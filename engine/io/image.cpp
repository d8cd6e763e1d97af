// SPDX-License-Identifier: MIT
#include "engine/io/image.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <limits>
#include <string>
#include <system_error>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "engine/base/atomic_file.h"
#include "engine/base/check.h"

namespace seed {
namespace {

bool isFinite(const glm::vec4& p) {
  return std::isfinite(p.r) && std::isfinite(p.g) && std::isfinite(p.b) && std::isfinite(p.a);
}

// Linear [0,1] -> 8 bit, rounding to nearest; NaN maps to 0 so a broken pixel stays visible.
uint8_t toByte(float v) {
  if (!(v > 0.0f)) return 0;
  if (v >= 1.0f) return 255;
  return uint8_t(v * 255.0f + 0.5f);
}

std::string fileName(const std::filesystem::path& file) { return file.string(); }

std::string lowerExtension(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  return ext;
}

Status writeEncoded(const Image& image, const std::filesystem::path& file, ImageFormat format, bool withAlpha) {
  const std::string shown = fileName(file);
  SEED_CHECK_EQ(image.pixels.size(), size_t(image.width) * size_t(image.height));
  if (image.width <= 0 || image.height <= 0) return Error{shown, "", "image is empty"};
  std::error_code ec;
  const std::filesystem::path folder = file.parent_path().empty() ? std::filesystem::path(".") : file.parent_path();
  if (!std::filesystem::is_directory(folder, ec)) return Error{shown, "", "folder does not exist: " + folder.string()};
  if (format == ImageFormat::Jpeg) withAlpha = false;  // JPEG has no alpha channel

  std::vector<uchar> encoded;
  try {
    const int channels = withAlpha ? 4 : 3;
    cv::Mat mat(image.height, image.width, withAlpha ? CV_8UC4 : CV_8UC3);
    for (int y = 0; y < image.height; ++y) {
      uchar* row = mat.ptr<uchar>(y);
      for (int x = 0; x < image.width; ++x) {
        const glm::vec4& p = image.at(x, y);
        uchar* out = row + size_t(x) * channels;
        out[0] = toByte(p.b);  // OpenCV stores BGR(A)
        out[1] = toByte(p.g);
        out[2] = toByte(p.r);
        if (withAlpha) out[3] = toByte(p.a);
      }
    }
    std::vector<int> params;
    if (format == ImageFormat::Jpeg) params = {cv::IMWRITE_JPEG_QUALITY, 95};
    const std::string ext = std::string(".") + imageFormatName(format);
    if (!cv::imencode(ext, mat, encoded, params))
      return Error{shown, "", std::string(imageFormatName(format)) + " encoding failed"};
  } catch (const cv::Exception& e) {
    return Error{shown, "", std::string("OpenCV: ") + e.what()};
  } catch (const std::exception& e) {
    return Error{shown, "", e.what()};
  }

  // Encoded in memory, then written atomically: readers never see a half-written file and a
  // failed write leaves the old one intact.
  return writeFileAtomic(file, std::string_view(reinterpret_cast<const char*>(encoded.data()), encoded.size()));
}

}  // namespace

ImageDifference compareImages(const Image& a, const Image& b, double threshold) {
  SEED_CHECK_EQ(a.width, b.width);
  SEED_CHECK_EQ(a.height, b.height);
  SEED_CHECK_EQ(a.pixels.size(), b.pixels.size());
  ImageDifference d;
  const size_t n = a.pixels.size();
  double sumSq = 0;
  size_t over = 0;
  for (size_t i = 0; i < n; ++i) {
    const glm::vec4& pa = a.pixels[i];
    const glm::vec4& pb = b.pixels[i];
    if (!isFinite(pa) || !isFinite(pb)) {
      d.finite = false;
      ++over;
      continue;
    }
    double pixelMax = 0;
    for (int c = 0; c < 3; ++c) {
      const double delta = std::abs(double(pa[c]) - double(pb[c]));
      sumSq += delta * delta;
      pixelMax = std::max(pixelMax, delta);
    }
    d.maxAbs = std::max(d.maxAbs, pixelMax);
    if (pixelMax > threshold) ++over;
  }
  d.fractionOver = n ? double(over) / double(n) : 0.0;
  if (!d.finite) {
    // A NaN anywhere must fail every tolerance a caller could state.
    d.rmse = d.maxAbs = std::numeric_limits<double>::infinity();
    d.psnrDb = -std::numeric_limits<double>::infinity();
    return d;
  }
  d.rmse = n ? std::sqrt(sumSq / (3.0 * double(n))) : 0.0;
  d.psnrDb = d.rmse > 0 ? 20.0 * std::log10(1.0 / d.rmse) : std::numeric_limits<double>::infinity();
  return d;
}

Result<ImageFormat> imageFormatFor(const std::filesystem::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".jpg" || ext == ".jpeg") return ImageFormat::Jpeg;
  if (ext == ".tif" || ext == ".tiff") return ImageFormat::Tiff;
  if (ext == ".bmp") return ImageFormat::Bmp;
  return Error{fileName(file), "",
               (ext.empty() ? std::string("no image extension") : "unknown image extension \"" + ext + "\"") +
                   "; accepted: " + kImageExtensions};
}

const char* imageFormatName(ImageFormat format) {
  switch (format) {
    case ImageFormat::Png:
      return "png";
    case ImageFormat::Jpeg:
      return "jpeg";
    case ImageFormat::Tiff:
      return "tiff";
    case ImageFormat::Bmp:
      return "bmp";
  }
  SEED_CHECK(false);
  return "";
}

Status writeImage(const Image& image, const std::filesystem::path& file, bool withAlpha) {
  Result<ImageFormat> format = imageFormatFor(file);
  if (!format) return format.error();
  return writeEncoded(image, file, *format, withAlpha);
}

Status writePng(const Image& image, const std::filesystem::path& file, bool withAlpha) {
  return writeEncoded(image, file, ImageFormat::Png, withAlpha);
}

Result<Image> readImage(const std::filesystem::path& file) {
  const std::string shown = fileName(file);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) return Error{shown, "", "file does not exist"};
  cv::Mat mat;
  try {
    mat = cv::imread(shown, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    return Error{shown, "", std::string("OpenCV: ") + e.what()};
  } catch (const std::exception& e) {
    return Error{shown, "", e.what()};
  }
  if (mat.empty()) return Error{shown, "", "not a readable image"};
  const int channels = mat.channels();
  const int depth = mat.depth();
  if ((depth != CV_8U && depth != CV_16U) || (channels != 1 && channels != 3 && channels != 4))
    return Error{shown, "", "unsupported pixel format (need 8/16-bit gray, RGB or RGBA)"};
  const float scale = depth == CV_8U ? 1.0f / 255.0f : 1.0f / 65535.0f;
  Image image(mat.cols, mat.rows);
  for (int y = 0; y < mat.rows; ++y) {
    for (int x = 0; x < mat.cols; ++x) {
      float c[4] = {0, 0, 0, 1};
      for (int ch = 0; ch < channels; ++ch) {
        const size_t at = size_t(x) * channels + ch;
        c[ch] = scale * (depth == CV_8U ? float(mat.ptr<uchar>(y)[at]) : float(mat.ptr<uint16_t>(y)[at]));
      }
      glm::vec4& p = image.at(x, y);
      if (channels == 1) {
        p = glm::vec4(c[0], c[0], c[0], 1.0f);
      } else {
        p = glm::vec4(c[2], c[1], c[0], channels == 4 ? c[3] : 1.0f);  // BGR(A) -> RGBA
      }
    }
  }
  return image;
}

Image hconcat(const Image& a, const Image& b) {
  SEED_CHECK_EQ(a.height, b.height);
  Image out(a.width + b.width, a.height);
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) out.at(x, y) = a.at(x, y);
    for (int x = 0; x < b.width; ++x) out.at(a.width + x, y) = b.at(x, y);
  }
  return out;
}

}  // namespace seed
