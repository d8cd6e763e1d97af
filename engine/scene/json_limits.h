// SPDX-License-Identifier: MIT
#pragma once
// Limits on JSON text, checked before it is parsed: nlohmann's parser recurses once per nesting
// level, so a deeply nested file (found by a hostile corpus: "[[[[..." 100k deep) overflows the
// stack, and a huge file is read into memory whole.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "engine/base/result.h"

namespace seed {

struct JsonLimits {
  int maxDepth = 64;                       // arrays and objects nested in each other
  uint64_t maxBytes = uint64_t(16) << 20;  // 16 MiB; shipped sessions are a few KiB
};

// An Error{file, "", reason} naming the line and column where the depth goes over the limit, or
// the size; nullopt when `text` is within them. One pass over the bytes, strings skipped (a
// bracket inside "..." does not count), no allocation.
std::optional<Error> checkJsonSize(uint64_t bytes, const std::string& file, const JsonLimits& limits = {});
std::optional<Error> checkJsonLimits(std::string_view text, const std::string& file, const JsonLimits& limits = {});

}  // namespace seed
