// SPDX-License-Identifier: MIT
#include "engine/scene/seedling_mask.h"

#include <algorithm>
#include <vector>

#include "engine/io/file_kinds.h"
#include "engine/io/volume_io.h"

namespace seed {

Volume seedlingLabelVolume(const Scene& scene, SeedlingMaskSummary* summary) {
  const VolumeGeometry& grid = scene.loaded().volume->geometry();
  std::vector<uint8_t> labels(size_t(grid.voxelCount()), 0);
  SeedlingMaskSummary s;
  for (int i = 0; i < scene.seedlingCount(); ++i) {
    const Growth* g = scene.growth(i);
    if (!g) continue;
    const int64_t shown = std::min(scene.session().seedlings[size_t(i)].shownVoxels, g->size());
    if (shown > 0) ++s.labels;
    const uint8_t label = uint8_t(std::min(255, i + 1));
    for (int64_t k = 0; k < shown; ++k) {
      uint8_t& v = labels[g->voxelAt(k).index];
      if (v) continue;
      v = label;
      ++s.labelledVoxels;
    }
  }
  if (summary) *summary = s;
  return Volume(grid, ScalarType::U8, std::move(labels), "seedling-mask");
}

Result<SeedlingMaskSummary> writeSeedlingMask(const Scene& scene, const std::filesystem::path& file) {
  // The label-map formats, and DICOM (a .dcmdir folder) and .den as the CLI has always written.
  const std::string ext = detail::lowerExtension(file);
  if (!isMaskFileName(file) && ext != ".dcmdir" && ext != ".den")
    return Error{file.string(), "", "a seedling mask is written as .nii, .nii.gz, .nrrd, .mha, .den or .dcmdir"};
  SeedlingMaskSummary s;
  const Volume mask = seedlingLabelVolume(scene, &s);
  if (Status st = writeVolume(mask, file); !st) return st.error();
  return s;
}

}  // namespace seed
