// SPDX-License-Identifier: MIT
#pragma once
// Running seedlings-cli from tests: a folder per test and the captured exit code and output.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"
#include "tests/test_temp_dir.h"

namespace seed::testing {

// A folder for the current test and process (tests/test_temp_dir.h); `fresh` empties it first.
inline std::filesystem::path cliTestDir(const std::string& prefix, bool fresh) { return testTempDir(prefix, fresh); }

inline std::string slurp(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct CliRun {
  int code = -1;
  std::string out, err;
};

// Runs SEEDLINGS_CLI with `args`, stdout and stderr captured through files in `dir`.
inline CliRun runCli(const std::filesystem::path& dir, const std::string& args) {
  const std::string cmd = std::string("\"") + SEEDLINGS_CLI + "\" " + args + " >\"" + (dir / "stdout").string() +
                          "\" 2>\"" + (dir / "stderr").string() + "\"";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "stdout");
  r.err = slurp(dir / "stderr");
  return r;
}

// --set flags for a small vessel phantom (size^3) seen at width x height, with the shipped phantom
// session's seedling moved to that phantom's root vessel (the shipped seed is the 128^3 one's).
inline std::string smallPhantomFlags(int width, int height, int size = 48) {
  VesselPhantomParams p;
  p.size = size;
  const glm::ivec3 root = glm::ivec3(glm::round(makeVesselPhantom(p).rootVoxel));
  return " --set /camera/width=" + std::to_string(width) + " --set /camera/height=" + std::to_string(height) +
         " --set /dataset/phantom/size=" + std::to_string(size) + " --set /seedlings/0/growth/seedVoxel=[" +
         std::to_string(root.x) + "," + std::to_string(root.y) + "," + std::to_string(root.z) + "]";
}

}  // namespace seed::testing
