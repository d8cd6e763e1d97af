// SPDX-License-Identifier: MIT
#pragma once
// A real full disk for write tests: a 64 KiB tmpfs mounted for one test (needs root; tests skip
// with the reason when mount(2) is refused), filled to the last page on request.
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace seed::testing {

class SmallDisk {
 public:
  explicit SmallDisk(const std::string& name, unsigned kib = 64) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("seedlings_disk_" + name + "_" + info->name() + "_" + std::to_string(::getpid()));
    std::error_code ec;
    std::filesystem::create_directories(dir_, ec);
    options_ = "size=" + std::to_string(kib) + "k";
    if (::mount("tmpfs", dir_.c_str(), "tmpfs", 0, options_.c_str()) != 0) {
      why_ = std::string("cannot mount a small tmpfs (") + std::strerror(errno) + "; these tests need root)";
      std::filesystem::remove(dir_, ec);
      return;
    }
    mounted_ = true;
  }
  ~SmallDisk() {
    if (mounted_) ::umount2(dir_.c_str(), MNT_DETACH);
    std::error_code ec;
    std::filesystem::remove(dir_, ec);
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;

  bool ok() const { return mounted_; }
  const std::string& why() const { return why_; }
  const std::filesystem::path& dir() const { return dir_; }

  // Writes a filler file until the disk is full (ENOSPC): every later data page fails.
  void fill() {
    std::FILE* f = std::fopen((dir_ / ".filler").c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::setvbuf(f, nullptr, _IONBF, 0);
    const std::vector<char> zeros(4096, 0);
    for (int i = 0; i < 1 << 16 && std::fwrite(zeros.data(), 1, zeros.size(), f) == zeros.size(); ++i) {
    }
    // A last partial page may still fit after a short write: one byte at a time.
    while (std::fwrite(zeros.data(), 1, 1, f) == 1) {
    }
    std::fclose(f);
  }
  // Makes the mounted tmpfs read-only (files already on it stay readable).
  bool makeReadOnly() { return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, options_.c_str()) == 0; }
  // Names in the folder other than the filler: the outputs and any temporary left behind.
  std::set<std::string> names() const {
    std::set<std::string> out;
    for (const auto& e : std::filesystem::directory_iterator(dir_))
      if (e.path().filename() != ".filler") out.insert(e.path().filename().string());
    return out;
  }

 private:
  std::filesystem::path dir_;
  std::string options_, why_;
  bool mounted_ = false;
};

inline void writeText(const std::filesystem::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
}

inline std::string readText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace seed::testing
