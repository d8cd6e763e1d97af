// SPDX-License-Identifier: MIT
// readRawVolume with a fuzzed RawSpec: the first kSpecBytes bytes are the spec (3 x int32 dims,
// type, endianness, uint64 header bytes, 3 x double spacing), the rest is the file.
#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "engine/io/volume_io.h"
#include "tests/fuzz/fuzz_input.h"

namespace {
constexpr size_t kSpecBytes = 12 + 1 + 1 + 8 + 24;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < kSpecBytes) return 0;
  seed::RawSpec spec;
  int32_t dims[3];
  std::memcpy(dims, data, 12);
  spec.dims = glm::ivec3(dims[0], dims[1], dims[2]);
  spec.type = seed::ScalarType(data[12] % 4);
  spec.bigEndian = data[13] & 1;
  std::memcpy(&spec.headerBytes, data + 14, 8);
  double spacing[3];
  std::memcpy(spacing, data + 22, 24);
  spec.spacingMm = glm::dvec3(spacing[0], spacing[1], spacing[2]);
  const auto file = seed::fuzz::writeInput("in.raw", data + kSpecBytes, size - kSpecBytes);
  seed::ReadOptions options;
  options.memoryBudgetBytes = seed::fuzz::kFuzzBudgetBytes;
  seed::Result<seed::Volume> v = seed::readRawVolume(file, spec, options);
  if (v) {
    // A raw read succeeds only when the file holds exactly header + voxels.
    const uint64_t expected =
        uint64_t(dims[0]) * uint64_t(dims[1]) * uint64_t(dims[2]) * seed::scalarTypeBytes(spec.type);
    if (v->dims() != spec.dims || v->bytes().size() != expected) std::abort();
    if (spec.headerBytes + expected != size - kSpecBytes) std::abort();
  }
  return 0;
}
