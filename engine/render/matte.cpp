// SPDX-License-Identifier: MIT
#include "engine/render/matte.h"

#include <algorithm>
#include <cmath>

namespace seed {

float matteBeta(float d, float r) {
  if (!(r > 0.0f) || !(d < r)) return 0.0f;  // r -> 0 (and NaN) gives mn everywhere
  const float c = std::cos(1.57079632679489662f * std::max(0.0f, d) / r);
  return c * c;
}

bool anySeedActive(const std::vector<Seed>& seeds) {
  return std::any_of(seeds.begin(), seeds.end(), [](const Seed& s) { return s.enabled; });
}

glm::vec3 cutPlaneNormal(const Seed& s, glm::vec3 towardEye) {
  const float len = glm::length(s.cutNormalMm);
  if (!(len > 1e-20f) || !std::isfinite(len)) return towardEye;
  return s.cutNormalMm / len;
}

float evalMatte(const std::vector<Seed>& seeds, glm::vec3 spacingMm, glm::vec3 p, glm::vec3 towardEye, float otherMatte,
                float quantum) {
  float best = otherMatte;
  for (const Seed& s : seeds) {
    if (!s.enabled) continue;
    const glm::vec3 rel = p - s.positionVoxel * spacingMm;
    if (s.cut != CutSide::None) {
      const float side = glm::dot(rel, cutPlaneNormal(s, towardEye));  // > 0: the side the normal points to
      if ((s.cut == CutSide::KeepBehind && side > 0.0f) || (s.cut == CutSide::KeepFront && side < 0.0f)) return 0.0f;
    }
    float d = glm::length(rel);
    if (quantum > 0.0f) d = std::round(d / quantum) * quantum;
    const float m = s.mn + (s.mx - s.mn) * matteBeta(d, s.radiusMm);
    best = std::max(best, m);
  }
  return best < 0.0f ? 1.0f : std::clamp(best, 0.0f, 1.0f);
}

}  // namespace seed
