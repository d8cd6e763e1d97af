// SPDX-License-Identifier: MIT
// Our own NIfTI-2 / NIfTI-1 pair / ANALYZE reader (engine/io/nifti_family.cpp) on arbitrary
// bytes, in process (no ITK, no child: fast). Byte 0 picks the layout: even, one .nii file;
// odd, a .hdr/.img pair split after the header its first four bytes announce (348 or 540,
// else 348). Byte 1 picks the frame asked for (0, 1, or the time MIP). A read either fails with
// an Error that says why or gives a volume within the budget with spacing > 0.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include "engine/io/nifti_family.h"
#include "engine/io/volume_io.h"
#include "tests/fuzz/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 2) return 0;
  const bool pair = data[0] & 1;
  const int frame = data[1] % 3 == 2 ? seed::kFrameMip : data[1] % 3;
  data += 2;
  size -= 2;
  std::filesystem::path file;
  if (pair) {
    int32_t announced = 0;
    if (size >= 4) std::memcpy(&announced, data, 4);
    const size_t split = std::min(size, announced == 540 ? size_t(540) : size_t(348));
    file = seed::fuzz::writeInput("in.hdr", data, split);
    seed::fuzz::writeInput("in.img", data + split, size - split);
  } else {
    file = seed::fuzz::writeInput("in.nii", data, size);
  }
  seed::ReadOptions options;
  options.memoryBudgetBytes = seed::fuzz::kFuzzBudgetBytes;
  options.frame = frame;
  seed::Result<seed::Volume> v = seed::detail::readOwnNifti(file, options);
  if (v) {
    const glm::ivec3 d = v->dims();
    if (d.x < 1 || d.y < 1 || d.z < 1) std::abort();
    if (v->bytes().size() > options.memoryBudgetBytes) std::abort();
    for (int a = 0; a < 3; ++a)
      if (!(v->spacingMm()[a] > 0.0)) std::abort();
  } else if (v.error().reason.empty()) {
    std::abort();
  }
  return 0;
}
