// SPDX-License-Identifier: MIT
#pragma once
// Seed mattes (paper section 2.1 and 4): a seed highlights a sphere,
//   alpha(p) = mn + (mx - mn) * beta(d, r),  beta = cos^2(pi/2 * d/r) for d < r, else 0,
// multiplying each sample's transfer-function opacity. Computed from sample positions, never stored.
#include <optional>
#include <vector>

#include <glm/glm.hpp>

namespace seed {

enum class CutSide { None, KeepBehind, KeepFront };

struct Seed {
  glm::vec3 positionVoxel{0.0f};  // continuous voxel index (i, j, k), 0-based
  float mn = 0.1f;                // matte far from the seed, [0, 1]; mn > mx is allowed
  float mx = 1.0f;                // matte at the seed, [0, 1]
  float radiusMm = 20.0f;         // r >= 0; r == 0 gives mn everywhere
  bool enabled = true;
  // Cut-away: a plane through the seed. KeepBehind removes the side cutNormalMm points to,
  // KeepFront the other side. With cutNormalMm zero the plane faces the viewer (its normal is
  // the view's toward-eye axis): KeepBehind removes what lies between the plane and the eye.
  CutSide cut = CutSide::None;
  // A fixed plane's normal in the volume frame (voxel axes i, j, k in mm; any length > 0, or 0
  // for the plane facing the viewer). Fixed planes stay put in patient space when the camera turns.
  glm::vec3 cutNormalMm{0.0f};
  // A session's "cutNormalRas" (a RAS direction) until the volume is known: resolveRasPositions
  // turns it into cutNormalMm and clears it. Never read when rendering.
  std::optional<glm::vec3> cutNormalRas{};
  // A session's "positionRas" (RAS mm) until the volume is known: resolveRasPositions
  // (engine/scene/session.h) turns it into positionVoxel and clears it. Never read when rendering.
  std::optional<glm::vec3> positionRas{};
  bool operator==(const Seed&) const = default;
};

// The matte of a grown seedling (paper section 4): the same formula, with d the distance from a
// sample to the seedling's nearest voxel, read from the cache's distance channel. `tint` is
// blended into the sample colour by tintStrength * beta so several seedlings stay apart.
struct SeedlingMatte {
  float mn = 0.05f;
  float mx = 1.0f;
  float radiusMm = 4.0f;  // > 0; the cache's distance range follows it (distanceRangeMm, scene.h)
  glm::vec3 tint{1.0f, 0.85f, 0.3f};
  float tintStrength = 0.0f;  // [0, 1]
  bool enabled = true;
  // beta is 1 up to coreMm from the nearest voxel and falls off over radiusMm beyond it: a
  // core of half a voxel diagonal covers every point inside the set (a hard mask cut-away).
  float coreMm = 0.0f;  // >= 0
  bool operator==(const SeedlingMatte&) const = default;
};

// beta(d, r); 0 for r <= 0 or d >= r.
float matteBeta(float distanceMm, float radiusMm);

// Combined matte of all enabled seeds at a volume-frame point: max over seeds of
// mn + (mx - mn) * beta (and over `otherMatte`, e.g. seedling mattes, when >= 0), 0 where any
// enabled cut-away removes the point; 1 with no seeds and no other matte.
// towardEyeMm is the unit view-frame z axis (for cut-aways facing the viewer).
// distanceQuantumMm > 0 rounds each seed distance to that quantum first (accuracy studies of
// the cache's quantized distance channel).
float evalMatte(const std::vector<Seed>& seeds, glm::vec3 spacingMm, glm::vec3 pointMm, glm::vec3 towardEyeMm,
                float otherMatte = -1.0f, float distanceQuantumMm = 0.0f);
bool anySeedActive(const std::vector<Seed>& seeds);
// The unit normal of a seed's cut plane in the volume frame: cutNormalMm normalised, or
// towardEyeMm when it is zero (or not finite).
glm::vec3 cutPlaneNormal(const Seed& seed, glm::vec3 towardEyeMm);

}  // namespace seed
