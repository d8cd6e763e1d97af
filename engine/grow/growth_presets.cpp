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
      // assets/tune/vessel_preset.json: classification 0.4 + vesselness 0.6, material [700, 2000]
      // soft 150 (0.115 of the range), eligibility 0.08 (docs/growth.md).
      g.weights = PriorityWeights{0.4f, 0.0f, 0.0f, 0.6f};
      g.material.source = MaterialSource::ValueRange;
      g.material.softness = 0.115f * std::max(0.0f, g.material.hi - g.material.lo);
      g.eligibility = 0.08f;
      g.useValueRange = false;
      g.priorityFloor = 0.0f;
      g.leakAfterVoxels = 2000;
      g.leakWindow = 256;
      g.leakCollapse = 0.5f;
      g.leakPatience = 1000;
      break;
  }
  return g;
}

}  // namespace seed
