// SPDX-License-Identifier: MIT
#pragma once
// NIfTI-2 (single .nii/.nii.gz or .hdr/.img pair) and NIfTI-1 or ANALYZE 7.5 .hdr/.img pairs,
// read by our own code: ITK 5.2's NIfTI reader refuses NIfTI-2 and takes pairs' fields on trust.
// Same pre-checks as the NIfTI-1 path (dims, pixdim, vox_offset, orientation, data all present);
// internal to engine/io (readVolume dispatches here).
#include <filesystem>

#include "engine/base/result.h"
#include "engine/io/volume_io.h"

namespace seed::detail {

// True for a .hdr or .img, or a .nii/.nii.gz whose header is NIfTI-2 (540 bytes).
bool isOwnNiftiFile(const std::filesystem::path& file);
// One frame (options.frame) or the time MIP of the file; scl_slope/scl_inter applied (float32
// then). ANALYZE: nibabel's SPM2 reading (scale from funused1/2 or glmax/cal_max, x flipped,
// origin from hist.originator else the centre); its `orient` byte is ignored, as nibabel does.
Result<Volume> readOwnNifti(const std::filesystem::path& file, const ReadOptions& options);

}  // namespace seed::detail
