// SPDX-License-Identifier: MIT
#pragma once
// Octahedral normal codes: a direction folded onto the octahedron |x|+|y|+|z| = 1, its lower
// half unfolded over the corners, then (u, v) in [-1, 1]^2 rounded to 2^bits - 1 levels per axis
// (an odd count, so u = 0 and v = 0 are exact: the poles (0, 0, +-1) and the equator's axis
// directions round-trip without error). code = iu << bits | iv, iu, iv in [0, 2^bits - 2].
// The cache stores 8 bits per axis: a 16-bit code (65025 of the 65536 values are used).
#include <algorithm>
#include <cmath>
#include <cstdint>

#include <glm/glm.hpp>

namespace seed {

constexpr int kNormalBits = 8;  // per axis, as the cache stores them
constexpr int kNormalCodes = 1 << (2 * kNormalBits);

// Any vector; its length does not matter. A zero, denormal-short or non-finite vector gets the
// code of (0, 0, 1) (in the cache's view frame: toward the viewer, shadingNormal's choice for a
// zero gradient). -0 and +0 give the same code. bits in [2, 15].
// Inline: the cache build encodes every stored sample.
inline uint32_t encodeNormal(glm::vec3 v, int bits = kNormalBits) noexcept;
// Unit vector of a code (codes past the grid clamp to it).
glm::vec3 decodeNormal(uint32_t code, int bits = kNormalBits) noexcept;
// The cache flips normals toward the viewer (+z) before encoding, as two-sided shading would:
// the sign of z is then decided in float, not by rounding at the equator. This decodes such a
// code: z below 0 (rounding across the equator) clamps to 0. Unit length.
glm::vec3 decodeFacingNormal(uint32_t code, int bits = kNormalBits) noexcept;
// The code of (0, 0, 1).
uint32_t zeroGradientCode(int bits = kNormalBits) noexcept;
// Largest angle (radians) between a unit vector and its decoded code: measured bound over the
// sphere for the given bits: 4.3 / (2^bits - 2) + 4e-4 (0.017 rad, about 1 degree, at 8 bits).
double normalErrorBoundRad(int bits) noexcept;

namespace detail {
inline float signOf(float x) noexcept { return x < 0.0f ? -1.0f : 1.0f; }  // -0 -> +1
}  // namespace detail

inline uint32_t encodeNormal(glm::vec3 v, int bits) noexcept {
  const uint32_t levels = (1u << bits) - 1u;  // odd
  const float l1 = std::fabs(v.x) + std::fabs(v.y) + std::fabs(v.z);
  float u = 0.0f, w = 0.0f;  // (0, 0, 1) unless the vector has a direction
  if (l1 > 1e-30f && std::isfinite(l1)) {
    u = v.x / l1;
    w = v.y / l1;
    if (v.z < 0.0f) {  // unfold the lower half over the corners
      const float fu = (1.0f - std::fabs(w)) * detail::signOf(u);
      const float fw = (1.0f - std::fabs(u)) * detail::signOf(w);
      u = fu;
      w = fw;
    }
  }
  const float half = float(levels - 1) * 0.5f;
  // lround of t in [0, 2 half]: the integer part, plus one from a fraction of a half (exact: t -
  // float(i) has no rounding below 2^23), without the libm call.
  auto q = [&](float x) {
    const float t = std::clamp(x, -1.0f, 1.0f) * half + half;
    const uint32_t i = uint32_t(t);
    return i + (t - float(i) >= 0.5f ? 1u : 0u);
  };
  return q(u) << bits | q(w);
}

}  // namespace seed
