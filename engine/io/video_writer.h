// SPDX-License-Identifier: MIT
#pragma once
// MP4 output of rendered frames through OpenCV's VideoWriter (FFmpeg backend). H.264 ('avc1')
// when the backend has an encoder for it, else MPEG-4 part 2 ('mp4v'); codec() says which.
// Frames go to a temporary file next to the target, renamed by finish(), so a failed or
// interrupted recording never leaves a half-written file under the final name.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "engine/base/result.h"
#include "engine/io/image.h"

namespace seed {

class VideoWriter {
 public:
  // Frames must all be width x height; odd sizes are padded by one black row/column (H.264's
  // 4:2:0 needs even sizes). Error if no MP4 encoder opens.
  static Result<VideoWriter> open(const std::filesystem::path& file, int width, int height,
                                  double framesPerSecond = 30.0);
  VideoWriter(VideoWriter&&) noexcept;
  VideoWriter& operator=(VideoWriter&&) noexcept;
  ~VideoWriter();  // without finish(): the temporary file is removed

  Status write(const Image& frame);                    // Error on a size mismatch
  Status finish();                                     // closes the stream and renames it to the target
  const std::string& codec() const { return codec_; }  // "h264" or "mpeg4"
  int64_t frames() const { return frames_; }

 private:
  VideoWriter() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string codec_;
  int64_t frames_ = 0;
};

}  // namespace seed
