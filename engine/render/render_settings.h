// SPDX-License-Identifier: MIT
#pragma once
// Plain settings shared by the reference renderer, the sample cache and the compositor: what is
// sampled, how it is lit, what the maps are, and where sample k of a ray lies.
#include <vector>

#include <glm/glm.hpp>

#include "engine/render/camera.h"
#include "engine/render/matte.h"
#include "engine/render/transfer_function.h"

namespace seed {

// Directional light fixed to the camera. directionView points from the scene toward the light,
// in the view frame (x right, y up, z toward the viewer); (0,0,1) is a headlight.
struct Light {
  glm::vec3 directionView{0.0f, 0.0f, 1.0f};
  glm::vec3 color{1.0f};   // map-dependent: changing it needs no cache rebuild
  float intensity = 1.0f;  // map-dependent
  bool operator==(const Light&) const = default;
};

// Phong coefficients, all applied at composite time through the shading table (no rebuild).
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
  std::vector<Light> lights = std::vector<Light>(1);  // one headlight (not {Light{}}: GCC 12 warns)
  Material material{};
  glm::vec3 background{0.0f};
  bool operator==(const Shading&) const = default;
};

// Mip: the maximum value along the ray, shown as grey over the volume's value range.
// SideBySide: the composite with the MIP to its right (an image twice the view's width); a
// scene-level layout, the compositor and the oracle take Composite or Mip only.
enum class RenderMode { Composite, Mip, SideBySide };
const char* renderModeName(RenderMode mode);  // "composite", "mip", "side-by-side"

// Everything a re-composite may change without rebuilding a cache.
struct MapSettings {
  TransferFunction transfer{};
  std::vector<Seed> seeds{};
  std::vector<SeedlingMatte> seedlings{};  // one per distance channel of the cache
  bool operator==(const MapSettings&) const = default;
};

// Sample k of a ray lies at t = ray.tNear + (k + 0.5) * stepMm, k < sampleCount(ray, stepMm).
float stepMm(const Sampling& sampling, glm::vec3 spacingMm);
int sampleCount(const Ray& ray, float stepMm);

// Phong terms of one light, map-independent: diffuse |n.l| and specular |n.h|^shininess
// (two-sided, so thin structures seen from behind are lit).
void phongTerms(glm::vec3 normal, glm::vec3 toLight, glm::vec3 toEye, float shininess, float& diffuse,
                float& specular) noexcept;

}  // namespace seed
