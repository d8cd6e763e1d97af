// SPDX-License-Identifier: MIT
#pragma once
// Seedling priority (paper section 4): a weighted mix of per-voxel "degree of interest" terms,
// each in [0, 1]: classification (membership of a material), gradient magnitude, closeness to the
// seed, and (beyond the paper) multiscale Hessian vesselness for bright tubes.
#include <cmath>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/progress.h"
#include "engine/render/sampler.h"
#include "engine/render/transfer_function.h"

namespace seed {

// Non-negative weights; the priority is sum(w * term) / sum(w), so it stays in [0, 1] whatever
// the weights, and an eligibility threshold keeps its meaning when weights change.
struct PriorityWeights {
  float classification = 1, gradient = 0, position = 0, vesselness = 0;
  bool operator==(const PriorityWeights&) const = default;
  float sum() const { return classification + gradient + position + vesselness; }
};

enum class MaterialSource : uint8_t { ValueRange, OpacityMap };

// The user's material. ValueRange: membership 1 in [lo, hi], falling linearly to 0 at
// lo - softness and hi + softness (softness 0: a hard step). OpacityMap: evalOpacity(opacityMap, v).
struct TargetMaterial {
  MaterialSource source = MaterialSource::ValueRange;
  float lo = 0, hi = 0, softness = 0;  // data value units
  TransferFunction opacityMap;
  // ValueRange only: lo is replaced, for growth, by the level halfway between the background
  // (the volume's median) and the material (the median of the voxels in [lo, hi]): the wall of a
  // bright vessel at full width, half maximum, whatever lo the user gave (halfMaximumLevel).
  bool halfMaximum = false;
  bool operator==(const TargetMaterial&) const = default;
};

// In [0, 1]; 0 for NaN.
inline float materialMembership(const TargetMaterial& m, float value) {
  if (m.source == MaterialSource::OpacityMap) return std::isnan(value) ? 0.0f : evalOpacity(m.opacityMap, value);
  if (value >= m.lo && value <= m.hi) return 1.0f;
  if (!(m.softness > 0)) return 0.0f;
  const float outside = value < m.lo ? m.lo - value : value - m.hi;  // NaN compares false: 0
  return outside < m.softness ? 1.0f - outside / m.softness : 0.0f;
}

// The level halfMaximum uses: (median of all finite voxels + median of those in [m.lo, m.hi]) / 2,
// from a 4096-bin histogram over the sampler's value range (about (max - min) / 4096 off);
// m.lo if no voxel lies in [lo, hi]. O(voxels), no copy of the volume.
float halfMaximumLevel(const Sampler& sampler, const TargetMaterial& m);

// A per-voxel float volume on the sampler's grid (x fastest), values in [0, 1].
struct PriorityField {
  glm::ivec3 dims{0};
  std::vector<float> values;
  size_t bytes() const { return values.size() * sizeof(float); }
};

// Frangi-style bright-tube vesselness, max over scales, divided by its maximum over the volume
// (so 1 = the most tubular voxel; all 0 for a volume without tubes). Sigmas are in units of the
// smallest spacing (anisotropy respected), Hessians scale-normalized by sigma^2; c is
// cFraction * (max - min value). Cost: 15 separable 1-D passes of 2*ceil(3 sigma)+1 taps per voxel
// and scale, in slices under parallelFor (bit-identical for any thread count); memory: the output
// plus a float copy of the volume plus 9 slices per thread.
struct VesselnessParams {
  std::vector<float> sigmasVoxels{1.0f, 2.0f, 3.0f};
  float alpha = 0.5f;      // plate vs line (Ra)
  float beta = 0.5f;       // blob vs line (Rb)
  float cFraction = 0.1f;  // structureness scale
  int threads = 0;
  bool operator==(const VesselnessParams&) const = default;
};
PriorityField computeVesselness(const Sampler& sampler, const VesselnessParams& params = {},
                                Progress* progress = nullptr);

// The combined priority of one voxel, for fixed settings. Borrows sampler and vesselness (which
// must outlive it). Thread-safe, noexcept, no allocation; a pure function of the voxel.
class PriorityFunction {
 public:
  // vesselness may be null only if weights.vesselness == 0 (SEED_CHECKed); weights sum > 0.
  PriorityFunction(const Sampler& sampler, const PriorityField* vesselness, const PriorityWeights& weights,
                   const TargetMaterial& material, glm::ivec3 seedVoxel, float positionFalloffMm);
  // value is sampler.voxelValue(voxel); index the voxel's linear index.
  float operator()(int64_t index, glm::ivec3 voxel, float value) const noexcept {
    float p = 0;
    if (wClass_ > 0) p += wClass_ * classification(value);
    if (wGrad_ > 0) p += wGrad_ * gradient(voxel);
    if (wPos_ > 0) p += wPos_ * position(voxel);
    if (wVessel_ > 0) p += wVessel_ * vessel_->values[size_t(index)];
    return p;
  }
  // The individual terms, each in [0, 1].
  float classification(float value) const noexcept { return materialMembership(material_, value); }
  float gradient(glm::ivec3 voxel) const noexcept {
    return invMaxGradient_ * glm::length(sampler_->voxelGradient(voxel.x, voxel.y, voxel.z));
  }
  float position(glm::ivec3 voxel) const noexcept {
    const float d = glm::length(glm::vec3(voxel - seed_) * spacing_);
    return std::max(0.0f, 1.0f - d * invFalloff_);
  }

 private:
  const Sampler* sampler_;
  const PriorityField* vessel_;
  TargetMaterial material_;
  glm::ivec3 seed_;
  glm::vec3 spacing_;
  float invFalloff_, invMaxGradient_;
  float wClass_, wGrad_, wPos_, wVessel_;  // normalized to sum 1
};

}  // namespace seed
