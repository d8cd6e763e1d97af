// SPDX-License-Identifier: MIT
#pragma once
// The one way every output file is written: to a unique temporary sibling
// (NAME.tmp.PID.RANDOM[.EXT]), every write and the close checked, fsync'd, renamed over the
// target, the folder fsync'd. On any failure the temporary is removed, the earlier file is kept
// and the Error carries the errno text: {"out/m.nii.gz", "", "no space left on device"}.
// Two processes writing the same name never mix: each has its own temporary, the last rename wins.
// A writer that was killed leaves its temporary; the next write of the same name removes it once
// its PID runs no more and it is kStaleTemporarySeconds old (folders are listed once per process).
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "engine/base/result.h"

namespace seed {

// How long a dead writer's temporary is left alone before a later write of its name removes it.
constexpr int64_t kStaleTemporarySeconds = 15 * 60;

// Writes `bytes` to `file` atomically (see above). Thread-safe; blocks for the fsyncs.
Status writeFileAtomic(const std::filesystem::path& file, std::string_view bytes);

// A streamed atomic write: create(), write() pieces, commit(). Destroyed without commit() (or
// after a failed write) the temporary is removed. Move-only; one thread at a time.
class AtomicFile {
 public:
  static Result<AtomicFile> create(const std::filesystem::path& file);
  AtomicFile(AtomicFile&& other) noexcept;
  AtomicFile& operator=(AtomicFile&& other) noexcept;
  ~AtomicFile();

  Status write(std::string_view bytes);  // all of it or an Error; after an Error commit() fails too
  Status commit();                       // fsync, close, rename, fsync the folder

 private:
  AtomicFile() = default;
  void discard() noexcept;
  std::filesystem::path file_, temporary_;
  int fd_ = -1;
  Error failed_;  // the first write error, reported again by commit()
  bool hasFailed_ = false;
};

// For libraries that write by name (ITK, OpenCV's VideoWriter): reserves an empty temporary
// sibling that keeps the target's extension (".nii.gz", ".mp4"), the library writes it, commit()
// checks it is non-empty and passes `verify` (re-open, decode), fsyncs it and renames it.
// A library failure is turned into its real cause by failureReason(). Destroyed without a
// successful commit() the temporary is removed.
class AtomicPath {
 public:
  static Result<AtomicPath> reserve(const std::filesystem::path& file, const std::string& extension);
  AtomicPath(AtomicPath&& other) noexcept;
  AtomicPath& operator=(AtomicPath&& other) noexcept;
  ~AtomicPath();

  const std::filesystem::path& temporary() const { return temporary_; }
  const std::filesystem::path& target() const { return file_; }
  // `verify` returns an empty string when the temporary is a good copy, else what is wrong.
  Status commit(const std::function<std::string(const std::filesystem::path&)>& verify = {});
  // The cause of a failed library write, from the folder's state: "no space left on device",
  // "read-only file system", "permission denied", else `fallback`.
  std::string failureReason(const std::string& fallback) const;

 private:
  AtomicPath() = default;
  std::filesystem::path file_, temporary_;
  bool committed_ = false;
};

// A unique temporary directory next to `dir` (for DICOM series), and its atomic rename into
// place: every file in it is fsync'd first. The Error names `dir` and the errno text.
Result<std::filesystem::path> reserveTemporaryDirectory(const std::filesystem::path& dir);
Status commitDirectory(const std::filesystem::path& temporary, const std::filesystem::path& dir);

// Lower-case errno text: "no space left on device".
std::string errnoText(int error);
// The likely cause of a failed write into `folder`, judged from statvfs and access(): full, read
// only, not writable; else `fallback`.
std::string writeFailureCause(const std::filesystem::path& folder, const std::string& fallback);

namespace detail {
// Test hook: the next `count` writes through AtomicFile/writeFileAtomic fail with `error`
// (e.g. ENOSPC) after `bytesBefore` bytes of each went through. 0 clears it.
void injectWriteFailureForTesting(int error, int count = 1, uint64_t bytesBefore = 0);
}  // namespace detail

}  // namespace seed
