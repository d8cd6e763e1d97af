// SPDX-License-Identifier: MIT
// loadSession on arbitrary JSON text. A session that loads must survive its own round trip:
// sessionFromJson(toJson(s)) succeeds and gives the same JSON again.
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "engine/scene/session.h"
#include "engine/scene/session_json.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = seed::fuzz::writeInput("in.json", data, size);
  seed::Result<seed::Session> s = seed::loadSession(file);
  if (!s) return 0;
  const nlohmann::json j = seed::toJson(*s);
  seed::Result<seed::Session> again = seed::sessionFromJson(j, "round-trip");
  if (!again) {
    std::fprintf(stderr, "saved session does not load again: %s\n%s\n", again.error().message().c_str(),
                 j.dump().c_str());
    std::abort();
  }
  if (seed::toJson(*again) != j) {
    std::fprintf(stderr, "round trip changed the session:\n%s\n%s\n", j.dump().c_str(),
                 seed::toJson(*again).dump().c_str());
    std::abort();
  }
  return 0;
}
