// SPDX-License-Identifier: MIT
#include "engine/base/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <random>
#include <system_error>
#include <utility>
#include <vector>

namespace seed {
namespace {

namespace fs = std::filesystem;

// Below this much free space a failed library write is taken to be a full disk.
constexpr uint64_t kNearlyFullBytes = uint64_t(1) << 20;

std::atomic<int> gFaultErrno{0};
std::atomic<int> gFaultCount{0};
std::atomic<uint64_t> gFaultBytesBefore{0};

fs::path folderOf(const fs::path& file) { return file.parent_path().empty() ? fs::path(".") : file.parent_path(); }

// The file name without `extension`: NAME of NAME.tmp.PID.RANDOM + extension.
std::string nameWithout(const fs::path& file, const std::string& extension) {
  std::string name = file.filename().string();
  if (!extension.empty() && name.size() > extension.size() &&
      name.compare(name.size() - extension.size(), extension.size(), extension) == 0)
    name.resize(name.size() - extension.size());
  return name;
}

// NAME.tmp.PID.RANDOM + extension, where NAME is the file name without `extension`.
fs::path temporaryNameFor(const fs::path& file, const std::string& extension) {
  static std::atomic<uint64_t> counter{0};
  const std::string name = nameWithout(file, extension);
  std::random_device device;
  const uint64_t mix = (uint64_t(device()) << 32) ^ device() ^ (counter.fetch_add(1) * 0x9e3779b97f4a7c15ull);
  char random[17];
  std::snprintf(random, sizeof random, "%08llx", static_cast<unsigned long long>(mix & 0xffffffffull));
  return file.parent_path() / (name + ".tmp." + std::to_string(::getpid()) + "." + random + extension);
}

// A temporary a killed writer left: NAME.tmp.PID.RANDOM + EXT, split into its parts.
struct LeftTemporary {
  fs::path path;
  std::string name, extension;
};

// Parses NAME.tmp.PID.RANDOM[EXT] (PID digits, RANDOM 8 hex digits, EXT empty or ".xyz...") and
// keeps it when it is stale: PID is not this process and runs nowhere on this machine (ESRCH:
// a live or reused PID keeps it), and nobody has touched it for kStaleTemporarySeconds (a writer
// on another machine sharing the folder has a PID this one does not know).
bool parseStale(const fs::directory_entry& entry, int64_t now, LeftTemporary& out) {
  const std::string file = entry.path().filename().string();
  for (size_t at = file.find(".tmp."); at != std::string::npos; at = file.find(".tmp.", at + 1)) {
    size_t i = at + 5, digits = 0;
    long long pid = 0;
    while (i < file.size() && std::isdigit(static_cast<unsigned char>(file[i])) && digits < 10)
      pid = pid * 10 + (file[i++] - '0'), ++digits;
    if (digits == 0 || i + 9 > file.size() || file[i] != '.') continue;
    if (!std::all_of(file.begin() + long(i) + 1, file.begin() + long(i) + 9,
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); }))
      continue;
    const std::string extension = file.substr(i + 9);
    if (!extension.empty() && extension[0] != '.') continue;
    if (pid <= 0 || pid == ::getpid() || pid > INT32_MAX) return false;
    if (::kill(pid_t(pid), 0) == 0 || errno != ESRCH) return false;
    struct stat st {};
    if (::lstat(entry.path().c_str(), &st) != 0 || now - int64_t(st.st_mtime) < kStaleTemporarySeconds) return false;
    out = {entry.path(), file.substr(0, at), extension};
    return true;
  }
  return false;
}

// Removes the stale temporaries of `file` (same NAME and EXT) that killed writers left in its
// folder. A folder is listed at most once per kStaleTemporarySeconds per process (a frame
// sequence does not list it per frame); writes in between only match that list.
void removeStaleTemporaries(const fs::path& file, const std::string& extension) {
  struct Listing {
    int64_t listedAt = 0;
    std::vector<LeftTemporary> stale;
  };
  static std::mutex mutex;
  static auto* byFolder = new std::map<fs::path, Listing>;  // never destroyed: writers may outlive main()
  const std::lock_guard<std::mutex> lock(mutex);
  const fs::path folder = folderOf(file);
  const int64_t now = int64_t(::time(nullptr));
  auto [it, fresh] = byFolder->try_emplace(folder);
  if (fresh || now - it->second.listedAt >= kStaleTemporarySeconds) {
    it->second = {now, {}};
    std::error_code ec;
    for (fs::directory_iterator entry(folder, ec), end; !ec && entry != end; entry.increment(ec)) {
      LeftTemporary left;
      if (parseStale(*entry, now, left)) it->second.stale.push_back(std::move(left));
    }
  }
  const std::string name = nameWithout(file, extension);
  std::vector<LeftTemporary>& left = it->second.stale;
  for (auto l = left.begin(); l != left.end();) {
    if (l->name != name || l->extension != extension) {
      ++l;
      continue;
    }
    std::error_code ignored;
    fs::remove_all(l->path, ignored);
    l = left.erase(l);
  }
}

