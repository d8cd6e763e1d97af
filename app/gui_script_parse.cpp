// SPDX-License-Identifier: MIT
// The workbench script's pure parser (no ImGui, no GL): a future fuzz target.
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "app/gui_script.h"
#include "engine/base/check.h"

namespace seed::gui {
namespace {

// Command -> (fewest, most) arguments.
const std::map<std::string, std::pair<int, int>>& commands() {
  static const std::map<std::string, std::pair<int, int>> kCommands = {
      {"wait-idle", {0, 1}},       {"wait-growth", {0, 1}},  {"wait-frames", {1, 1}},
      {"wait-open", {0, 0}},       {"wait-file", {1, 2}},    {"set", {2, 2}},
      {"rebuild", {0, 0}},         {"click-slice", {2, 2}},  {"slice-depth", {1, 1}},
      {"picker-rotate", {2, 2}},   {"mode", {1, 1}},         {"seedling-matte", {2, 2}},
      {"priority", {2, 2}},        {"seedling-add", {0, 0}}, {"seedling-remove", {1, 1}},
      {"seedling-select", {1, 1}}, {"reset-growth", {0, 0}}, {"record-start", {1, 1}},
      {"record-stop", {0, 0}},     {"open", {1, 1}},         {"grow", {1, 1}},
      {"grow-start", {0, 1}},      {"grow-pause", {0, 0}},   {"scrub", {1, 1}},
      {"save-live-image", {1, 1}}, {"screenshot", {1, 1}},   {"save-session", {1, 1}},
      {"print-status", {0, 0}},    {"dump-widgets", {1, 1}}, {"bench-phase", {1, 1}},
      {"bench-end", {0, 0}},       {"bench-drag", {1, 1}},   {"bench-grow", {2, 2}},
      {"bench-scrub", {1, 1}},     {"bench-sweep", {1, 1}},  {"bench-print", {0, 0}},
      {"press-quit", {0, 0}},      {"press-record", {1, 1}}, {"quit", {0, 0}}};
  return kCommands;
}

}  // namespace

Result<std::vector<ScriptLine>> parseScript(std::string_view text, const std::string& file) {
  std::vector<ScriptLine> out;
  int n = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = text.substr(pos, end - pos);
    pos = end + 1;
    ++n;
    ScriptLine s{n, {}};
    std::istringstream ss{std::string(line)};
    for (std::string w; ss >> w;) {
      if (w[0] == '#') break;
      s.words.push_back(w);
    }
    if (s.words.empty()) continue;
    const auto it = commands().find(s.words[0]);
    const std::string where = "line " + std::to_string(n);
    if (it == commands().end()) return Error{file, where, "unknown command '" + s.words[0] + "'"};
    const int args = int(s.words.size()) - 1;
    if (args < it->second.first || args > it->second.second)
      return Error{file, where,
                   s.words[0] + " takes " + std::to_string(it->second.first) +
                       (it->second.second != it->second.first ? " to " + std::to_string(it->second.second) : "") +
                       " arguments, got " + std::to_string(args)};
    out.push_back(std::move(s));
  }
  return out;
}

Result<std::vector<ScriptLine>> readScript(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string(), "", "cannot open script"};
  std::ostringstream text;
  text << in.rdbuf();
  return parseScript(text.str(), file.string());
}

std::vector<ScriptLine> benchScript() {
  const char* text =
      "wait-idle 120\n"
      "bench-phase drag\nbench-drag 90\nwait-idle\nbench-end\n"
      "click-slice 0.5 0.5\nwait-frames 2\nseedling-add\nwait-frames 2\n"
      "priority eligibility 0\npriority max-voxels 40000\nwait-idle\n"
      "bench-phase grow\nbench-grow 60 100\nwait-idle\nbench-end\n"
      "bench-phase scrub\nbench-scrub 90\nwait-idle\nbench-end\n"
      "bench-phase scrub_sweep\nbench-sweep 90\nwait-idle\nbench-end\n"
      "bench-print\nquit\n";
  Result<std::vector<ScriptLine>> r = parseScript(text, "bench");
  SEED_CHECK(r.ok());
  return std::move(*r);
}

}  // namespace seed::gui
