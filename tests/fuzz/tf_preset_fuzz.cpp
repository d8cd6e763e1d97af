// SPDX-License-Identifier: MIT
// The ParaView preset reader (engine/scene/tf_preset.h) on arbitrary text. A refusal has a
// reason; a preset that reads can be written (or is refused with a reason) and what is written
// reads again, as one preset of the same name.
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "engine/scene/tf_preset.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  auto presets = seed::paraViewPresetsFromText(text, "in.json");
  if (!presets) {
    if (presets.error().reason.empty()) std::abort();
    return 0;
  }
  for (const seed::NamedTransferFunction& p : *presets) {
    auto written = seed::paraViewPresetText(p.name, p.tf);
    if (!written) {
      if (written.error().reason.empty()) std::abort();
      continue;  // not expressible as a preset (e.g. gradient opacity)
    }
    auto again = seed::paraViewPresetsFromText(*written, "round-trip");
    if (!again || again->size() != 1 || again->front().name != p.name) {
      std::fprintf(stderr, "a preset does not read back to itself:\n%s\n", written->c_str());
      std::abort();
    }
  }
  return 0;
}
