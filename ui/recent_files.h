// SPDX-License-Identifier: MIT
#pragma once
// File > Open recent: the last opened or saved sessions, volumes and DICOM folders, newest
// first, kept in <config>/recent.json beside layout.json. A file that is gone stays listed as
// missing until removed (a folder may come back when a disk is mounted again). GUI thread only.
#include <filesystem>
#include <string>
#include <vector>

namespace seed::ui {

struct RecentFiles {
  std::vector<std::string> paths;  // absolute, newest first, no duplicates, at most kMaxRecent
  bool operator==(const RecentFiles&) const = default;
};
inline constexpr int kMaxRecent = 12;

// Empty when the file is missing or unreadable or not the expected JSON (a preference, not data).
RecentFiles loadRecentFiles(const std::filesystem::path& file);
// Atomic; false when it could not be written (the caller may say so, nothing else depends on it).
bool saveRecentFiles(const RecentFiles& recent, const std::filesystem::path& file);
// `path` made absolute to the front (moved there when listed); the oldest drop past kMaxRecent.
void addRecentFile(RecentFiles& recent, const std::filesystem::path& path);
void removeRecentFile(RecentFiles& recent, int index);  // out of range: nothing
void removeMissingRecentFiles(RecentFiles& recent);     // every path that does not exist now

struct RecentAction {
  enum Kind { None, Open, Remove, Clear } kind = None;
  int index = -1;  // Open, Remove: the entry; Remove with -1: every missing one
};
// The items of an open "Open recent" menu: each path (a missing one says "(missing: remove)" and
// clicking it removes it), then "remove missing" and "clear list". One stat per entry.
RecentAction drawRecentFilesMenu(const RecentFiles& recent);

}  // namespace seed::ui
