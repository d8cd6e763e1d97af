// SPDX-License-Identifier: MIT
#pragma once
// Matte editors (paper sections 2.1 and 4): mn, mx, r for seed spheres and seedling mattes,
// cut-away. Seeds and seedling mattes apply together (the render mode is chosen apart, in the
// live view). A seedling r beyond the cache's distance range widens the range (the scene
// re-encodes the distance channels, no re-cast); the range itself is edited here too.
#include <vector>

#include "engine/render/matte.h"

namespace seed::ui {

// One seed's matte: mn, mx in [0,1], r in [0, maxRadiusMm], enabled, cut-away side.
bool editSeed(const char* id, Seed& seed, float maxRadiusMm);
// A seedling's matte; r in [0, maxRadiusMm] (never cut to the cache's range), tint and strength.
bool editSeedlingMatte(const char* id, SeedlingMatte& matte, float maxRadiusMm);
// The Matte panel: the seed list (select / delete), the selected seed, then the matte of seedling
// `seedlingIndex` (`seedling` null: none selected) and the session's distance range
// (seedlingCache.maxDistanceMm, [1, 1000] mm); cacheRangeMm is the range the cache holds now
// (shown when a radius has widened it; 0: unknown).
bool editMattes(std::vector<Seed>& seeds, int& selectedSeed, float maxSeedRadiusMm, SeedlingMatte* seedling,
                int seedlingIndex, float& distanceRangeMm, float cacheRangeMm);

}  // namespace seed::ui
