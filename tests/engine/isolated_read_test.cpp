// SPDX-License-Identifier: MIT
// readInChildProcess: what a reader returns crosses the process boundary unchanged, and a reader
// that dies or over-allocates gives an Error instead of taking the caller down.
#include "engine/io/isolated_read.h"

#include <unistd.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace seed {
namespace {

bool contains(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

Volume smallVolume() {
  VolumeGeometry g;
  g.dims = {3, 4, 5};
  g.spacingMm = {0.5, 0.75, 2.0};
  g.originMm = {-1.0, 2.0, 30.0};
  g.direction = glm::dmat3(0, 1, 0, -1, 0, 0, 0, 0, 1);
  std::vector<uint8_t> bytes(size_t(g.voxelCount()) * 2);
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = uint8_t(i * 7 + 3);
  return Volume(g, ScalarType::I16, std::move(bytes), "series");
}

TEST(IsolatedRead, VolumeAndErrorCrossTheProcessBoundaryUnchanged) {
  Result<Volume> v = readInChildProcess(
      "dir", [](VoxelAllocator&) { return Result<Volume>(smallVolume()); }, 1ull << 30);
  ASSERT_TRUE(v.ok()) << v.error().message();
  const Volume expected = smallVolume();
  EXPECT_EQ(v->geometry(), expected.geometry());
  EXPECT_EQ(v->type(), ScalarType::I16);
  EXPECT_EQ(v->name(), "series");
  EXPECT_TRUE(v->bytes() == expected.bytes());

  Result<Volume> e = readInChildProcess(
      "dir",
      [](VoxelAllocator&) {
        return Result<Volume>(Error{"dir/slice_3.dcm", "spacing", "slices are not evenly spaced"});
      },
      1ull << 30);
  ASSERT_FALSE(e.ok());
  EXPECT_EQ(e.error(), (Error{"dir/slice_3.dcm", "spacing", "slices are not evenly spaced"}));
}

TEST(IsolatedRead, AReaderThatAbortsOrCrashesGivesAnError) {
  Result<Volume> aborted = readInChildProcess(
      "dir", [](VoxelAllocator&) -> Result<Volume> { std::abort(); }, 1ull << 30);
  ASSERT_FALSE(aborted.ok());
  EXPECT_EQ(aborted.error().file, "dir");
  EXPECT_TRUE(contains(aborted.error().reason, "crashed on this input (signal 6")) << aborted.error().reason;

  Result<Volume> segv = readInChildProcess(
      "dir",
      [](VoxelAllocator&) -> Result<Volume> {
        std::raise(SIGSEGV);
        return Error{};
      },
      1ull << 30);
  ASSERT_FALSE(segv.ok());
  EXPECT_TRUE(contains(segv.error().reason, "signal 11")) << segv.error().reason;

  // The caller is unharmed and can read again.
  EXPECT_TRUE(readInChildProcess(
                  "dir", [](VoxelAllocator&) { return Result<Volume>(smallVolume()); }, 1ull << 30)
                  .ok());
}

#if defined(__SANITIZE_ADDRESS__)
#define SEEDLINGS_ASAN 1
#endif

TEST(IsolatedRead, AnAbsurdAllocationFailsInTheChild) {
#ifdef SEEDLINGS_ASAN
  GTEST_SKIP() << "RLIMIT_AS is not applied under AddressSanitizer";
#else
  Result<Volume> r = readInChildProcess(
      "dir",
      [](VoxelAllocator&) -> Result<Volume> {
        std::vector<uint8_t> huge(size_t(8) << 30);  // 8 GiB against a 256 MiB allowance
        huge[12345] = 1;
        return Error{"", "", "allocated " + std::to_string(huge[12345])};
      },
      256ull << 20);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "dir");
  EXPECT_TRUE(contains(r.error().reason, "out of memory")) << r.error().reason;
#endif
}

// Lines of /proc/self/maps naming the reader's shared memory.
int sharedMappings() {
  std::ifstream maps("/proc/self/maps");
  int n = 0;
  for (std::string line; std::getline(maps, line);) n += contains(line, "memfd:seedlings-volume");
  return n;
}

double peakMiB() {
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);)
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

