// SPDX-License-Identifier: MIT
#include "ui/recent_files.h"

#include <algorithm>
#include <fstream>
#include <system_error>

#include <imgui.h>
#include <nlohmann/json.hpp>

#include "engine/base/atomic_file.h"
#include "ui/file_browser.h"

namespace seed::ui {
namespace {

namespace fs = std::filesystem;

bool exists(const std::string& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

RecentFiles loadRecentFiles(const fs::path& file) {
  RecentFiles r;
  std::ifstream in(file);
  if (!in) return r;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    for (const nlohmann::json& p : j.at("recent"))
      if (p.is_string() && !p.get<std::string>().empty()) addRecentFile(r, p.get<std::string>());
  } catch (const std::exception&) {
    return RecentFiles{};
  }
  std::reverse(r.paths.begin(), r.paths.end());  // added oldest last: back in file order
  return r;
}

bool saveRecentFiles(const RecentFiles& r, const fs::path& file) {
  nlohmann::json j = {{"recent", r.paths}};
  std::error_code ec;
  fs::create_directories(file.parent_path(), ec);
  std::string text;
  try {
    text = j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";  // any bytes in a name
  } catch (const std::exception&) {
    return false;
  }
  return writeFileAtomic(file, text).ok();
}

void addRecentFile(RecentFiles& r, const fs::path& path) {
  std::error_code ec;
  fs::path abs = fs::absolute(path, ec);
  const std::string p = (ec ? path : abs).lexically_normal().string();
  r.paths.erase(std::remove(r.paths.begin(), r.paths.end(), p), r.paths.end());
  r.paths.insert(r.paths.begin(), p);
  if (int(r.paths.size()) > kMaxRecent) r.paths.resize(size_t(kMaxRecent));
}

void removeRecentFile(RecentFiles& r, int index) {
  if (index >= 0 && index < int(r.paths.size())) r.paths.erase(r.paths.begin() + index);
}

void removeMissingRecentFiles(RecentFiles& r) {
  r.paths.erase(std::remove_if(r.paths.begin(), r.paths.end(), [](const std::string& p) { return !exists(p); }),
                r.paths.end());
}

RecentAction drawRecentFilesMenu(const RecentFiles& r) {
  RecentAction a;
  if (r.paths.empty()) ImGui::TextDisabled("(nothing opened yet)");
  bool anyMissing = false;
  for (int i = 0; i < int(r.paths.size()); ++i) {
    ImGui::PushID(i);
    const std::string shown = displayName(r.paths[size_t(i)]);
    if (exists(r.paths[size_t(i)])) {
      if (ImGui::MenuItem(shown.c_str())) a = {RecentAction::Open, i};
    } else {
      anyMissing = true;
      // A missing file cannot be opened; its own item removes it.
      if (ImGui::MenuItem((shown + "  (missing: remove)").c_str())) a = {RecentAction::Remove, i};
    }
    ImGui::PopID();
  }
  if (!r.paths.empty()) {
    ImGui::Separator();
    if (ImGui::MenuItem("remove missing", nullptr, false, anyMissing)) a = {RecentAction::Remove, -1};
    if (ImGui::MenuItem("clear list")) a = {RecentAction::Clear, -1};
  }
  return a;
}

}  // namespace seed::ui
