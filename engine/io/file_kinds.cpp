// SPDX-License-Identifier: MIT
#include "engine/io/file_kinds.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

namespace seed {
namespace {

namespace fs = std::filesystem;

std::string lowerName(const fs::path& file) {
  std::string name = file.filename().string();
  for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

bool endsWith(const std::string& s, const char* tail) {
  const size_t n = std::strlen(tail);
  return s.size() > n && s.compare(s.size() - n, n, tail) == 0;
}

}  // namespace

bool hasDicomPreamble(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::array<char, 132> head{};
  if (!in.read(head.data(), head.size())) return false;
  return std::memcmp(head.data() + 128, "DICM", 4) == 0;
}

bool isVolumeFileName(const fs::path& file) {
  const std::string name = lowerName(file);
  if (name == "dicomdir") return true;
  for (const char* ext :
       {".nii", ".nii.gz", ".hdr", ".img", ".img.gz", ".nrrd", ".nhdr", ".mha", ".mhd", ".mnc", ".dcm", ".den"})
    if (endsWith(name, ext)) return true;
  return false;
}

bool isSessionFileName(const fs::path& file) { return endsWith(lowerName(file), ".json"); }

bool isMaskFileName(const fs::path& file) {
  const std::string name = lowerName(file);
  for (const char* ext : {".nii", ".nii.gz", ".nrrd", ".mha"})
    if (endsWith(name, ext)) return true;
  return false;
}

bool looksLikeDicomFolder(const fs::path& dir, int maxEntries) {
  std::error_code ec;
  fs::directory_iterator it(dir, fs::directory_options::skip_permission_denied, ec);
  if (ec) return false;
  int seen = 0;
  for (const fs::directory_iterator end; it != end && seen < maxEntries; it.increment(ec), ++seen) {
    if (ec) return false;
    std::error_code sec;
    if (!it->is_regular_file(sec)) continue;
    const std::string name = lowerName(it->path());
    if (name == "dicomdir" || endsWith(name, ".dcm") || hasDicomPreamble(it->path())) return true;
  }
  return false;
}

}  // namespace seed
