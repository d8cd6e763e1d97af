// SPDX-License-Identifier: MIT
#pragma once
// Plain settings shared by the reference renderer, the sample cache and the compositor.
#include <vector>

#include <glm/glm.hpp>

namespace seed {

// Directional light fixed to the camera. directionView points from the scene toward the light,
// in the view frame (x right, y up, z toward the viewer); (0,0,1) is a headlight.
struct Light {
  glm::vec3 directionView{0.0f, 0.0f, 1.0f};
  glm::vec3 color{1.0f};   // map-dependent: changing it needs no cache rebuild
  float intensity = 1.0f;  // map-dependent
  bool operator==(const Light&) const = default;
};

// Phong coefficients. ambient/diffuse/specular are applied at composite time (no rebuild);
// shininess is baked into the cached specular term (rebuild).
struct Material {
  float ambient = 0.25f;
  float diffuse = 0.65f;
  float specular = 0.35f;
  float shininess = 24.0f;
  bool operator==(const Material&) const = default;
};

// Values in [lo, hi] are ruled transparent a priori: never stored in the cache, and rendered
// with zero opacity by every renderer whatever the transfer function says.
struct TransparentRange {
  bool enabled = false;
  float lo = 0, hi = 0;
  bool operator==(const TransparentRange&) const = default;
  bool contains(float v) const { return enabled && v >= lo && v <= hi; }
};

struct Sampling {
  float stepVoxels = 1.0f;         // step along each ray, in units of the smallest spacing; > 0
  float earlyTermination = 0.99f;  // stop compositing at this accumulated opacity; 1 = never
  TransparentRange transparent;
  bool operator==(const Sampling&) const = default;
};

struct Shading {
  std::vector<Light> lights{Light{}};
  Material material;
  glm::vec3 background{0.0f};
  bool operator==(const Shading&) const = default;
};

}  // namespace seed
