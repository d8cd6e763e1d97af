// SPDX-License-Identifier: MIT
#pragma once
// The cache build's classification pass, SIMD across the samples of one ray (Google Highway, the
// best target the CPU offers chosen at run time): each sample's position, cell and trilinear
// value. Operation for operation the scalar sampler's arithmetic (SamplerKernel::cell and value,
// no fused multiply-add), so every value is bit-identical to it on every target; the build
// classifies by these values and pays the gradient only for the samples it keeps.
#include <cstdint>

#include <glm/vec3.hpp>

#include "engine/io/volume.h"

namespace seed {

struct RaySamples {
  const uint8_t* data = nullptr;  // the volume's voxels, x fastest
  int32_t bytes = 0;              // how many (>= 4); no read leaves them
  ScalarType type = ScalarType::U8;
  glm::ivec3 dims{1};
  glm::vec3 originMm{0.0f}, dirMm{0.0f}, invSpacing{1.0f};
  float tNear = 0.0f, stepMm = 1.0f;
  // For rayGradientsSimd, as SamplerKernel holds them: 1 / (2 spacing) per axis where that
  // multiply is exact (all three), else the divisors 2 spacing.
  bool multiply = false;
  glm::vec3 inv2{0.0f}, den2{1.0f};
};

// Output buffers hold at least n + kRayValuesPad floats.
constexpr int kRayValuesPad = 64;

// values[k] = the trilinear value at sample k, voxel position
// (originMm + dirMm * (tNear + (k + 0.5) stepMm)) * invSpacing clamped to the grid, for k < n.
void rayValuesSimd(const RaySamples& ray, int n, float* values);

// The gradient (SamplerKernel::gradient: the trilinear blend of the eight corners' central
// differences) at samples ks[i] of the ray, i < m, for interior cells; interior[i] = 0 marks a
// border cell, whose gradient the caller computes (one-sided differences). ks holds m +
// kRayValuesPad entries (any values past m), the outputs as many.
void rayGradientsSimd(const RaySamples& ray, const int32_t* ks, int m, float* gx, float* gy, float* gz,
                      int32_t* interior);

// Whether rayValuesSimd can read this volume: 32-bit lane offsets cover its bytes (at least 4),
// and float voxels are all finite (the scalar sampler replaces NaN/Inf voxels).
bool rayValuesSimdSupported(const Volume& volume);

}  // namespace seed