// Creates a fresh temporary (O_EXCL: never someone else's) and returns its descriptor.
Result<int> createTemporary(const fs::path& file, const std::string& extension, fs::path& temporary) {
  removeStaleTemporaries(file, extension);
  for (int attempt = 0; attempt < 16; ++attempt) {
    temporary = temporaryNameFor(file, extension);
    const int fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) return Error{file.string(), "", errnoText(errno)};
  }
  return Error{file.string(), "", "cannot find a free temporary name"};
}

// fsync of a folder makes a rename durable; file systems that cannot (EINVAL) are let pass.
int syncFolder(const fs::path& folder) {
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int result = ::fsync(fd) == 0 || errno == EINVAL ? 0 : errno;
  ::close(fd);
  return result;
}

int syncPath(const fs::path& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return errno;
  const int result = ::fsync(fd) == 0 || errno == EINVAL ? 0 : errno;
  ::close(fd);
  return result;
}

// Renames `temporary` over `file` and syncs the folder; removes the temporary on failure.
Status renameIntoPlace(const fs::path& temporary, const fs::path& file) {
  if (::rename(temporary.c_str(), file.c_str()) != 0) {
    const int error = errno;
    std::error_code ignored;
    fs::remove_all(temporary, ignored);
    return Error{file.string(), "", "cannot rename the temporary file into place: " + errnoText(error)};
  }
  if (const int error = syncFolder(folderOf(file)))
    return Error{file.string(), "", "written, but the folder did not sync: " + errnoText(error)};
  return okStatus();
}

// One write(2) as the test hook allows it: returns bytes written or -1 with errno set.
ssize_t writeSome(int fd, const char* data, size_t size, bool& faultArmed) {
  if (gFaultCount.load() > 0 && !faultArmed) {
    faultArmed = true;
    gFaultCount.fetch_sub(1);
  }
  if (faultArmed) {
    const uint64_t before = gFaultBytesBefore.load();
    if (before == 0) {
      errno = gFaultErrno.load();
      return -1;
    }
    const size_t n = size_t(std::min<uint64_t>(before, size));
    gFaultBytesBefore.store(before - n);
    return ::write(fd, data, n);
  }
  return ::write(fd, data, size);
}

}  // namespace

std::string errnoText(int error) {
  std::string text = std::strerror(error);
  if (!text.empty()) text[0] = char(std::tolower(static_cast<unsigned char>(text[0])));
  return text;
}

std::string writeFailureCause(const fs::path& folder, const std::string& fallback) {
  struct statvfs s {};
  if (::statvfs(folder.c_str(), &s) == 0) {
    if (s.f_flag & ST_RDONLY) return errnoText(EROFS);
    if (uint64_t(s.f_bavail) * uint64_t(s.f_frsize) < kNearlyFullBytes) return errnoText(ENOSPC);
  }
  if (::access(folder.c_str(), W_OK) != 0) return errnoText(errno);
  return fallback;
}

Status writeFileAtomic(const fs::path& file, std::string_view bytes) {
  Result<AtomicFile> out = AtomicFile::create(file);
  if (!out) return out.error();
  if (Status st = out->write(bytes); !st) return st;
  return out->commit();
}

Result<AtomicFile> AtomicFile::create(const fs::path& file) {
  AtomicFile f;
  f.file_ = file;
  Result<int> fd = createTemporary(file, "", f.temporary_);
  if (!fd) return fd.error();
  f.fd_ = *fd;
  return f;
}

AtomicFile::AtomicFile(AtomicFile&& o) noexcept
    : file_(std::move(o.file_)),
      temporary_(std::move(o.temporary_)),
      fd_(std::exchange(o.fd_, -1)),
      failed_(std::move(o.failed_)),
      hasFailed_(o.hasFailed_) {
  o.temporary_.clear();
}

AtomicFile& AtomicFile::operator=(AtomicFile&& o) noexcept {
  if (this != &o) {
    discard();
    file_ = std::move(o.file_);
    temporary_ = std::exchange(o.temporary_, {});
    fd_ = std::exchange(o.fd_, -1);
    failed_ = std::move(o.failed_);
    hasFailed_ = o.hasFailed_;
  }
  return *this;
}

