// SPDX-License-Identifier: MIT
#pragma once
// The cache build's classification pass, SIMD across the samples of one ray (Google Highway, the
// best target the CPU offers chosen at run time): each sample's position, cell and trilinear
// value. Operation for operation the scalar sampler's arithmetic (SamplerKernel::cell and value,
// no fused multiply-add), so every value is bit-identical to it on every target; the build
// classifies by these values and pays the gradient only for the samples it keeps.
#include <cstdint>

#include <cmath>

#include <glm/glm.hpp>

#include "engine/io/volume.h"
#include "engine/render/normal_codec.h"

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

// The cache's normal code of a gradient g (sample_cache.h): the shading normal -g in the view
// frame (right, up, back = toward the eye), turned toward the viewer (two-sided shading), through
// encodeNormal; zeroCode where |g| <= zero. |g| is compared on |g|^2 away from the threshold
// (zero2Lo, zero2Hi bracket zero^2 by a relative 1e-5; a square root only in between), the same
// answer without a root for most samples.
struct NormalFrame {
  glm::vec3 right{1, 0, 0}, up{0, 1, 0}, back{0, 0, 1};
  float zero = 0.0f, zero2Lo = -1.0f, zero2Hi = 0.0f;
  uint16_t zeroCode = 0;
};
inline uint16_t normalCode(const NormalFrame& f, glm::vec3 g) noexcept {
  const float len2 = glm::dot(g, g);
  const bool hasDirection = len2 > f.zero2Hi ? true : len2 <= f.zero2Lo ? false : std::sqrt(len2) > f.zero;
  glm::vec3 nv = -glm::vec3(glm::dot(g, f.right), glm::dot(g, f.up), glm::dot(g, f.back));
  if (nv.z < 0.0f) nv = -nv;
  return uint16_t(hasDirection ? encodeNormal(nv) : f.zeroCode);
}
// codes[i] = normalCode(f, (gx[i], gy[i], gz[i])) for i < m, bit for bit on every target. The
// inputs hold m + kRayValuesPad entries (any values past m), codes as many.
void normalCodesSimd(const NormalFrame& f, const float* gx, const float* gy, const float* gz, int m, uint16_t* codes);

// Whether rayValuesSimd can read this volume: 32-bit lane offsets cover its bytes (at least 4),
// and float voxels are all finite (the scalar sampler replaces NaN/Inf voxels).
bool rayValuesSimdSupported(const Volume& volume);

}  // namespace seed
