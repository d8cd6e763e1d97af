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

// A value range for the material a seed sits in, from the data around it: the 5th to 95th
// percentile of the finite voxels in the (2 radius + 1)^3 block about `voxel` (clipped to the
// volume), widened by a tenth of that spread on each side; at least 1% of the volume's value
// range wide (a constant block). `material` keeps its other fields (softness, source is set to
// ValueRange). Cost: the block, (2 radius + 1)^3 reads. `voxel` must lie inside the volume.
TargetMaterial materialAroundVoxel(const Volume& volume, glm::ivec3 voxel, TargetMaterial material, int radius = 2);

}  // namespace seed