AtomicFile::~AtomicFile() { discard(); }

void AtomicFile::discard() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!temporary_.empty()) ::unlink(temporary_.c_str());
  temporary_.clear();
}

Status AtomicFile::write(std::string_view bytes) {
  if (hasFailed_) return failed_;
  SEED_CHECK(fd_ >= 0);
  bool faultArmed = false;
  while (!bytes.empty()) {
    const ssize_t n = writeSome(fd_, bytes.data(), bytes.size(), faultArmed);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int error = n < 0 ? errno : ENOSPC;
      hasFailed_ = true;
      failed_ = Error{file_.string(), "", errnoText(error)};
      discard();
      return failed_;
    }
    bytes.remove_prefix(size_t(n));
  }
  return okStatus();
}

Status AtomicFile::commit() {
  if (hasFailed_) return failed_;
  SEED_CHECK(fd_ >= 0);
  int error = ::fsync(fd_) == 0 ? 0 : errno;
  if (::close(fd_) != 0 && error == 0) error = errno;
  fd_ = -1;
  if (error != 0) {
    discard();
    hasFailed_ = true;
    failed_ = Error{file_.string(), "", errnoText(error)};
    return failed_;
  }
  const fs::path temporary = std::exchange(temporary_, {});
  return renameIntoPlace(temporary, file_);
}

Result<AtomicPath> AtomicPath::reserve(const fs::path& file, const std::string& extension) {
  AtomicPath p;
  p.file_ = file;
  Result<int> fd = createTemporary(file, extension, p.temporary_);
  if (!fd) return fd.error();
  ::close(*fd);
  return p;
}

AtomicPath::AtomicPath(AtomicPath&& o) noexcept
    : file_(std::move(o.file_)), temporary_(std::exchange(o.temporary_, {})), committed_(o.committed_) {}

AtomicPath& AtomicPath::operator=(AtomicPath&& o) noexcept {
  if (this != &o) {
    if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
    file_ = std::move(o.file_);
    temporary_ = std::exchange(o.temporary_, {});
    committed_ = o.committed_;
  }
  return *this;
}

AtomicPath::~AtomicPath() {
  if (!committed_ && !temporary_.empty()) ::unlink(temporary_.c_str());
}

std::string AtomicPath::failureReason(const std::string& fallback) const {
  return writeFailureCause(folderOf(file_), fallback);
}

Status AtomicPath::commit(const std::function<std::string(const fs::path&)>& verify) {
  if (committed_ || temporary_.empty()) return Error{file_.string(), "", "already committed or failed"};
  auto fail = [&](const std::string& what) -> Status {
    Error e{file_.string(), "", failureReason(what)};
    ::unlink(temporary_.c_str());
    temporary_.clear();
    return e;
  };
  struct stat st {};
  if (::stat(temporary_.c_str(), &st) != 0) return fail("the temporary file vanished: " + errnoText(errno));
  if (st.st_size == 0) return fail("nothing was written (empty file)");
  if (verify) {
    if (std::string wrong = verify(temporary_); !wrong.empty())
      return fail("the written file does not read back: " + wrong);
  }
  if (const int error = syncPath(temporary_)) return fail(errnoText(error));
  committed_ = true;
  return renameIntoPlace(std::exchange(temporary_, {}), file_);
}

Result<fs::path> reserveTemporaryDirectory(const fs::path& dir) {
  removeStaleTemporaries(dir, "");
  for (int attempt = 0; attempt < 16; ++attempt) {
    const fs::path temporary = temporaryNameFor(dir, "");
    if (::mkdir(temporary.c_str(), 0777) == 0) return temporary;
    if (errno != EEXIST) return Error{dir.string(), "", errnoText(errno)};
  }
  return Error{dir.string(), "", "cannot find a free temporary name"};
}

Status commitDirectory(const fs::path& temporary, const fs::path& dir) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(temporary, ec)) {
    if (const int error = syncPath(e.path())) {
      fs::remove_all(temporary, ec);
      return Error{dir.string(), "", errnoText(error)};
    }
  }
  if (const int error = syncFolder(temporary)) {
    fs::remove_all(temporary, ec);
    return Error{dir.string(), "", errnoText(error)};
  }
  return renameIntoPlace(temporary, dir);
}

namespace detail {
void injectWriteFailureForTesting(int error, int count, uint64_t bytesBefore) {
  gFaultErrno.store(error);
  gFaultBytesBefore.store(bytesBefore);
  gFaultCount.store(error == 0 ? 0 : count);
}
}  // namespace detail

}  // namespace seed
