// SPDX-License-Identifier: MIT
#pragma once
// Matte editors (paper sections 2.1 and 4): mn, mx, r for seed spheres and seedling mattes,
// cut-away. Seeds and seedling mattes apply together (the render mode is chosen apart, in the
// live view). A seedling r beyond the cache's distance range widens the range (the scene
// re-encodes the distance channels, no re-cast); the range itself is edited here too.
#include <vector>

#include "engine/io/volume.h"
#include "engine/render/matte.h"

namespace seed::ui {

// What the cut-plane editor shows its normal in: the volume's world frame (RAS; null: the volume
// frame's axes are shown) and the rendering's toward-eye axis (volume frame), which a plane
// facing the viewer uses and a newly fixed plane starts from.
struct CutPlaneFrame {
  const VolumeGeometry* geometry = nullptr;
  glm::vec3 towardEyeMm{0.0f, 0.0f, 1.0f};
};

// One seed's matte: mn, mx in [0,1], r in [0, maxRadiusMm], enabled, cut-away side, and the cut
// plane: facing the viewer, or fixed with a normal (typed in RAS, or axial / coronal / sagittal /
// the current view; the picker's handle tilts it).
bool editSeed(const char* id, Seed& seed, float maxRadiusMm, const CutPlaneFrame& frame = {});
// A seedling's matte; r in [0, maxRadiusMm] (never cut to the cache's range), tint and strength.
bool editSeedlingMatte(const char* id, SeedlingMatte& matte, float maxRadiusMm);
// The Matte panel: the seed list (select / delete), the selected seed, then the matte of seedling
// `seedlingIndex` (`seedling` null: none selected) and the session's distance range
// (seedlingCache.maxDistanceMm, [1, 1000] mm); cacheRangeMm is the range the cache holds now
// (shown when a radius has widened it; 0: unknown).
bool editMattes(std::vector<Seed>& seeds, int& selectedSeed, float maxSeedRadiusMm, SeedlingMatte* seedling,
                int seedlingIndex, float& distanceRangeMm, float cacheRangeMm, const CutPlaneFrame& frame = {});

}  // namespace seed::ui
