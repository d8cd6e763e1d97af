// SPDX-License-Identifier: MIT
#pragma once
// Seedling priority editor (paper section 4): classification / gradient / position (/ vesselness)
// weights, the target material range, the eligibility threshold and growth limits.
#include "engine/grow/growth.h"

namespace seed::ui {

// Values of the material range are in [valueLo, valueHi]. The vesselness weight is shown only
// if `hasVesselness`. True if `settings` changed.
bool editGrowthSettings(const char* id, GrowthSettings& settings, float valueLo, float valueHi, bool hasVesselness);

}  // namespace seed::ui
