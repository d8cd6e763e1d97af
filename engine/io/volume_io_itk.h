// SPDX-License-Identifier: MIT
#pragma once
// The ITK read (engine/io/volume_io_itk.cpp) with what tests and benchmarks look into; readVolume
// calls detail::readWithItk (engine/io/volume_io.h), which is this with the default hooks.
#include <filesystem>

#include "engine/base/result.h"
#include "engine/io/isolated_read.h"
#include "engine/io/volume_io.h"

namespace seed::detail {

struct ItkReadHooks {
  // Unscaled uint8/int16/uint16/float32 NIfTI-1 voxels are read by our own code, straight into
  // the Volume's buffer (engine/io/nifti_voxels.h). Off, ITK reads them as it reads other types:
  // the oracle the tests compare our read with.
  bool ownNiftiVoxels = true;
  ReaderMemory* memory = nullptr;  // when set and the read ran in a child process: its figures
};
Result<Volume> readWithItk(const std::filesystem::path& file, const ReadOptions& options, const ItkReadHooks& hooks);

}  // namespace seed::detail
