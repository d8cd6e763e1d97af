// SPDX-License-Identifier: MIT
#pragma once
// Octahedral normal codes: a direction folded onto the octahedron |x|+|y|+|z| = 1, its lower
// half unfolded over the corners, then (u, v) in [-1, 1]^2 rounded to 2^bits - 1 levels per axis
// (an odd count, so u = 0 and v = 0 are exact: the poles (0, 0, +-1) and the equator's axis
// directions round-trip without error). code = iu << bits | iv, iu, iv in [0, 2^bits - 2].
// The cache stores 8 bits per axis: a 16-bit code (65025 of the 65536 values are used).
#include <cstdint>

#include <glm/glm.hpp>

namespace seed {

constexpr int kNormalBits = 8;  // per axis, as the cache stores them
constexpr int kNormalCodes = 1 << (2 * kNormalBits);

// Any vector; its length does not matter. A zero, denormal-short or non-finite vector gets the
// code of (0, 0, 1) (in the cache's view frame: toward the viewer, shadingNormal's choice for a
// zero gradient). -0 and +0 give the same code. bits in [2, 15].
uint32_t encodeNormal(glm::vec3 v, int bits = kNormalBits) noexcept;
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

}  // namespace seed
