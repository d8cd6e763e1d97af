// SPDX-License-Identifier: MIT
#pragma once
// Seedling priority editor (paper section 4): classification / gradient / position (/ vesselness)
// weights, the target material range, the eligibility threshold and growth limits.
#include "engine/grow/growth.h"

namespace seed::ui {

// Values of the material range are in [valueLo, valueHi]. The vesselness weight is shown only
// if `hasVesselness`. True if `settings` changed.
// With `volume`, a "from seed" button sets the material's value range from the voxels around
// the seed (materialAroundVoxel, engine/grow/growth_presets.h).
bool editGrowthSettings(const char* id, GrowthSettings& settings, float valueLo, float valueHi, bool hasVesselness,
                        const Volume* volume = nullptr);

}  // namespace seed::ui
