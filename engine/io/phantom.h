// SPDX-License-Identifier: MIT
#pragma once
// Procedural volumes needing no file, deterministic for a given seed: an MR-angiography-like
// vessel tree with its ground-truth mask, and analytic scenes whose rendering has a closed form.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/volume.h"

namespace seed {

struct VesselPhantomParams {
  int size = 128;            // cubic grid edge, voxels (>= 16)
  uint64_t seed = 1;         // RNG seed; same seed -> same bytes on every platform
  float noiseSigma = 0.04f;  // Rician noise sigma as a fraction of vessel signal
  int dropouts = 2;          // in-plane signal dropouts (each 2 slices thick)
  int branchLevels = 4;      // depth of the branching tree
  bool operator==(const VesselPhantomParams&) const = default;
};

struct VesselPhantom {
  Volume volume;              // uint16, vessel signal ~1000, background ~ noise floor
  std::vector<uint8_t> mask;  // 1 inside a vessel or the aneurysm, same grid as volume
  glm::vec3 aneurysmCenterVoxel{0.0f};
  float aneurysmRadiusVoxels = 0;
  glm::vec3 rootVoxel{0.0f};  // a voxel well inside the root vessel: a good default seed
};
VesselPhantom makeVesselPhantom(const VesselPhantomParams& params = {});

// Analytic scenes. Values are signed distances in mm (negative inside), so trilinear
// interpolation reproduces the surface almost exactly and a step transfer function at 0 turns
// them into a homogeneous medium with a sharp boundary.
// A slab |x - c| < halfThicknessMm across the whole volume, normal along i.
Volume makeSlabVolume(glm::ivec3 dims, glm::dvec3 spacingMm, float halfThicknessMm);
// A sphere of radius radiusMm at the box centre.
Volume makeSphereVolume(glm::ivec3 dims, glm::dvec3 spacingMm, float radiusMm);

}  // namespace seed
