// SPDX-License-Identifier: MIT
#include "engine/render/render_settings.h"

#include <algorithm>
#include <cmath>

namespace seed {

float stepMm(const Sampling& sampling, glm::vec3 spacingMm) {
  const float unit = std::min({spacingMm.x, spacingMm.y, spacingMm.z});
  return sampling.stepVoxels * unit;
}

int sampleCount(const Ray& ray, float step) {
  if (!ray.hits() || !(step > 0.0f)) return 0;
  const double n = std::ceil(double(ray.tFar - ray.tNear) / step - 1e-6);
  return int(std::clamp(n, 0.0, 2.0e9));
}

void phongTerms(glm::vec3 n, glm::vec3 toLight, glm::vec3 toEye, float shininess, float& diffuse,
                float& specular) noexcept {
  if (glm::dot(n, toEye) < 0.0f) n = -n;  // two-sided: the normal faces the viewer
  const float nl = glm::dot(n, toLight);
  diffuse = std::max(0.0f, nl);
  specular = 0.0f;
  if (nl > 0.0f) {
    const glm::vec3 h = glm::normalize(toLight + toEye);
    specular = std::pow(std::max(0.0f, glm::dot(n, h)), shininess);
  }
}

const char* renderModeName(RenderMode mode) {
  switch (mode) {
    case RenderMode::Composite:
      return "composite";
    case RenderMode::Mip:
      return "mip";
    case RenderMode::SideBySide:
      return "side-by-side";
  }
  return "composite";
}

}  // namespace seed
