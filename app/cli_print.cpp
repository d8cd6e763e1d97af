// SPDX-License-Identifier: MIT
#include "app/cli_print.h"

#include "engine/base/number_text.h"

namespace seed::cli {
namespace {

void tidy(nlohmann::json& j) {
  if (j.is_number_float()) {
    const double d = j.get<double>();
    const float f = float(d);
    if (double(f) == d) j = tidyFloat(f);
    return;
  }
  if (j.is_structured())
    for (nlohmann::json& child : j) tidy(child);
}

}  // namespace

std::string jsonText(const nlohmann::json& j) {
  nlohmann::json copy = j;
  tidy(copy);
  return copy.dump(2);
}

void printJson(const nlohmann::json& j, std::FILE* out) {
  std::fprintf(out, "%s\n", jsonText(j).c_str());
  std::fflush(out);
}

}  // namespace seed::cli
