// SPDX-License-Identifier: MIT
#include "engine/phantom.h"

#include <cmath>

#include "engine/check.h"

namespace seed {
namespace {

VolumeGeometry analyticGeometry(glm::ivec3 dims, glm::dvec3 spacingMm) {
  SEED_CHECK(dims.x >= 1 && dims.y >= 1 && dims.z >= 1);
  SEED_CHECK(spacingMm.x > 0 && spacingMm.y > 0 && spacingMm.z > 0);
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacingMm;
  return g;
}

// Box centre in mm, the box spanning voxel centres [0, (dims-1) * spacing].
glm::dvec3 boxCenterMm(glm::ivec3 dims, glm::dvec3 spacingMm) {
  return glm::dvec3(dims - 1) * spacingMm * 0.5;
}

}  // namespace

VesselPhantom makeVesselPhantom(const VesselPhantomParams& params) {
  SEED_CHECK_GE(params.size, 16);
  const int n = params.size;
  VolumeGeometry g;
  g.dims = glm::ivec3(n);
  std::vector<uint8_t> bytes(size_t(n) * n * n * 2, 0);
  VesselPhantom p{Volume(g, ScalarType::U16, std::move(bytes), "vessel-phantom"), {}, {}, 0, {}};
  p.mask.assign(size_t(n) * n * n, 0);
  return p;
}

Volume makeSlabVolume(glm::ivec3 dims, glm::dvec3 spacingMm, float halfThicknessMm) {
  const VolumeGeometry g = analyticGeometry(dims, spacingMm);
  const double centerMm = boxCenterMm(dims, spacingMm).x;
  std::vector<float> values(size_t(g.voxelCount()));
  size_t at = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i)
        values[at++] = float(std::abs(i * spacingMm.x - centerMm) - double(halfThicknessMm));
  return Volume::fromFloats(g, values, "slab");
}

Volume makeSphereVolume(glm::ivec3 dims, glm::dvec3 spacingMm, float radiusMm) {
  const VolumeGeometry g = analyticGeometry(dims, spacingMm);
  const glm::dvec3 c = boxCenterMm(dims, spacingMm);
  std::vector<float> values(size_t(g.voxelCount()));
  size_t at = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::dvec3 d = glm::dvec3(i, j, k) * spacingMm - c;
        values[at++] = float(std::sqrt(d.x * d.x + d.y * d.y + d.z * d.z) - double(radiusMm));
      }
  return Volume::fromFloats(g, values, "sphere");
}

}  // namespace seed
