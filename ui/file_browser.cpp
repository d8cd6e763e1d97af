// SPDX-License-Identifier: MIT
#include "ui/file_browser.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <system_error>

#include "engine/io/file_kinds.h"
#include "engine/io/image.h"

namespace seed::ui {
namespace {

namespace fs = std::filesystem;

std::string lower(std::string s) {
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

int64_t secondsOf(fs::file_time_type t) {
  // file_clock -> system_clock without C++20's clock_cast (g++ 12 has it, but only for UTC/TAI).
  const auto sys = std::chrono::time_point_cast<std::chrono::seconds>(t - fs::file_time_type::clock::now() +
                                                                      std::chrono::system_clock::now());
  return sys.time_since_epoch().count();
}

}  // namespace

std::string modifiedText(int64_t s) {
  if (s == 0) return "";
  const std::time_t t = std::time_t(s);
  std::tm tm{};
  localtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M", &tm);
  return buf;
}

namespace {

fs::path absoluteOf(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

// lexically_normal keeps a trailing separator ("/tmp/x/"): drop it, except for the root.
fs::path tidy(fs::path p) {
  p = absoluteOf(p);
  if (!p.has_filename() && p.has_parent_path() && p != p.root_path()) p = p.parent_path();
  return p;
}

bool isDir(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

}  // namespace

const char* fileFilterName(FileFilter f) {
  switch (f) {
    case FileFilter::Openable:
      return "volumes and sessions";
    case FileFilter::Volumes:
      return "volumes (.nii .nrrd .mha .mnc .dcm .den ...)";
    case FileFilter::Sessions:
      return "sessions (.json)";
    case FileFilter::Masks:
      return "masks (.nii.gz .nii .nrrd .mha)";
    case FileFilter::Images:
      return "images (.png .jpg .tif .bmp)";
    case FileFilter::All:
      return "all files";
  }
  return "";
}

bool passesFilter(const std::string& name, FileFilter f) {
  switch (f) {
    case FileFilter::Openable:
      return isVolumeFileName(name) || isSessionFileName(name);
    case FileFilter::Volumes:
      return isVolumeFileName(name);
    case FileFilter::Sessions:
      return isSessionFileName(name);
    case FileFilter::Masks:
      return isMaskFileName(name);
    case FileFilter::Images:
      return imageFormatFor(name).ok();
    case FileFilter::All:
      return true;
  }
  return false;
}

std::vector<FileEntry> listFolder(const fs::path& dir, FileFilter filter, bool showHidden, std::string& error) {
  error.clear();
  std::vector<FileEntry> out;
  std::error_code ec;
  fs::directory_iterator it(dir, ec);
  if (ec) {
    error = dir.string() + ": " + ec.message();
    return {};
  }
  for (const fs::directory_iterator end; it != end; it.increment(ec)) {
    if (ec) {
      error = dir.string() + ": " + ec.message();
      return {};
    }
    FileEntry e;
    e.name = it->path().filename().string();
    if (!showHidden && !e.name.empty() && e.name[0] == '.') continue;
    std::error_code sec;
    const fs::file_status st = it->status(sec);  // follows links: a link to a folder is a folder
    e.unreadable = bool(sec) || st.type() == fs::file_type::not_found;
    e.folder = !e.unreadable && fs::is_directory(st);
    if (!e.folder && !passesFilter(e.name, filter)) continue;
    if (!e.folder && !e.unreadable) {
      const uintmax_t n = it->file_size(sec);
      e.sizeBytes = sec ? 0 : uint64_t(n);
    }
    const fs::file_time_type t = it->last_write_time(sec);
    e.modifiedS = sec ? 0 : secondsOf(t);
    out.push_back(std::move(e));
  }
  return out;
}

void sortEntries(std::vector<FileEntry>& v, SortBy by, bool ascending) {
  std::stable_sort(v.begin(), v.end(), [&](const FileEntry& a, const FileEntry& b) {
    if (a.folder != b.folder) return a.folder;
    const std::string la = lower(a.name), lb = lower(b.name);
    auto byName = [&] { return la != lb ? la < lb : a.name < b.name; };
    bool less = false, greater = false;
    if (by == SortBy::Size && a.sizeBytes != b.sizeBytes) {
      less = a.sizeBytes < b.sizeBytes;
      greater = !less;
    } else if (by == SortBy::Modified && a.modifiedS != b.modifiedS) {
      less = a.modifiedS < b.modifiedS;
      greater = !less;
    } else {
      less = byName();
      greater = !less && (la != lb || a.name != b.name);
    }
    return ascending ? less : greater;
  });
}

std::string displayName(const std::string& name) {
  std::string out;
  const auto* s = reinterpret_cast<const unsigned char*>(name.data());
  const size_t n = name.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    if (c < 0x20 || c == 0x7f) {
      out += '?';
      ++i;
      continue;
    }
    if (c < 0x80) {
      // "##" would end an ImGui label (the rest hidden): shown as "# #".
      if (c == '#' && !out.empty() && out.back() == '#') out += ' ';
      out += char(c);
      ++i;
      continue;
    }
    // A well-formed UTF-8 sequence (no overlongs, no surrogates) is kept whole.
    const int len = c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    bool ok = len > 0 && i + size_t(len) <= n;
    for (int k = 1; ok && k < len; ++k) ok = (s[i + size_t(k)] & 0xc0) == 0x80;
    if (ok && len == 3) ok = !(c == 0xe0 && s[i + 1] < 0xa0) && !(c == 0xed && s[i + 1] >= 0xa0);
    if (ok && len == 4) ok = !(c == 0xf0 && s[i + 1] < 0x90) && !(c == 0xf4 && s[i + 1] >= 0x90);
    if (!ok) {
      out += '?';
      ++i;
      continue;
    }
    out.append(name, i, size_t(len));
    i += size_t(len);
  }
  return out;
}

std::string sizeText(uint64_t b) {
  char buf[32];
  if (b < 1024)
    std::snprintf(buf, sizeof buf, "%llu B", static_cast<unsigned long long>(b));
  else if (b < 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f KB", double(b) / 1024.0);
  else if (b < 1024ull * 1024 * 1024)
    std::snprintf(buf, sizeof buf, "%.1f MB", double(b) / (1024.0 * 1024.0));
  else
    std::snprintf(buf, sizeof buf, "%.1f GB", double(b) / (1024.0 * 1024.0 * 1024.0));
  return buf;
}

static bool outside(const FileBrowserState& s, const fs::path& p) {
  if (s.root.empty()) return false;
  const fs::path rel = p.lexically_relative(tidy(s.root));
  return rel.empty() || *rel.begin() == "..";
}

bool browseTo(FileBrowserState& s, const fs::path& dir) {
  const fs::path d = tidy(dir);
  if (outside(s, d)) {
    s.error = d.string() + ": outside " + s.root.string() + " (SEEDLINGS_FILE_ROOT)";
    s.pathField = s.dir.string();
    return false;
  }
  std::string error;
  std::vector<FileEntry> entries = listFolder(d, s.filter, s.showHidden, error);
  if (!error.empty()) {
    s.error = "cannot list " + error;
    s.pathField = s.dir.string();
    return false;
  }
  sortEntries(entries, s.sortBy, s.ascending);
  s.dir = d;
  s.entries = std::move(entries);
  s.pathField = d.string();
  s.error.clear();
  s.confirmOverwrite = false;
  select(s, -1);
  return true;
}

void refresh(FileBrowserState& s) {
  const std::string keep = s.selected >= 0 && s.selected < int(s.entries.size()) ? s.entries[s.selected].name : "";
  browseTo(s, s.dir);
  for (int i = 0; i < int(s.entries.size()); ++i)
    if (s.entries[i].name == keep) select(s, i);
}

bool goParent(FileBrowserState& s) {
  const fs::path parent = s.dir.parent_path();
  if (parent.empty() || parent == s.dir) return false;
  const std::string from = s.dir.filename().string();
  if (!browseTo(s, parent)) return false;
  for (int i = 0; i < int(s.entries.size()); ++i)
    if (s.entries[i].name == from) select(s, i);  // where we came from stays selected
  return true;
}

bool goHome(FileBrowserState& s) {
  const char* home = std::getenv("HOME");
  std::error_code ec;
  return browseTo(s, home && *home ? fs::path(home) : fs::current_path(ec));
}

void select(FileBrowserState& s, int index) {
  s.selected = index >= 0 && index < int(s.entries.size()) ? index : -1;
  const bool folder = s.selected >= 0 && s.entries[s.selected].folder;
  if (s.mode == BrowserMode::Save && s.selected >= 0 && !folder) s.nameField = s.entries[s.selected].name;
  s.dicomHere =
      s.mode == BrowserMode::Open && looksLikeDicomFolder(folder ? s.dir / s.entries[s.selected].name : s.dir);
}

BrowserAction activate(FileBrowserState& s, int index) {
  if (index < 0 || index >= int(s.entries.size())) return BrowserAction::None;
  const FileEntry e = s.entries[index];
  if (e.folder) {
    browseTo(s, s.dir / e.name);
    return BrowserAction::None;
  }
  if (s.mode == BrowserMode::Save) return submitPath(s, e.name);
  if (e.unreadable) {
    s.error = displayName(e.name) + ": cannot be read (a broken link or no permission)";
    return BrowserAction::None;
  }
  s.chosen = s.dir / e.name;
  return BrowserAction::Chosen;
}

BrowserAction submitPath(FileBrowserState& s, const std::string& typed) {
  if (typed.empty()) return BrowserAction::None;
  fs::path p = typed;
  if (typed[0] == '~' && (typed.size() == 1 || typed[1] == '/'))
    if (const char* home = std::getenv("HOME")) p = fs::path(home) / typed.substr(typed.size() > 1 ? 2 : 1);
  if (p.is_relative()) p = s.dir / p;
  p = p.lexically_normal();
  if (outside(s, p)) {
    s.error = p.string() + ": outside " + s.root.string() + " (SEEDLINGS_FILE_ROOT)";
    return BrowserAction::None;
  }
  if (isDir(p)) {
    browseTo(s, p);
    return BrowserAction::None;
  }
  std::error_code ec;
  if (s.mode == BrowserMode::Open) {
    if (!fs::exists(p, ec)) {
      s.error = p.string() + ": no such file or folder";
      return BrowserAction::None;
    }
    s.chosen = p;
    return BrowserAction::Chosen;
  }
  if (!p.has_filename()) {
    s.error = "type a file name";
    return BrowserAction::None;
  }
  if (!s.extension.empty() && !p.has_extension()) p += s.extension;
  if (!isDir(p.parent_path())) {
    s.error = p.parent_path().string() + ": no such folder";
    return BrowserAction::None;
  }
  s.chosen = p;
  if (fs::exists(p, ec)) {
    s.confirmOverwrite = true;
    return BrowserAction::None;
  }
  return BrowserAction::Chosen;
}

BrowserAction chooseFolder(FileBrowserState& s) {
  const bool folder = s.selected >= 0 && s.entries[s.selected].folder;
  s.chosen = folder ? s.dir / s.entries[s.selected].name : s.dir;
  return BrowserAction::Chosen;
}

BrowserAction confirmOverwrite(FileBrowserState& s, bool yes) {
  s.confirmOverwrite = false;
  return yes ? BrowserAction::Chosen : BrowserAction::None;
}

void openFileBrowser(FileBrowserState& s, BrowserMode mode, const std::string& title, std::vector<FileFilter> filters,
                     const fs::path& startDir, const std::string& name, const std::string& extension) {
  s.mode = mode;
  s.title = title;
  s.filters = filters.empty() ? std::vector<FileFilter>{FileFilter::All} : std::move(filters);
  s.filter = s.filters.front();
  s.extension = extension;
  s.nameField = name;
  s.chosen.clear();
  s.confirmOverwrite = false;
  s.openRequested = true;
  std::error_code ec;
  for (const fs::path& d : {startDir, s.dir, fs::current_path(ec), s.root})
    if (!d.empty() && browseTo(s, d)) break;
}

}  // namespace seed::ui
