// SPDX-License-Identifier: MIT
#include "engine/render/shading_lut.h"

#include <algorithm>

#include "engine/base/parallel.h"
#include "engine/render/normal_codec.h"
#include "engine/render/reference_renderer.h"

namespace seed {

ShadingLut bakeShadingLut(const Shading& shading, int threads) {
  ShadingLut lut;
  lut.lights = shading.lights;
  lut.material = shading.material;
  lut.entries.resize(kNormalCodes);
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
      lut.entries[code] = ShadingLut::Entry{{scale.r, scale.g, scale.b, 1.0f}, {add.r, add.g, add.b, 0.0f}};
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
