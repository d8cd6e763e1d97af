// SPDX-License-Identifier: MIT
#pragma once
// Fuzz inputs as files: every reader takes a path. One directory per process (libFuzzer's -fork
// and -jobs run several), removed at exit.
#include <unistd.h>

#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace seed::fuzz {

inline const std::filesystem::path& scratchDir() {
  static const std::filesystem::path dir = [] {
    std::filesystem::path d = std::filesystem::temp_directory_path() / ("seedlings_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      std::filesystem::remove_all(scratchDir(), ec);
    });
    return d;
  }();
  return dir;
}

// Writes `size` bytes to scratchDir()/name and returns the path.
inline std::filesystem::path writeInput(const std::string& name, const uint8_t* data, size_t size) {
  const std::filesystem::path file = scratchDir() / name;
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  return file;
}

constexpr uint64_t kFuzzBudgetBytes = 64ull << 20;  // huge headers are refused, not allocated

// The volume target's extensions: byte 0 of an input picks one (modulo the count), so new ones
// are only ever appended. .nhdr and .mhd are detached headers; their data file, kDetachedData,
// is written next to the input once per process.
// ".dcm" (7) is special: the input becomes the only file of a DICOM series folder, and the
// folder is read.
inline constexpr const char* kVolumeExtensions[] = {".nii", ".nii.gz", ".nrrd", ".mha",
                                                    ".den", ".nhdr",   ".mhd",  ".dcm"};
inline constexpr const char* kDetachedData = "in.raw";
inline constexpr size_t kDetachedDataBytes = 4096;

}  // namespace seed::fuzz
