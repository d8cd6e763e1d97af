// SPDX-License-Identifier: MIT
#include "engine/render/sampler.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/base/parallel.h"

namespace seed {

Sampler::Sampler(std::shared_ptr<const Volume> volume, int threads)
    : volume_(std::move(volume)),
      dims_(volume_->dims()),
      spacing_(volume_->spacingMm()),
      sanitize_(volume_->type() == ScalarType::F32 && volume_->nonFiniteCount() > 0),
      minValue_(float(volume_->minValue())),
      maxValue_(float(volume_->maxValue())),
      threads_(threads) {
  // Division by a power of two is exact as a multiply by its reciprocal (the same real number,
  // rounded once); anything else is divided as written.
  auto exactInverse = [](float den) {
    int e = 0;
    const float m = std::frexp(den, &e);
    const float inv = 1.0f / den;
    return m == 0.5f && std::isnormal(den) && std::isnormal(inv) ? inv : 0.0f;
  };
  for (int a = 0; a < 3; ++a) {
    inv1_[a] = exactInverse(spacing_[a]);
    inv2_[a] = exactInverse(2.0f * spacing_[a]);
  }
}

float Sampler::maxGradientMagnitude() const {
  std::call_once(lazy_->once, [&] {
    const int nx = dims_.x, ny = dims_.y, nz = dims_.z;
    std::vector<float> sliceMax(size_t(nz), 0.0f);
    visit([&](const auto& kn) {
      parallelFor(nz, threads_, 1, [&](int64_t k0, int64_t k1) {
        for (int k = int(k0); k < k1; ++k) {
          float m = 0.0f;
          for (int j = 0; j < ny; ++j)
            for (int i = 0; i < nx; ++i) m = std::max(m, glm::length(kn.voxelGradient(i, j, k)));
          sliceMax[size_t(k)] = m;
        }
      });
    });
    lazy_->maxGradient = *std::max_element(sliceMax.begin(), sliceMax.end());
  });
  return lazy_->maxGradient;
}

glm::vec3 shadingNormal(glm::vec3 g, glm::vec3 towardEye, float zeroGradient) noexcept {
  const float len = glm::length(g);
  if (!(len > zeroGradient)) return towardEye;
  return -g / len;
}

}  // namespace seed
