// SPDX-License-Identifier: MIT
// The workbench's script parser (app/gui_script_parse.cpp) on arbitrary bytes. A script that
// parses must parse again, to the same commands, from its own words written one command a line,
// and every line keeps at least its command word.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>

#include "app/gui_script.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const auto parsed = seed::gui::parseScript(text, "in.txt");
  if (!parsed) {
    if (parsed.error().field.rfind("line ", 0) != 0 || parsed.error().reason.empty()) {
      std::fprintf(stderr, "error without a line or a reason: %s\n", parsed.error().message().c_str());
      std::abort();
    }
    return 0;
  }
  std::string again;
  for (const seed::gui::ScriptLine& line : *parsed) {
    if (line.words.empty()) std::abort();
    for (const std::string& w : line.words) again += w + " ";
    again += "\n";
  }
  const auto reparsed = seed::gui::parseScript(again, "again.txt");
  if (!reparsed || reparsed->size() != parsed->size()) {
    std::fprintf(stderr, "a parsed script does not parse again:\n%s\n", again.c_str());
    std::abort();
  }
  for (size_t i = 0; i < parsed->size(); ++i)
    if ((*parsed)[i].words != (*reparsed)[i].words) std::abort();
  return 0;
}
