// SPDX-License-Identifier: MIT
#pragma once
// Evaluation of a Volume (data stays in Volume): trilinear value and gradient at continuous
// voxel positions. Gradients are central differences at voxels (one-sided at borders), in value
// units per mm (anisotropic spacing respected), interpolated trilinearly.
#include <memory>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/volume.h"

namespace seed {

class Sampler {
 public:
  // Precomputes a float copy (NaN/Inf -> the finite minimum) and voxel gradients: 16 bytes/voxel.
  explicit Sampler(std::shared_ptr<const Volume> volume, int threads = 0);
  Sampler(Sampler&&) = default;
  Sampler(const Sampler&) = delete;

  const Volume& volume() const { return *volume_; }
  const std::shared_ptr<const Volume>& volumePtr() const { return volume_; }
  glm::vec3 spacingMm() const { return spacing_; }
  // Continuous voxel position, clamped to [0, dims-1]. Thread-safe, noexcept, no allocation.
  float value(glm::vec3 voxel) const noexcept;
  void sample(glm::vec3 voxel, float& value, glm::vec3& gradientMm) const noexcept;
  float voxelValue(int i, int j, int k) const noexcept { return values_[index(i, j, k)]; }
  glm::vec3 voxelGradient(int i, int j, int k) const noexcept { return gradients_[index(i, j, k)]; }
  float maxGradientMagnitude() const { return maxGradient_; }
  float minValue() const { return minValue_; }
  float maxValue() const { return maxValue_; }
  size_t bytes() const { return values_.size() * 16; }

 private:
  int64_t index(int i, int j, int k) const { return (int64_t(k) * dims_.y + j) * dims_.x + i; }
  std::shared_ptr<const Volume> volume_;
  glm::ivec3 dims_;
  glm::vec3 spacing_;
  std::vector<float> values_;
  std::vector<glm::vec3> gradients_;
  float maxGradient_ = 0, minValue_ = 0, maxValue_ = 0;
};

// Shading normal from a gradient: -gradient/|gradient| (points out of dense material); for a
// gradient shorter than 1e-12 of the value range per mm, the direction toward the eye.
glm::vec3 shadingNormal(glm::vec3 gradientMm, glm::vec3 towardEyeMm, float zeroGradient) noexcept;

}  // namespace seed
