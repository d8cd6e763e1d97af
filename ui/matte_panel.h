// SPDX-License-Identifier: MIT
#pragma once
// Matte editors (paper sections 2.1 and 4): mn, mx, r for seed spheres and seedling mattes,
// cut-away. Seeds and seedling mattes apply together (the render mode is chosen apart, in the
// live view). r is limited to what the cache holds without a rebuild.
#include <vector>

#include "engine/render/matte.h"

namespace seed::ui {

// One seed's matte: mn, mx in [0,1], r in [0, maxRadiusMm], enabled, cut-away side.
bool editSeed(const char* id, Seed& seed, float maxRadiusMm);
// A seedling's matte; r in [0, maxDistanceMm] (the cache's distance range), tint and strength.
bool editSeedlingMatte(const char* id, SeedlingMatte& matte, float maxDistanceMm);
// The Matte panel: the seed list (select / delete), the selected seed, then the matte of seedling
// `seedlingIndex` (`seedling` null: none selected).
bool editMattes(std::vector<Seed>& seeds, int& selectedSeed, float maxSeedRadiusMm, SeedlingMatte* seedling,
                int seedlingIndex, float maxDistanceMm);

}  // namespace seed::ui
