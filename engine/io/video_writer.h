// SPDX-License-Identifier: MIT
#pragma once
// Video files of rendered frames through OpenCV's VideoWriter (FFmpeg backend); the container
// follows the extension: .mp4 and .mkv hold H.264 ('avc1') when the backend has an encoder for
// it, else MPEG-4 part 2 ('mp4v'); .avi holds Motion JPEG ('MJPG'). codec() says which.
// Frames go to a temporary file next to the target, renamed by finish(), so a failed or
// interrupted recording never leaves a half-written file under the final name.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/base/result.h"
#include "engine/io/image.h"

namespace seed {

enum class VideoFormat { Mp4, Avi, Mkv };
inline constexpr const char* kVideoExtensions = ".mp4, .avi, .mkv";
// The container `file`'s extension names (case-insensitive), else Error{file, "", "unknown video
// extension ...; accepted: <kVideoExtensions>"}. Cheap: callers check output paths before any work.
Result<VideoFormat> videoFormatFor(const std::filesystem::path& file);

class VideoWriter {
 public:
  // Frames must all be width x height; odd sizes are padded by one black row/column (H.264's
  // 4:2:0 needs even sizes). Error for an unknown extension or if no encoder opens.
  static Result<VideoWriter> open(const std::filesystem::path& file, int width, int height,
                                  double framesPerSecond = 30.0);
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  ~VideoWriter();  // without finish(): the temporary file is removed

  Status write(const Image& frame);                    // Error on a size mismatch
  Status finish();                                     // closes the stream and renames it to the target
  const std::string& codec() const { return codec_; }  // "h264", "mpeg4" or "mjpeg"
  int64_t frames() const { return frames_; }

 private:
  VideoWriter() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string codec_;
  int64_t frames_ = 0;
};

}  // namespace seed
