// SPDX-License-Identifier: MIT
#pragma once
// Small deterministic volumes and settings shared by the rendering tests.
#include <cmath>
#include <memory>
#include <vector>

#include "engine/io/volume.h"
#include "engine/render/camera.h"
#include "engine/render/render_settings.h"
#include "engine/render/transfer_function.h"

namespace seed::testing {

// A float volume from values (x fastest).
inline std::shared_ptr<const Volume> floatVolume(glm::ivec3 dims, const std::vector<float>& v,
                                                 glm::dvec3 spacing = glm::dvec3(1.0)) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  return std::make_shared<const Volume>(Volume::fromFloats(g, v, "test"));
}

// Smooth blobs (three Gaussians) plus a faint ripple: values in about [0, 1000].
inline std::shared_ptr<const Volume> blobVolume(glm::ivec3 dims = {40, 36, 32}, glm::dvec3 spacing = {1, 1, 1}) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  std::vector<float> v(g.voxelCount());
  const glm::vec3 c1 = glm::vec3(dims) * glm::vec3(0.35f, 0.4f, 0.5f);
  const glm::vec3 c2 = glm::vec3(dims) * glm::vec3(0.65f, 0.6f, 0.45f);
  const glm::vec3 c3 = glm::vec3(dims) * glm::vec3(0.5f, 0.3f, 0.7f);
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::vec3 p(i, j, k);
        auto gauss = [&](glm::vec3 c, float s) {
          const glm::vec3 d = p - c;
          return std::exp(-glm::dot(d, d) / (2 * s * s));
        };
        v[(int64_t(k) * dims.y + j) * dims.x + i] = 900 * gauss(c1, 5) + 700 * gauss(c2, 4) + 500 * gauss(c3, 3) +
                                                    40 * (1 + std::sin(0.7f * i) * std::cos(0.5f * j));
      }
  return std::make_shared<const Volume>(Volume::fromFloats(g, v, "blobs"));
}

// An opaque-ish and a translucent TF over [0, 1000].
inline TransferFunction blobTf(bool translucent) {
  TransferFunction tf;
  const float s = translucent ? 0.08f : 1.0f;
  tf.opacity = {{0, 0}, {150, 0}, {400, 0.5f * s}, {1000, 0.95f * s}};
  tf.color = {{150, {0.9f, 0.3f, 0.2f}}, {500, {1.0f, 0.8f, 0.4f}}, {1000, {1, 1, 1}}};
  return tf;
}

inline CameraPose smallPose(int w = 48, int h = 40) {
  CameraPose p;
  p.width = w;
  p.height = h;
  p.azimuthDeg = 30;
  p.elevationDeg = 20;
  return p;
}

inline Shading twoLights() {
  Shading s;
  s.lights = {Light{{0, 0, 1}, {1, 1, 1}, 0.8f}, Light{{0.6f, 0.5f, 0.6f}, {1.0f, 0.9f, 0.7f}, 0.5f}};
  return s;
}

}  // namespace seed::testing
