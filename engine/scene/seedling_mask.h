// SPDX-License-Identifier: MIT
#pragma once
// The seedlings of a scene as a label map for other tools (nibabel, Slicer, ITK-SNAP): the
// volume's own grid and RAS affine, so the map lies on the volume it was grown in.
#include <cstdint>
#include <filesystem>

#include "engine/base/result.h"
#include "engine/io/volume.h"
#include "engine/scene/scene.h"

namespace seed {

struct SeedlingMaskSummary {
  int64_t labelledVoxels = 0;  // voxels with a label > 0
  int labels = 0;              // seedlings with at least one shown voxel
};

// uint8 per voxel of the scene's volume grid (dims, spacing, origin, direction as read): 0 where
// no seedling shows, n where the n-th seedling (1-based, session order) shows a voxel; where
// seedlings overlap the lowest n wins; n is capped at 255. Shown voxels: each seedling's
// timeline up to its shownVoxels (what the image shows). O(voxels); call on the scene's thread.
Volume seedlingLabelVolume(const Scene& scene, SeedlingMaskSummary* summary = nullptr);
// seedlingLabelVolume written by writeVolume (atomic; .nii, .nii.gz, .nrrd, .mha, and .den or a
// .dcmdir DICOM folder as `grow --mask` writes them). A name of another kind is an Error before
// any work.
Result<SeedlingMaskSummary> writeSeedlingMask(const Scene& scene, const std::filesystem::path& file);

}  // namespace seed
