// SPDX-License-Identifier: MIT
#pragma once
// Masks and label maps coming in (ground truth, Slicer or ITK-SNAP segmentation exports, NIfTI or
// NRRD), matched to a volume's grid in world space (RAS): the same grid is used as it is,
// another grid is resampled nearest-neighbour (each volume voxel takes the mask voxel its RAS
// centre falls in), and a mask that does not overlap the volume is an Error naming its file.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/io/volume.h"

namespace seed {

// Which voxels of a mask or label map count: one label (value == label), or any value > 0.5.
struct MaskSelect {
  std::optional<int> label;
  bool operator==(const MaskSelect&) const = default;
};

// 0/1 per voxel of `grid` (x fastest). `name` labels errors (the file). Errors: no voxel of
// `grid` lies inside the mask's grid; the selection is empty in the mask (a label that is not
// there names the labels present); every selected voxel falls outside `grid`.
Result<std::vector<uint8_t>> maskInGrid(const Volume& mask, const VolumeGeometry& grid, const MaskSelect& select,
                                        const std::string& name);
// readVolume, then maskInGrid.
Result<std::vector<uint8_t>> readMaskInGrid(const std::filesystem::path& file, const VolumeGeometry& grid,
                                            const MaskSelect& select = {});

}  // namespace seed
