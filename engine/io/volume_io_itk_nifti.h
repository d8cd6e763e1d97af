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
// short .nii.gz into a zero-padded volume. So we read the header ourselves, check pixdim, read
// float32 voxels ourselves and check that the data is all there. NIfTI-2 (540 bytes, 64-bit
// fields) and ANALYZE 7.5 (348 bytes, no magic) are read into the same struct, widened.
enum class NiftiVersion : uint8_t { Analyze, Nifti1, Nifti2 };
struct NiftiHeader {
  NiftiVersion version = NiftiVersion::Nifti1;
  bool swapped = false;
  bool pair = false;  // magic "ni1"/"ni2" or ANALYZE: the voxels are in a separate .img
  int64_t dim[8] = {};
  int16_t datatype = 0, bitpix = 0;
  double pixdim[8] = {};
  double voxOffset = 0, sclSlope = 0, sclInter = 0;
  int32_t qformCode = 0, sformCode = 0;
  double orientation[18] = {};  // quatern_b/c/d, qoffset_x/y/z, srow_x/y/z
  int32_t xyztUnits = 0;        // NIfTI xyzt_units: time units in bits 3..5
  int32_t intentCode = 0;       // 3000..3099: CIFTI-2 (a matrix over brain models, not a volume)
  // ANALYZE 7.5 as SPM writes it (nibabel reads a .hdr without magic as SPM2 Analyze): the
  // 1-based origin voxel (hist.originator), and glmax/glmin with cal_max/cal_min for scaling.
  int16_t spmOrigin[3] = {};
  int32_t glmax = 0, glmin = 0;
  double calMax = 0, calMin = 0;
};

// Empty optional when the file is not a NIfTI-1, NIfTI-2 or ANALYZE header (NIfTI-1 and ANALYZE
// are told apart by the magic; any 348-byte header is one of them, as nifticlib takes it).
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