TEST(IsolatedRead, TheVoxelsComeBackInSharedMemoryCopiedOnce) {
  // 96 MiB of uint16 voxels. Through a pipe the parent held the message and then a vector copy of
  // it (2-3x the volume at peak); mapped, it holds the child's one copy and nothing else.
  VolumeGeometry g;
  g.dims = {512, 384, 256};
  const size_t n = size_t(g.voxelCount()) * 2;
  auto make = [&] {
    std::vector<uint8_t> bytes(n);
    for (size_t i = 0; i < n; ++i) bytes[i] = uint8_t(i * 2654435761u >> 24);
    return Volume(g, ScalarType::U16, std::move(bytes), "big");
  };
  const int before = sharedMappings();
  { std::ofstream("/proc/self/clear_refs") << "5"; }  // reset VmHWM to the current RSS
  const double base = peakMiB();
  {
    Result<Volume> v = readInChildProcess(
        "big", [&](VoxelAllocator&) { return Result<Volume>(make()); }, 4ull << 30);
    ASSERT_TRUE(v.ok()) << v.error().message();
    const double grew = peakMiB() - base;
    EXPECT_EQ(sharedMappings(), before + 1);  // the Volume reads the mapping
    EXPECT_EQ(v->bytes().size(), n);
    const Volume expected = make();
    EXPECT_TRUE(v->bytes() == expected.bytes());
    EXPECT_EQ(v->minValue(), expected.minValue());
    EXPECT_EQ(v->histogram().counts, expected.histogram().counts);
    if (base > 0) {
      EXPECT_LT(grew, 1.3 * double(n) / (1 << 20)) << "peak grew " << grew << " MiB";
    }
  }
  EXPECT_EQ(sharedMappings(), before);  // unmapped with the Volume
}

TEST(IsolatedRead, AReaderThatAllocatesFromTheChildWritesTheSharedMemoryInPlace) {
  VolumeGeometry g;
  g.dims = {64, 48, 32};
  const size_t n = size_t(g.voxelCount()) * 2;
  auto fill = [](uint8_t* p, size_t size, uint8_t salt) {
    for (size_t i = 0; i < size; ++i) p[i] = uint8_t(i * 31 + salt);
  };
  std::vector<uint8_t> expected(n);
  fill(expected.data(), n, 7);
  // In place: the first buffer is the shared memory, so nothing is copied after the read.
  ReaderMemory memory;
  memory.copiedBytes = 12345;
  Result<Volume> v = readInChildProcess(
      "v",
      [&](VoxelAllocator& voxels) {
        VoxelBuffer b = voxels.allocate(n);
        fill(b.data(), b.size(), 7);
        return Result<Volume>(std::move(b).intoVolume(g, ScalarType::U16, "v"));
      },
      1ull << 30, 0, &memory);
  ASSERT_TRUE(v.ok()) << v.error().message();
  EXPECT_TRUE(v->bytes() == VoxelBytes(expected.data(), n));
  EXPECT_EQ(memory.copiedBytes, 0u);
  EXPECT_GT(memory.peakRssBytes, 0u);
  // A reader that keeps a second, smaller buffer (a frame picked out of the first): the heap's
  // bytes are copied into the shared memory, cut to their size.
  VolumeGeometry half = g;
  half.dims.z = 16;
  Result<Volume> second = readInChildProcess(
      "v",
      [&](VoxelAllocator& voxels) {
        VoxelBuffer all = voxels.allocate(n);
        fill(all.data(), all.size(), 1);
        VoxelBuffer frame = voxels.allocate(n / 2);
        fill(frame.data(), frame.size(), 7);
        return Result<Volume>(std::move(frame).intoVolume(half, ScalarType::U16, "v"));
      },
      1ull << 30, 0, &memory);
  ASSERT_TRUE(second.ok()) << second.error().message();
  EXPECT_TRUE(second->bytes() == VoxelBytes(expected.data(), n / 2));
  EXPECT_EQ(memory.copiedBytes, n / 2);
}

TEST(IsolatedRead, SharedMemoryBeyondTheAllowanceIsOutOfMemory) {
#ifdef SEEDLINGS_ASAN
  GTEST_SKIP() << "RLIMIT_AS is not applied under AddressSanitizer";
#else
  Result<Volume> r = readInChildProcess(
      "dir",
      [](VoxelAllocator& voxels) -> Result<Volume> {
        VoxelBuffer huge = voxels.allocate(size_t(8) << 30);  // 8 GiB against a 256 MiB allowance
        return Error{"", "", "allocated " + std::to_string(huge.size())};
      },
      256ull << 20);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "dir");
  EXPECT_TRUE(contains(r.error().reason, "out of memory")) << r.error().reason;
#endif
}

}  // namespace
}  // namespace seed
