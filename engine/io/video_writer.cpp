// SPDX-License-Identifier: MIT
#include "engine/io/video_writer.h"

#include "engine/base/atomic_file.h"
#include "engine/base/memory_stage.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <exception>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/core/utils/logger.hpp>
#include <opencv2/videoio.hpp>

namespace seed {

Result<VideoFormat> videoFormatFor(const std::filesystem::path& file) {
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".mp4") return VideoFormat::Mp4;
  if (ext == ".avi") return VideoFormat::Avi;
  if (ext == ".mkv") return VideoFormat::Mkv;
  return Error{file.string(), "",
               (ext.empty() ? std::string("no video extension") : "unknown video extension \"" + ext + "\"") +
                   "; accepted: " + kVideoExtensions};
}

struct VideoWriter::Impl {
  cv::VideoWriter writer;
  std::filesystem::path file;
  std::optional<AtomicPath> out;  // the temporary the backend writes
  int width = 0, height = 0;
  cv::Mat bgr;
  bool finished = false;
};

VideoWriter::VideoWriter(VideoWriter&&) noexcept = default;
VideoWriter& VideoWriter::operator=(VideoWriter&&) noexcept = default;

VideoWriter::~VideoWriter() {
  if (impl_ && !impl_->finished) impl_->writer.release();  // then ~AtomicPath removes the temporary
}

Result<VideoWriter> VideoWriter::open(const std::filesystem::path& file, int width, int height,
                                      double framesPerSecond) {
  Result<VideoFormat> format = videoFormatFor(file);
  if (!format) return format.error();
  if (width < 1 || height < 1) return Error{file.string(), "size", "frames must be at least 1x1"};
  MemoryStage stage("video");
  VideoWriter v;
  v.impl_ = std::make_unique<Impl>();
  Impl& m = *v.impl_;
  m.file = file;
  // Same folder (rename stays atomic) and the same extension (the backend picks the container by it).
  Result<AtomicPath> out = AtomicPath::reserve(file, file.extension().string());
  if (!out) return out.error();
  m.out.emplace(std::move(*out));
  const std::string tmp = m.out->temporary().string();
  m.width = width;
  m.height = height;
  const cv::Size size(width + (width & 1), height + (height & 1));
  try {
    // The FFmpeg backend logs each fourcc it rejects; the fallback is reported through codec().
    const auto level = cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    struct Candidate {
      const char* fourcc;
      const char* codec;
    };
    std::vector<Candidate> candidates = {{"avc1", "h264"}, {"mp4v", "mpeg4"}};
    if (*format == VideoFormat::Avi) candidates = {{"MJPG", "mjpeg"}};
    for (Candidate c : candidates) {
      m.writer.open(tmp, cv::CAP_FFMPEG, cv::VideoWriter::fourcc(c.fourcc[0], c.fourcc[1], c.fourcc[2], c.fourcc[3]),
                    framesPerSecond, size, true);
      if (m.writer.isOpened()) {
        v.codec_ = c.codec;
        break;
      }
    }
    cv::utils::logging::setLogLevel(level);
  } catch (const std::exception& e) {
    return Error{file.string(), "", std::string("cannot open video writer: ") + e.what()};
  }
  // A full or read-only disk also shows up here, as no encoder opening: say which it was.
  if (!m.writer.isOpened())
    return Error{file.string(), "",
                 m.out->failureReason(*format == VideoFormat::Avi
                                          ? "no Motion JPEG encoder (MJPG) available in OpenCV's FFmpeg backend"
                                          : "no H.264 or MPEG-4 encoder (avc1, mp4v) available in OpenCV's FFmpeg "
                                            "backend")};
  m.bgr = cv::Mat(size, CV_8UC3, cv::Scalar(0, 0, 0));
  return v;
}

Status VideoWriter::write(const Image& frame) {
  MemoryStage stage("video");
  Impl& m = *impl_;
  if (frame.width != m.width || frame.height != m.height)
    return Error{m.file.string(), "frame",
                 "size " + std::to_string(frame.width) + "x" + std::to_string(frame.height) + " differs from " +
                     std::to_string(m.width) + "x" + std::to_string(m.height)};
  auto byte = [](float x) { return uint8_t(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f)); };
  for (int y = 0; y < m.height; ++y) {
    uint8_t* row = m.bgr.ptr<uint8_t>(y);
    for (int x = 0; x < m.width; ++x) {
      const glm::vec4& p = frame.at(x, y);
      row[3 * x + 0] = byte(p.b);
      row[3 * x + 1] = byte(p.g);
      row[3 * x + 2] = byte(p.r);
    }
  }
  try {
    m.writer.write(m.bgr);
  } catch (const std::exception& e) {
    return Error{m.file.string(), "frame", e.what()};
  }
  ++frames_;
  return okStatus();
}

Status VideoWriter::finish() {
  MemoryStage stage("video");
  Impl& m = *impl_;
  m.writer.release();
  // No frame: there is nothing to keep (the temporary goes with the writer), and "does not read
  // back" would blame the disk.
  if (frames_ == 0) return Error{m.out->target().string(), "", "nothing recorded: no frame was written, no file kept"};
  // FFmpeg reports no write errors through OpenCV: the file must decode to as many frames.
  const int64_t expected = frames_;
  Status st = m.out->commit([expected](const std::filesystem::path& written) -> std::string {
    try {
      cv::VideoCapture in(written.string(), cv::CAP_FFMPEG);
      if (!in.isOpened()) return "the video does not open";
      cv::Mat frame;
      int64_t decoded = 0;
      while (in.read(frame)) ++decoded;
      if (decoded != expected) return std::to_string(decoded) + " of " + std::to_string(expected) + " frames decode";
    } catch (const std::exception& e) {
      return e.what();
    }
    return {};
  });
  m.finished = st.ok();
  return st;
}

}  // namespace seed
