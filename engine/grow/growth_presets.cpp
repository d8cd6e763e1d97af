// SPDX-License-Identifier: MIT
#include "engine/grow/growth_presets.h"

#include <algorithm>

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

}  // namespace seed
