// SPDX-License-Identifier: MIT
#include "engine/io/isolated_read.h"

#include <pthread.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <new>
#include <optional>
#include <vector>

namespace seed {
namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

// The message: one byte (1 volume, 0 error), then length-prefixed fields.
struct Writer {
  std::string out;
  template <typename T>
  void pod(const T& v) {
    out.append(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void text(const std::string& s) {
    pod(uint64_t(s.size()));
    out += s;
  }
};

struct Reader {
  const std::string& in;
  size_t at = 0;
  bool ok = true;
  template <typename T>
  T pod() {
    T v{};
    if (at + sizeof v > in.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, in.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  std::string text() {
    const uint64_t n = pod<uint64_t>();
    if (!ok || n > in.size() - at) {
      ok = false;
      return {};
    }
    std::string s = in.substr(at, n);
    at += n;
    return s;
  }
};

bool writeAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= size_t(w);
  }
  return true;
}

uint64_t currentAddressSpace() {
  std::ifstream statm("/proc/self/statm");
  uint64_t pages = 0;
  statm >> pages;
  return pages * uint64_t(::sysconf(_SC_PAGESIZE));
}

void writeError(Writer& w, const Error& e) {
  w.pod(uint8_t(0));
  w.text(e.file);
  w.text(e.field);
  w.text(e.reason);
}

// The reader child's allocator: its first buffer is the memfd the parent maps (sized, then mapped
// shared), so the reader writes the parent's copy of the voxels itself; a later one (a reader
// that picks a frame out of a bigger buffer) comes from the heap and the reply copies it.
class SharedVoxels final : public VoxelAllocator {
 public:
  explicit SharedVoxels(int fd) : fd_(fd) {}
  VoxelBuffer allocate(size_t bytes) override {
    if (mapped_ != nullptr || fd_ < 0 || bytes == 0) return HeapVoxels().allocate(bytes);
    if (::ftruncate(fd_, off_t(bytes)) != 0) throw std::bad_alloc();
    void* p = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, 0);
    if (p == MAP_FAILED) {  // under RLIMIT_AS, as a vector of this size would fail
      (void)::ftruncate(fd_, 0);
      throw std::bad_alloc();
    }
    mapped_ = p;
    size_ = bytes;
    return VoxelBuffer(std::shared_ptr<void>(p, [bytes](void* q) { ::munmap(q, bytes); }), static_cast<uint8_t*>(p),
                       bytes);
  }
  // True when `v`'s bytes are the shared memory itself: nothing is left to hand over.
  bool holds(const Volume& v) const {
    return mapped_ != nullptr && v.bytes().data() == mapped_ && v.bytes().size() == size_;
  }

 private:
  int fd_;
  const void* mapped_ = nullptr;
  size_t size_ = 0;
};

// VmRSS or VmHWM of this process, in bytes (0 when /proc does not say).
uint64_t statusBytes(const char* key) {
  std::ifstream status("/proc/self/status");
  const size_t keyLength = std::strlen(key);
  for (std::string line; std::getline(status, line);)
    if (line.compare(0, keyLength, key) == 0 && line.size() > keyLength && line[keyLength] == ':')
      return uint64_t(std::strtoull(line.c_str() + keyLength + 1, nullptr, 10)) * 1024;
  return 0;
}

// The child's reply: kind 0 (an Error), 1 (a Volume) or 2 (text), then its fields. A volume's
// voxels are in `dataFd` (shared memory the parent maps), not in the reply: read into it in
// place (`voxels` holds them), else copied there now with write(2), which does not map the
// pages, so they count neither in the child's resident set nor against its address-space limit.
std::string volumeReply(const Result<Volume>& r, int dataFd, const SharedVoxels& voxels, uint64_t startRss) {
  Writer w;
  if (!r.ok()) {
    writeError(w, r.error());
    return w.out;
  }
  const VolumeGeometry& g = r->geometry();
  w.pod(uint8_t(1));
  w.pod(g.dims);
  w.pod(g.spacingMm);
  w.pod(g.originMm);
  w.pod(g.direction);
  w.pod(g.frame);
  w.pod(int32_t(r->type()));
  w.text(r->name());
  w.pod(int32_t(r->frames().count));
  w.pod(r->frames().spacing);
  w.text(r->frames().units);
  w.pod(int32_t(r->frames().chosen));
  w.pod(uint64_t(r->bytes().size()));
  const bool inPlace = voxels.holds(*r);
  w.pod(startRss);
  w.pod(statusBytes("VmHWM"));
  w.pod(uint64_t(inPlace ? 0 : r->bytes().size()));
  if (inPlace) return w.out;
  if (::ftruncate(dataFd, 0) != 0 ||
      !writeAll(dataFd, reinterpret_cast<const char*>(r->bytes().data()), r->bytes().size())) {
    Writer failed;
    writeError(failed,
               Error{"", "", std::string("cannot hand the volume over (shared memory): ") + std::strerror(errno)});
    return failed.out;
  }
  return w.out;
}

std::string textReply(const Result<std::string>& r) {
  Writer w;
  if (!r.ok()) {
    writeError(w, r.error());
    return w.out;
  }
  w.pod(uint8_t(2));
  w.text(*r);
  return w.out;
}

[[noreturn]] void runChild(int fd, int dataFd, const std::function<std::string(int)>& reply, uint64_t addressSpaceBytes,
                           unsigned timeoutSeconds) {
  // Die plainly: no inherited crash handlers (a fuzzer's, a GUI's) in the child.
  for (int sig : {SIGABRT, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGALRM}) std::signal(sig, SIG_DFL);
  if (timeoutSeconds > 0) {
    sigset_t alarmOnly;  // the forking thread may have SIGALRM blocked (seen under ASan)
    sigemptyset(&alarmOnly);
    sigaddset(&alarmOnly, SIGALRM);
    ::pthread_sigmask(SIG_UNBLOCK, &alarmOnly, nullptr);
    ::alarm(timeoutSeconds);
  }
  if (!kAddressSanitizer && addressSpaceBytes > 0) {
    const uint64_t now = currentAddressSpace();
    rlimit limit{};
    limit.rlim_cur = limit.rlim_max = addressSpaceBytes > std::numeric_limits<uint64_t>::max() - now
                                          ? RLIM_INFINITY
                                          : rlim_t(now + addressSpaceBytes);
    ::setrlimit(RLIMIT_AS, &limit);
  }
  std::string out;
  try {
    out = reply(dataFd);
  } catch (const std::bad_alloc&) {
    Writer w;
    writeError(w, Error{"", "", "out of memory while reading (the reader asked for more than the file can hold)"});
    out = std::move(w.out);
  }
  const bool sent = writeAll(fd, out.data(), out.size());
  ::close(fd);
  ::_exit(sent ? 0 : 3);  // no atexit handlers or static destructors of the parent's state
}

// An open memfd (closed with the last copy).
struct SharedMemory {
  int fd = -1;
  SharedMemory() = default;
  SharedMemory(const SharedMemory&) = delete;
  SharedMemory& operator=(const SharedMemory&) = delete;
  ~SharedMemory() {
    if (fd >= 0) ::close(fd);
  }
};

// Forks, runs `reply(dataFd)` in the child, returns its reply bytes or an Error (crash, bad exit).
// `data` (may be null) is a memfd the child can write bulk data into.
Result<std::string> runIsolated(const std::string& name, const std::function<std::string(int)>& reply,
                                uint64_t addressSpaceBytes, unsigned timeoutSeconds, const SharedMemory* data) {
  // One child at a time: a child forked while another thread is inside this function would
  // inherit that thread's pipe and half-done state (concurrent reads deadlocked and threw).
  static std::mutex oneAtATime;
  const std::lock_guard<std::mutex> lock(oneAtATime);
  int fds[2];
  if (::pipe(fds) != 0)
    return Error{name, "", std::string("cannot create a pipe for the reader: ") + std::strerror(errno)};
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return Error{name, "", std::string("cannot start the reader process: ") + std::strerror(errno)};
  }
  if (pid == 0) {
    ::close(fds[0]);
    runChild(fds[1], data ? data->fd : -1, reply, addressSpaceBytes, timeoutSeconds);
  }
  ::close(fds[1]);
  std::string message;
  std::vector<char> buf(1 << 20);
  for (;;) {
    const ssize_t n = ::read(fds[0], buf.data(), buf.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    message.append(buf.data(), size_t(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    return Error{name, "",
                 std::string("the reader crashed on this input (signal ") + std::to_string(WTERMSIG(status)) + ", " +
                     ::strsignal(WTERMSIG(status)) + "); nothing was loaded"};
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || message.empty())
    return Error{name, "",
                 "the reader process failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                     "); nothing was loaded"};
  return message;
}

// The Error of a kind-0 reply; nullopt for another kind.
std::optional<Error> replyError(Reader& r, const std::string& name) {
  const uint8_t kind = r.pod<uint8_t>();
  if (kind != 0) return std::nullopt;
  Error e;
  e.file = r.text();
  e.field = r.text();
  e.reason = r.text();
  if (e.file.empty()) e.file = name;
  if (!r.ok) return Error{name, "", "the reader process sent a broken reply"};
  return e;
}

}  // namespace

Result<Volume> readInChildProcess(const std::string& name, const std::function<Result<Volume>(VoxelAllocator&)>& read,
                                  uint64_t addressSpaceBytes, unsigned timeoutSeconds, ReaderMemory* memory) {
  SharedMemory data;
  data.fd = ::memfd_create("seedlings-volume", MFD_CLOEXEC);
  if (data.fd < 0)
    return Error{name, "", std::string("cannot create shared memory for the reader: ") + std::strerror(errno)};
  Result<std::string> message = runIsolated(
      name,
      [&](int fd) {
        { std::ofstream("/proc/self/clear_refs") << "5"; }  // VmHWM from here (Linux >= 4.0)
        const uint64_t startRss = statusBytes("VmRSS");
        SharedVoxels voxels(fd);
        const Result<Volume> volume = read(voxels);
        return volumeReply(volume, fd, voxels, startRss);
      },
      addressSpaceBytes, timeoutSeconds, &data);
  if (!message) return message.error();
  Reader r{*message};
  if (auto e = replyError(r, name)) return *e;
  if (!r.ok || (*message)[0] != 1) return Error{name, "", "the reader process sent a broken reply"};
  VolumeGeometry g;
  g.dims = r.pod<glm::ivec3>();
  g.spacingMm = r.pod<glm::dvec3>();
  g.originMm = r.pod<glm::dvec3>();
  g.direction = r.pod<glm::dmat3>();
  g.frame = r.pod<WorldFrame>();
  const auto type = ScalarType(r.pod<int32_t>());
  std::string volumeName = r.text();
  FrameAxis frames;
  frames.count = r.pod<int32_t>();
  frames.spacing = r.pod<double>();
  frames.units = r.text();
  frames.chosen = r.pod<int32_t>();
  const uint64_t n = r.pod<uint64_t>();
  ReaderMemory used;
  used.startRssBytes = r.pod<uint64_t>();
  used.peakRssBytes = r.pod<uint64_t>();
  used.copiedBytes = r.pod<uint64_t>();
  struct stat st {};
  if (!r.ok || r.at != message->size() || n == 0 || n != g.byteCount(scalarTypeBytes(type)) ||
      ::fstat(data.fd, &st) != 0 || uint64_t(st.st_size) != n)
    return Error{name, "", "the reader process sent a broken reply"};
  // The parent maps the child's copy: no second copy, and the pages are freed with the Volume.
  void* p = ::mmap(nullptr, size_t(n), PROT_READ, MAP_SHARED, data.fd, 0);
  if (p == MAP_FAILED)
    return Error{name, "", std::string("cannot map the volume the reader sent: ") + std::strerror(errno)};
  std::shared_ptr<const void> owner(p, [n](const void* q) { ::munmap(const_cast<void*>(q), size_t(n)); });
  Volume volume(g, type, std::move(owner), static_cast<const uint8_t*>(p), size_t(n), std::move(volumeName));
  volume.setFrames(std::move(frames));
  if (memory) *memory = used;
  return volume;
}

Result<std::string> textInChildProcess(const std::string& name, const std::function<Result<std::string>()>& work,
                                       uint64_t addressSpaceBytes, unsigned timeoutSeconds) {
  Result<std::string> message = runIsolated(
      name, [&](int) { return textReply(work()); }, addressSpaceBytes, timeoutSeconds, nullptr);
  if (!message) return message.error();
  Reader r{*message};
  if (auto e = replyError(r, name)) return *e;
  std::string text = r.text();
  if (!r.ok || (*message)[0] != 2 || r.at != message->size())
    return Error{name, "", "the reader process sent a broken reply"};
  return text;
}

}  // namespace seed
