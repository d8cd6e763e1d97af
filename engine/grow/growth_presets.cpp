// SPDX-License-Identifier: MIT
#include "engine/grow/growth_presets.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/base/check.h"

namespace seed {

const char* growthPresetName(GrowthPreset preset) {
  switch (preset) {
    case GrowthPreset::Vessel:
      return "vessel";
  }
  return "?";
}

Result<GrowthPreset> parseGrowthPreset(const std::string& name) {
  if (name == "vessel") return GrowthPreset::Vessel;
  return Error{"--preset", name, "unknown preset (known: vessel)"};
}

GrowthSettings applyGrowthPreset(GrowthPreset preset, GrowthSettings g) {
  switch (preset) {
    case GrowthPreset::Vessel:
      // Chosen on training phantoms (seeds 1-3, noise 0.04-0.08, 2-3 dropouts) by
      // assets/tune/vessel_preset.json (docs/growth.md): the vessel wall at half maximum between
      // the background and the given material, a hard edge, dropouts of up to 2 voxels bridged;
      // dropout slabs filled across (Growth::dropoutSlabs), other holes where 6 of the 13 lines
      // enclose them; leak control as a safety net.
      g.weights = PriorityWeights{1.0f, 0.0f, 0.0f, 0.0f};
      g.material.source = MaterialSource::ValueRange;
      g.material.halfMaximum = true;
      g.material.softness = 0.0f;
      g.eligibility = 0.5f;
      g.useValueRange = false;
      g.priorityFloor = 0.0f;
      g.gapVoxels = 2;
      g.gapFillLines = 6;
      g.leakAfterVoxels = 2000;
      g.leakWindow = 256;
      g.leakCollapse = 0.5f;
      g.leakPatience = 1000;
      break;
  }
  return g;
}

TargetMaterial materialAroundVoxel(const Volume& volume, glm::ivec3 voxel, TargetMaterial material, int radius) {
  const glm::ivec3 d = volume.dims();
  SEED_CHECK(voxel.x >= 0 && voxel.y >= 0 && voxel.z >= 0 && voxel.x < d.x && voxel.y < d.y && voxel.z < d.z);
  radius = std::clamp(radius, 0, 16);
  std::vector<double> values;
  for (int k = std::max(0, voxel.z - radius); k <= std::min(d.z - 1, voxel.z + radius); ++k)
    for (int j = std::max(0, voxel.y - radius); j <= std::min(d.y - 1, voxel.y + radius); ++j)
      for (int i = std::max(0, voxel.x - radius); i <= std::min(d.x - 1, voxel.x + radius); ++i)
        if (const double v = volume.at(i, j, k); std::isfinite(v)) values.push_back(v);
  material.source = MaterialSource::ValueRange;
  if (values.empty()) return material;  // a block of NaN: nothing to learn from, kept as it was
  std::sort(values.begin(), values.end());
  const auto at = [&](double f) { return values[size_t(std::lround(f * double(values.size() - 1)))]; };
  double lo = at(0.05), hi = at(0.95);
  const double spread = hi - lo;
  lo -= 0.1 * spread;
  hi += 0.1 * spread;
  const double minWidth = 0.01 * std::max(1e-6, volume.maxValue() - volume.minValue());
  if (hi - lo < minWidth) {
    const double mid = 0.5 * (lo + hi);
    lo = mid - 0.5 * minWidth;
    hi = mid + 0.5 * minWidth;
  }
  material.lo = float(lo);
  material.hi = float(hi);
  return material;
}

}  // namespace seed
