// SPDX-License-Identifier: MIT
#include "engine/io/header_checks.h"

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

namespace seed::detail {
namespace {

std::string trimmed(std::string v) {
  v.erase(0, v.find_first_not_of(" \t"));
  v.erase(v.find_last_not_of(" \t\r") + 1);
  return v;
}

// Whole numbers of a size list; each must be from 1 to 2^31 - 1. Empty when all are.
std::optional<Error> checkSizes(const std::string& name, const std::string& field, const std::string& values,
                                int expected) {
  std::istringstream in(values);
  std::string word;
  int count = 0;
  while (in >> word) {
    const std::string where = field + "[" + std::to_string(count) + "]";
    errno = 0;
    char* end = nullptr;
    const long long v = std::strtoll(word.c_str(), &end, 10);
    if (end == word.c_str() || *end != '\0')
      return Error{name, where, "must be a whole number, got '" + word.substr(0, 40) + "'"};
    if (v < 1) return Error{name, where, "each dimension must be >= 1, got " + word.substr(0, 40)};
    if (errno == ERANGE || v > std::numeric_limits<int>::max())
      return Error{name, where, "dimension too large: " + word.substr(0, 40)};
    ++count;
  }
  if (expected > 0 && count != expected)
    return Error{
        name, field,
        "has " + std::to_string(count) + " values, the header declares " + std::to_string(expected) + " dimensions"};
  return std::nullopt;
}

// "Key = Value" lines of a MetaImage header.
std::string metaValue(const std::string& l) {
  const size_t eq = l.find('=');
  std::string v = eq == std::string::npos ? std::string() : l.substr(eq + 1);
  v.erase(0, v.find_first_not_of(" \t"));
  v.erase(v.find_last_not_of(" \t\r") + 1);
  return v;
}
std::string metaKey(const std::string& l) {
  std::string k = l.substr(0, l.find('='));
  k.erase(k.find_last_not_of(" \t") + 1);
  return k;
}

}  // namespace

std::optional<Error> checkNiftiDims(const std::string& name, const int64_t dim[8]) {
  if (dim[0] < 1 || dim[0] > 7)
    return Error{name, "dim[0]", "the number of dimensions must be from 1 to 7, got " + std::to_string(dim[0])};
  for (int d = 1; d <= dim[0]; ++d)
    if (dim[d] < 1)
      return Error{name, "dim[" + std::to_string(d) + "]",
                   "each dimension must be >= 1, got " + std::to_string(dim[d])};
  return std::nullopt;
}

std::optional<Error> checkNrrdSizes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  int dimension = 0;
  for (int lines = 0; lines < 200 && std::getline(in, line); ++lines) {
    if (trimmed(line).empty()) break;  // end of the header, the data follows
    if (line[0] == '#') continue;
    const size_t colon = line.find(':');
    if (colon == std::string::npos || (colon + 1 < line.size() && line[colon + 1] == '=')) continue;  // key:=value
    const std::string key = trimmed(line.substr(0, colon)), value = trimmed(line.substr(colon + 1));
    if (key == "dimension") {
      const bool digits =
          !value.empty() && value.size() <= 2 && value.find_first_not_of("0123456789") == std::string::npos;
      dimension = digits ? std::atoi(value.c_str()) : 0;
      if (dimension < 1 || dimension > 16)
        return Error{file.string(), "dimension",
                     "must be a whole number from 1 to 16, got '" + value.substr(0, 40) + "'"};
    }
    if (key == "sizes")
      if (auto e = checkSizes(file.string(), "sizes", value, dimension)) return e;
  }
  return std::nullopt;
}

std::optional<Error> checkMetaImageHeader(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::string line;
  int ndims = 0;
  for (int lines = 0; lines < 200 && std::getline(in, line); ++lines) {
    const size_t eq = line.find('=');
    if (eq == std::string::npos) continue;
    const std::string key = trimmed(line.substr(0, eq)), value = trimmed(line.substr(eq + 1));
    if (key == "NDims") {
      // MetaIO loops NDims times over every per-axis field, so "NDims = 3666...6" (it saturates
      // to 2^31 - 1) hangs it for minutes (found by fuzzing).
      const bool digits =
          !value.empty() && value.size() <= 2 && value.find_first_not_of("0123456789") == std::string::npos;
      ndims = digits ? std::atoi(value.c_str()) : 0;
      if (ndims < 1 || ndims > 16)
        return Error{file.string(), "NDims", "must be a whole number from 1 to 16, got '" + value.substr(0, 40) + "'"};
    }
    if (key == "DimSize")
      if (auto e = checkSizes(file.string(), "DimSize", value, ndims)) return e;
    if (key == "ElementDataFile") break;
  }
  return std::nullopt;
}

std::optional<Error> checkMetaImageData(const std::filesystem::path& file, uint64_t needBytes) {
  namespace fs = std::filesystem;
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::string line, dataFile;
  bool compressed = false;
  int64_t headerSize = 0;
  auto valueOf = metaValue;
  auto keyOf = metaKey;
  for (int lines = 0; lines < 200 && std::getline(in, line); ++lines) {
    const std::string key = keyOf(line);
    if (key == "CompressedData") compressed = valueOf(line) == "True";
    if (key == "HeaderSize") headerSize = std::atoll(valueOf(line).c_str());
    if (key == "ElementDataFile") {
      dataFile = valueOf(line);
      break;
    }
  }
  if (dataFile.empty() || compressed || headerSize < 0) return std::nullopt;
  std::error_code ec;
  uint64_t available = 0;
  std::string where;
  if (dataFile == "LOCAL") {
    const std::streamoff start = in.tellg();
    if (start < 0) return std::nullopt;
    const uint64_t size = fs::file_size(file, ec);
    if (ec) return std::nullopt;
    available = size > uint64_t(start) ? size - uint64_t(start) : 0;
    where = "after the header";
  } else {
    if (dataFile.find(' ') != std::string::npos || dataFile.find('%') != std::string::npos || dataFile == "LIST")
      return std::nullopt;  // slice lists and patterns: left to MetaIO
    const fs::path data = fs::path(dataFile).is_absolute() ? fs::path(dataFile) : file.parent_path() / dataFile;
    const uint64_t size = fs::file_size(data, ec);
    if (ec) return Error{file.string(), "ElementDataFile", "cannot open data file " + data.string()};
    available = size;
    where = "in " + data.string();
  }
  if (headerSize > 0) available = available > uint64_t(headerSize) ? available - uint64_t(headerSize) : 0;
  if (available >= needBytes) return std::nullopt;
  return Error{file.string(), "voxels",
               "file truncated: " + std::to_string(needBytes) + " voxel bytes expected " + where + ", file holds " +
                   std::to_string(available)};
}

}  // namespace seed::detail
