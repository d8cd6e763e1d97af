// SPDX-License-Identifier: MIT
// The workbench script's pure parser (no ImGui, no GL): a future fuzz target.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <utility>

#include "app/gui_script.h"
#include "engine/base/check.h"

namespace seed::gui {
namespace {

// Command -> its arguments' kinds and how many may be left out at the end. Kinds: 'n' a finite
// number, 'i' a count (an integer 0 .. 2^31-1), 'w' a word (a path, a field name, a JSON value),
// 'm' a render mode.
struct Signature {
  const char* kinds;
  int optional;
};

const std::map<std::string, Signature>& commands() {
  static const std::map<std::string, Signature> kCommands = {{"wait-idle", {"n", 1}},
                                                             {"wait-growth", {"n", 1}},
                                                             {"wait-preview", {"nn", 1}},
                                                             {"wait-frames", {"i", 0}},
                                                             {"wait-open", {"", 0}},
                                                             {"wait-file", {"wn", 1}},
                                                             {"set", {"ww", 0}},
                                                             {"rebuild", {"", 0}},
                                                             {"click-slice", {"nn", 0}},
                                                             {"slice-depth", {"n", 0}},
                                                             {"picker-rotate", {"nn", 0}},
                                                             {"slice-crosshair", {"iii", 0}},
                                                             {"slice-window", {"nn", 0}},
                                                             {"mode", {"m", 0}},
                                                             {"seedling-matte", {"wn", 0}},
                                                             {"priority", {"wn", 0}},
                                                             {"seedling-add", {"", 0}},
                                                             {"seedling-remove", {"i", 0}},
                                                             {"seedling-select", {"i", 0}},
                                                             {"reset-growth", {"", 0}},
                                                             {"record-start", {"w", 0}},
                                                             {"record-stop", {"", 0}},
                                                             {"open", {"w", 0}},
                                                             {"grow", {"i", 0}},
                                                             {"grow-start", {"i", 1}},
                                                             {"grow-pause", {"", 0}},
                                                             {"scrub", {"i", 0}},
                                                             {"save-live-image", {"w", 0}},
                                                             {"screenshot", {"w", 0}},
                                                             {"save-session", {"w", 0}},
                                                             {"print-status", {"", 0}},
                                                             {"dump-widgets", {"w", 0}},
                                                             {"bench-phase", {"w", 0}},
                                                             {"bench-end", {"", 0}},
                                                             {"bench-drag", {"i", 0}},
                                                             {"bench-grow", {"ii", 0}},
                                                             {"bench-scrub", {"i", 0}},
                                                             {"bench-sweep", {"i", 0}},
                                                             {"bench-print", {"", 0}},
                                                             {"press-quit", {"", 0}},
                                                             {"press-record", {"w", 0}},
                                                             {"press-save", {"w", 0}},
                                                             {"tf-import", {"w", 0}},
                                                             {"tf-export", {"w", 0}},
                                                             {"quit", {"", 0}},
                                                             {"frame", {"w", 0}}};
  return kCommands;
}

// The File menu's commands (run by GuiApp::runFileCommand, app/gui_files.cpp).
const std::map<std::string, Signature>& fileCommands() {
  static const std::map<std::string, Signature> kFileCommands = {
      {"drop", {"w", 0}},    {"export-mask", {"w", 0}}, {"screenshot-live", {"w", 0}},
      {"save-as", {"w", 0}}, {"wait-files", {"", 0}},
  };
  return kFileCommands;
}

// Why `word` is not of `kind`, or empty when it is.
std::string kindError(char kind, const std::string& word) {
  if (kind == 'w') return "";
  if (kind == 'm')
    return word == "composite" || word == "mip" || word == "side-by-side"
               ? ""
               : "'" + word + "' is not a render mode (composite, mip, side-by-side)";
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(word.c_str(), &end);
  if (end == word.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
    return "'" + word + "' is not a finite number";
  if (kind == 'i' && (v < 0 || v > 2147483647.0 || v != std::floor(v)))
    return "'" + word + "' is not a count (an integer from 0 to 2147483647)";
  return "";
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
    const auto& table = fileCommands().count(s.words[0]) ? fileCommands() : commands();
    const auto it = table.find(s.words[0]);
    const std::string where = "line " + std::to_string(n);
    if (it == table.end()) return Error{file, where, "unknown command '" + s.words[0] + "'"};
    const int args = int(s.words.size()) - 1;
    const int most = int(std::strlen(it->second.kinds)), fewest = most - it->second.optional;
    if (args < fewest || args > most)
      return Error{file, where,
                   s.words[0] + " takes " + std::to_string(fewest) +
                       (most != fewest ? " to " + std::to_string(most) : "") + " arguments, got " +
                       std::to_string(args)};
    for (int k = 0; k < args; ++k)
      if (const std::string why = kindError(it->second.kinds[k], s.words[size_t(k) + 1]); !why.empty())
        return Error{file, where, s.words[0] + ": argument " + std::to_string(k + 1) + ": " + why};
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
      "bench-phase cache_build\nset /camera/azimuthDeg 40\nrebuild\nwait-idle 120\nbench-end\n"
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
