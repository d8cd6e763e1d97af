// SPDX-License-Identifier: MIT
#pragma once
// The NIfTI-1 header fields the ITK reader checks itself, the NIfTI affine by its codes, and
// the LPS to RAS conversion: for engine/io/volume_io_itk.cpp only (seed::detail).
#include <algorithm>
#include <cstdint>
#include <cstring>
#include <optional>
#include <string>

#include "engine/io/volume.h"

namespace seed::detail {

// nifti1_io, under ITK, silently turns pixdim <= 0 into 1, NaN/Inf float voxels into 0, and a
// short .nii.gz into a zero-padded volume. So for single-file NIfTI-1 we read the header
// ourselves, check pixdim, read float32 voxels ourselves and check that the data is all there.
struct NiftiHeader {
  bool swapped = false;
  int16_t dim[8] = {};
  int16_t datatype = 0, bitpix = 0;
  float pixdim[8] = {};
  float voxOffset = 0, sclSlope = 0, sclInter = 0;
  int16_t qformCode = 0, sformCode = 0;
  float orientation[18] = {};  // quatern_b/c/d, qoffset_x/y/z, srow_x/y/z (bytes 256..323)
};

// Empty optional when the file is not a single-file NIfTI-1 (left entirely to ITK).
std::optional<NiftiHeader> readNiftiHeader(const std::string& name);
constexpr int16_t kNiftiFloat32 = 16;

// The NIfTI affine by its codes, as nibabel's get_best_affine: the sform when sform_code > 0,
// else the qform when qform_code > 0, else nibabel's default (x flipped, centred on the grid).
VolumeGeometry niftiGeometry(const NiftiHeader& header, const glm::ivec3& dims);

// ITK's world is LPS, ours RAS (engine/io/volume.h): x and y of origin and direction negate.
VolumeGeometry rasFromLps(VolumeGeometry g);

// Bytes actually read from the (gzip or plain) file's decompressed `offset`: -1 when it does not
// open or its stream is corrupt. `dst` may be null (the bytes are counted, not kept).
int64_t readGzAt(const std::string& name, uint64_t offset, uint8_t* dst, uint64_t size);

template <typename T>
T swapped(T v) {
  uint8_t b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  std::reverse(b, b + sizeof(T));
  std::memcpy(&v, b, sizeof(T));
  return v;
}

}  // namespace seed::detail
