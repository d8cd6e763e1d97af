// SPDX-License-Identifier: MIT
#include "engine/scene/json_limits.h"

namespace seed {

std::optional<Error> checkJsonSize(uint64_t bytes, const std::string& file, const JsonLimits& limits) {
  if (bytes <= limits.maxBytes) return std::nullopt;
  return Error{file, "",
               "file is " + std::to_string(bytes) + " bytes, over the limit of " + std::to_string(limits.maxBytes) +
                   " bytes for a JSON file"};
}

std::optional<Error> checkJsonLimits(std::string_view text, const std::string& file, const JsonLimits& limits) {
  if (auto e = checkJsonSize(text.size(), file, limits)) return e;
  int depth = 0;
  size_t line = 1, column = 0;
  bool inString = false, escaped = false;
  for (char c : text) {
    ++column;
    if (c == '\n') ++line, column = 0;
    if (inString) {
      if (escaped)
        escaped = false;
      else if (c == '\\')
        escaped = true;
      else if (c == '"')
        inString = false;
      continue;
    }
    if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > limits.maxDepth)
        return Error{file, "",
                     "line " + std::to_string(line) + ", column " + std::to_string(column) + ": nesting deeper than " +
                         std::to_string(limits.maxDepth) + " levels"};
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;  // unbalanced closers are the parser's to report
    }
  }
  return std::nullopt;
}

}  // namespace seed
