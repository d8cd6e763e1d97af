// SPDX-License-Identifier: MIT
#pragma once
// A temporary folder for the running test: its name holds the prefix, the test's name and the
// process id, so ctest may run tests in parallel and two checkouts may run the same test at once.
#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

namespace seed::testing {

// `fresh`: emptied first. The folder exists on return; it is left for inspection.
inline std::filesystem::path testTempDir(const std::string& prefix, bool fresh = true) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string test = info ? info->name() : "outside_a_test";
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / (prefix + test + "_" + std::to_string(::getpid()));
  if (fresh) std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace seed::testing
