// SPDX-License-Identifier: MIT
// readVolume on arbitrary bytes. Byte 0 picks the extension (so one corpus covers every reader);
// the rest is the file. A read either fails with an Error or gives a volume within the budget.
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "engine/io/volume_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  static const bool detached = [] {  // what .nhdr / .mhd headers may point at
    std::vector<uint8_t> bytes(seed::fuzz::kDetachedDataBytes);
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = uint8_t(i * 37u);
    seed::fuzz::writeInput(seed::fuzz::kDetachedData, bytes.data(), bytes.size());
    return true;
  }();
  (void)detached;
  const char* ext = seed::fuzz::kVolumeExtensions[data[0] % std::size(seed::fuzz::kVolumeExtensions)];
  std::filesystem::path file;
  if (std::string(ext) == ".dcm") {  // a series folder holding this one slice
    std::filesystem::create_directories(seed::fuzz::scratchDir() / "series");
    seed::fuzz::writeInput("series/in.dcm", data + 1, size - 1);
    file = seed::fuzz::scratchDir() / "series";
  } else {
    file = seed::fuzz::writeInput(std::string("in") + ext, data + 1, size - 1);
  }
  seed::ReadOptions options;
  options.memoryBudgetBytes = seed::fuzz::kFuzzBudgetBytes;
  options.itkTimeoutSeconds = 3;  // under libFuzzer's 10 s: a slow ITK child is contained, not a hang
  seed::Result<seed::Volume> v = seed::readVolume(file, options);
  if (v) {
    const glm::ivec3 d = v->dims();
    if (d.x < 1 || d.y < 1 || d.z < 1) std::abort();
    // Conversions may double the native bytes transiently; the kept volume is within budget.
    if (v->bytes().size() > options.memoryBudgetBytes) std::abort();
    for (int a = 0; a < 3; ++a)
      if (!(v->spacingMm()[a] > 0.0)) std::abort();  // every reader promises spacing > 0
  } else if (v.error().reason.empty()) {
    std::abort();  // an Error must say why
  }
  return 0;
}
