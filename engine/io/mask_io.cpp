// SPDX-License-Identifier: MIT
#include "engine/io/mask_io.h"

#include <cmath>
#include <set>

#include "engine/io/volume_io.h"
#include "engine/io/world_frame.h"

namespace seed {
namespace {

bool selected(double v, const MaskSelect& s) { return s.label ? v == double(*s.label) : v > 0.5; }

std::string labelsPresent(const Volume& mask) {
  std::set<double> values;
  for (int64_t i = 0; i < mask.geometry().voxelCount() && values.size() <= 20; ++i) values.insert(mask.at(i));
  std::string s;
  int n = 0;
  for (double v : values) {
    if (v == 0) continue;
    if (++n > 12) return s + ", ...";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%s%g", s.empty() ? "" : ", ", v);
    s += buf;
  }
  return s.empty() ? "none (all 0)" : s;
}

}  // namespace

Result<std::vector<uint8_t>> maskInGrid(const Volume& mask, const VolumeGeometry& grid, const MaskSelect& select,
                                        const std::string& name) {
  const VolumeGeometry& mg = mask.geometry();
  int64_t inMask = 0;
  for (int64_t i = 0; i < mg.voxelCount(); ++i) inMask += selected(mask.at(i), select);
  if (inMask == 0)
    return Error{name, select.label ? "--label" : "",
                 select.label ? "holds no voxel with label " + std::to_string(*select.label) +
                                    " (labels present: " + labelsPresent(mask) + ")"
                              : "the mask is empty (no voxel > 0.5)"};
  std::vector<uint8_t> out(size_t(grid.voxelCount()), 0);
  if (sameGrid(mg, grid)) {
    for (size_t i = 0; i < out.size(); ++i) out[i] = selected(mask.at(int64_t(i)), select);
    return out;
  }
  // Nearest neighbour: mask voxel index of each grid voxel's centre, stepped incrementally.
  const glm::dmat4 maskFromGrid = glm::inverse(rasFromVoxelAffine(mg)) * rasFromVoxelAffine(grid);
  const glm::dvec3 di(maskFromGrid[0]), dj(maskFromGrid[1]), dk(maskFromGrid[2]), o(maskFromGrid[3]);
  int64_t inside = 0, kept = 0;
  size_t n = 0;
  for (int k = 0; k < grid.dims.z; ++k)
    for (int j = 0; j < grid.dims.y; ++j) {
      glm::dvec3 p = o + double(j) * dj + double(k) * dk;
      for (int i = 0; i < grid.dims.x; ++i, ++n, p += di) {
        const glm::dvec3 r = glm::floor(p + 0.5);
        if (r.x < 0 || r.y < 0 || r.z < 0 || r.x >= mg.dims.x || r.y >= mg.dims.y || r.z >= mg.dims.z) continue;
        ++inside;
        if (selected(mask.at(int(r.x), int(r.y), int(r.z)), select)) out[n] = 1, ++kept;
      }
    }
  if (inside == 0) {
    const glm::dvec3 a = rasFromVoxel(mg, glm::dvec3(0.0)), b = rasFromVoxel(mg, glm::dvec3(mg.dims - 1));
    const glm::dvec3 c = rasFromVoxel(grid, glm::dvec3(0.0)), d = rasFromVoxel(grid, glm::dvec3(grid.dims - 1));
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "does not overlap the volume in world space: mask voxels span RAS (%.1f, %.1f, %.1f) to (%.1f, "
                  "%.1f, %.1f) mm, the volume's (%.1f, %.1f, %.1f) to (%.1f, %.1f, %.1f) mm",
                  a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z, d.x, d.y, d.z);
    return Error{name, "", buf};
  }
  if (kept == 0)
    return Error{name, "",
                 "overlaps the volume, but none of its " + std::to_string(inMask) +
                     " selected voxels falls inside the volume's grid"};
  return out;
}

Result<std::vector<uint8_t>> readMaskInGrid(const std::filesystem::path& file, const VolumeGeometry& grid,
                                            const MaskSelect& select) {
  Result<Volume> m = readVolume(file);
  if (!m) return m.error();
  return maskInGrid(*m, grid, select, file.string());
}

}  // namespace seed
