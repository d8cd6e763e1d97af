// SPDX-License-Identifier: MIT
#include "engine/render/shading_lut.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "engine/base/parallel.h"
#include "engine/render/normal_codec.h"
#include "engine/render/reference_renderer.h"

namespace seed {

uint16_t floatToHalf(float f) noexcept {
  uint32_t x;
  std::memcpy(&x, &f, 4);
  const uint16_t sign = uint16_t((x >> 16) & 0x8000u);
  x &= 0x7fffffffu;
  if (x > 0x7f800000u) return uint16_t(sign | 0x7e00u);   // NaN
  if (x >= 0x477ff000u) return uint16_t(sign | 0x7bffu);  // would round to 65520 or more: clamp
  if (x < 0x38800000u) {                                  // below 2^-14: a subnormal half (or 0)
    float a;
    std::memcpy(&a, &x, 4);
    return uint16_t(sign | uint16_t(std::nearbyint(a * 16777216.0f)));  // a * 2^24 is exact
  }
  // Rebias the exponent (127 -> 15) and round the 13 dropped bits to nearest even; a carry out of
  // the significand correctly bumps the exponent.
  return uint16_t(sign | ((x - 0x38000000u + 0xfffu + ((x >> 13) & 1u)) >> 13));
}

float halfToFloat(uint16_t h) noexcept {
  const uint32_t sign = uint32_t(h & 0x8000u) << 16;
  const uint32_t mag = h & 0x7fffu;
  uint32_t x;
  if (mag >= 0x7c00u) {
    x = sign | 0x7f800000u | ((mag & 0x3ffu) << 13);  // Inf, NaN
  } else {
    // The half's bits shifted into place are its value times 2^-112 (subnormals too): scale back.
    float f;
    const uint32_t shifted = mag << 13;
    std::memcpy(&f, &shifted, 4);
    f *= 0x1p112f;
    std::memcpy(&x, &f, 4);
    x |= sign;
  }
  float out;
  std::memcpy(&out, &x, 4);
  return out;
}

ShadingLut bakeShadingLut(const Shading& shading, int threads) {
  ShadingLut lut;
  lut.lights = shading.lights;
  lut.material = shading.material;
  lut.entries.resize(kNormalCodes);
  lut.halves.resize(kNormalCodes);
  const Material& m = shading.material;
  std::vector<glm::vec3> toLight, color;
  for (const Light& l : shading.lights) {
    toLight.push_back(glm::normalize(l.directionView));
    color.push_back(l.color * l.intensity);
  }
  const glm::vec3 toEye(0.0f, 0.0f, 1.0f);
  parallelFor(kNormalCodes, threads, 4096, [&](int64_t b, int64_t e) {
    for (int64_t code = b; code < e; ++code) {
      const glm::vec3 n = decodeFacingNormal(uint32_t(code));
      glm::vec3 dsum(0.0f), ssum(0.0f);
      for (size_t l = 0; l < toLight.size(); ++l) {
        float d, sp;
        phongTerms(n, toLight[l], toEye, m.shininess, d, sp);
        dsum += color[l] * d;
        ssum += color[l] * sp;
      }
      const glm::vec3 scale = m.ambient + m.diffuse * dsum, add = m.specular * ssum;
      const float lanes[8] = {scale.r, scale.g, scale.b, 1.0f, add.r, add.g, add.b, 0.0f};
      ShadingLut::Entry& e = lut.entries[code];
      ShadingLut::HalfEntry& h = lut.halves[code];
      for (int i = 0; i < 4; ++i) {
        h.scale[i] = floatToHalf(lanes[i]);
        h.add[i] = floatToHalf(lanes[4 + i]);
        e.scale[i] = halfToFloat(h.scale[i]);
        e.add[i] = halfToFloat(h.add[i]);
      }
    }
  });
  const bool gray = std::all_of(lut.entries.begin(), lut.entries.end(), [](const ShadingLut::Entry& e) {
    return e.scale[0] == e.scale[1] && e.scale[1] == e.scale[2] && e.add[0] == e.add[1] && e.add[1] == e.add[2];
  });
  if (gray) {
    lut.gray.resize(2 * lut.entries.size());
    for (size_t i = 0; i < lut.entries.size(); ++i) {
      lut.gray[2 * i] = lut.entries[i].scale[0];
      lut.gray[2 * i + 1] = lut.entries[i].add[0];
    }
  }
  return lut;
}

}  // namespace seed
