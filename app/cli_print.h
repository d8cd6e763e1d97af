// SPDX-License-Identifier: MIT
#pragma once
// How seedlings-cli prints numbers and JSON: every number through engine/base/number_text.h, so
// text and JSON agree and a float 0.04 prints as 0.04.
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

namespace seed::cli {

// `j` with every number that is exactly a float replaced by tidyFloat of it (doubles that are
// not floats are left as they are); dump(2) of that. Prints as-is with a real JSON parser.
std::string jsonText(const nlohmann::json& j);

// jsonText(j) and a newline to `out` (stdout by default): a whole JSON document, nothing else.
void printJson(const nlohmann::json& j, std::FILE* out = stdout);

}  // namespace seed::cli
