// SPDX-License-Identifier: MIT
#pragma once
// The compositor's hot loop across rays: one ray per SIMD lane (Google Highway, the best target
// the CPU offers chosen at run time: AVX-512, AVX2, SSE4 or scalar). A lane that finishes its ray
// takes the next one from the list, so lanes stay busy whatever the ray lengths. Per lane the
// arithmetic is the scalar compositor's, operation for operation (no fused multiply-add), so the
// image is bit-identical to Compositor's scalar path on every target. Used for the common case:
// no seed matte and no seedling channel (a TF or light edit); the rest stays scalar.
#include <cstddef>
#include <cstdint>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

namespace seed {

struct SimdCompositeInputs {
  // Cache channels; each is readable 4 bytes past its last sample (SampleCache pads them), as
  // lanes read a 32-bit word at a sample. Sample indices must be below 2^31.
  const uint8_t* values = nullptr;
  const uint16_t* normals = nullptr;
  const uint8_t* gradients = nullptr;  // only with gradientFactor
  // 256-entry tables per value code (alpha step-corrected) and gradient code.
  const float* alpha = nullptr;
  const float* r = nullptr;
  const float* g = nullptr;
  const float* b = nullptr;
  const float* gradientFactor = nullptr;  // null: the TF does not use the gradient
  // Shading per normal code: gray = (scale, add) pairs when every entry's rgb are equal (white
  // lights), else ShadingLut::Entry rows of 8 floats (scale rgb 1, add rgb 0).
  const float* shadeGray = nullptr;
  const float* shadeColor = nullptr;
  float stopBelow = 0.0f;  // 1 - early termination
  glm::vec3 background{0.0f};
};

// Composites rays i < n, their stored samples [first[i], end[i]), into image[pixel[i]]; returns
// the samples visited (each ray up to and including the one that terminated it).
int64_t compositeSpansSimd(const SimdCompositeInputs& in, const uint32_t* first, const uint32_t* end,
                           const uint32_t* pixel, size_t n, glm::vec4* image);

}  // namespace seed
