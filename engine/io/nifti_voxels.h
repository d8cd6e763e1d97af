// SPDX-License-Identifier: MIT
#pragma once
// NIfTI-1 voxels kept as stored (uint8, int16, uint16, float32, unscaled), read by our own code
// straight into the Volume's buffer: ITK's reader would hold the image a second time (nifticlib's
// buffer) beside ours, and turns NaN floats into 0. Other types and scaled files stay with ITK.
// Internal to engine/io (engine/io/volume_io_itk.cpp); no ITK here.
#include <cstdint>
#include <optional>
#include <string>

#include "engine/base/result.h"
#include "engine/io/volume.h"
#include "engine/io/volume_io_itk_nifti.h"
#include "engine/io/voxel_buffer.h"

namespace seed::detail {

// The type `h`'s voxels are kept as when they need neither conversion nor scaling: datatype
// uint8, int16, uint16 or float32 with scl_slope 0, or 1 with scl_inter 0. nullopt otherwise.
std::optional<ScalarType> niftiStoredType(const NiftiHeader& h);

// Frame `frame` (0-based, or kFrameMip: the per-voxel maximum) of the `frames` frames of
// `frameVoxels` voxels of `type` at vox_offset, byte-swapped when the header is: in a buffer from
// `voxels` (one frame of a 4-D file is read straight into it too; a MIP goes through the heap).
// All of the voxel block must be present: Error{name, "voxels", ...} when it is cut short or its
// gzip stream is corrupt. Throws std::bad_alloc as the allocator does.
Result<VoxelBuffer> readNiftiVoxels(const std::string& name, const NiftiHeader& h, ScalarType type, int64_t frameVoxels,
                                    int frames, int frame, VoxelAllocator& voxels);

// The same check alone, before ITK reads `voxelCount` voxels of bitpix bits (nifticlib pads a
// short .nii.gz with zeros): nullopt when the whole block is there.
std::optional<Error> checkNiftiVoxelBlock(const std::string& name, const NiftiHeader& h, uint64_t voxelCount);

}  // namespace seed::detail
