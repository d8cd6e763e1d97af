// SPDX-License-Identifier: MIT
#pragma once
// Named growth presets: weights, eligibility and leak control chosen on training phantoms
// (docs/growth.md says how); the seed, the material range and the budget stay the caller's.
#include <string>

#include "engine/base/result.h"
#include "engine/grow/growth.h"

namespace seed {

enum class GrowthPreset : uint8_t {
  Vessel,  // bright tubes across signal dropouts: classification + vesselness, leak control on
};
const char* growthPresetName(GrowthPreset preset);
// "vessel"; else an Error naming the known presets.
Result<GrowthPreset> parseGrowthPreset(const std::string& name);
// `base` with the preset's weights, material softness, eligibility and leak control; its seed,
// material range (lo, hi) and maxVoxels are kept.
GrowthSettings applyGrowthPreset(GrowthPreset preset, GrowthSettings base);

}  // namespace seed
