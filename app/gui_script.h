// SPDX-License-Identifier: MIT
#pragma once
// The workbench's scripted actions (tests, --bench-ui): one command per line, words separated
// by blanks, '#' starts a comment. Parsing is pure (a future fuzz target); running is
// GuiApp::runScript (app/gui_script.cpp); parsing in app/gui_script_parse.cpp.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "engine/base/result.h"

namespace seed::gui {

struct ScriptLine {
  int line = 0;  // 1-based line of the script text
  std::vector<std::string> words;
  bool operator==(const ScriptLine&) const = default;
};

// Splits `text` into commands; every command name must be known and take its number of
// arguments, else Error{file, "line N", reason}. No side effects, any input.
Result<std::vector<ScriptLine>> parseScript(std::string_view text, const std::string& file);
Result<std::vector<ScriptLine>> readScript(const std::filesystem::path& file);

// --bench-ui: a fixed TF drag, grow, scrub and slider sweep, then bench-print and quit.
std::vector<ScriptLine> benchScript();

}  // namespace seed::gui
