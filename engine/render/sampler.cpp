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

const Sampler::BlockRanges& Sampler::blockRanges() const {
  std::call_once(lazy_->blocksOnce, [&] {
    BlockRanges& b = lazy_->blocks;
    const int side = 1 << BlockRanges::kShift;
    for (int a = 0; a < 3; ++a) b.blocks[a] = std::max(1, (dims_[a] - 1 + side - 1) / side);
    const size_t n = size_t(b.blocks.x) * size_t(b.blocks.y) * size_t(b.blocks.z);
    b.lo.assign(n, 0.0f);
    b.hi.assign(n, 0.0f);
    visit([&](const auto& kn) {
      parallelFor(b.blocks.z, threads_, 1, [&](int64_t z0, int64_t z1) {
        for (int bz = int(z0); bz < z1; ++bz)
          for (int by = 0; by < b.blocks.y; ++by)
            for (int bx = 0; bx < b.blocks.x; ++bx) {
              float lo = INFINITY, hi = -INFINITY;
              const int k1 = std::min(dims_.z - 1, (bz + 1) * side), j1 = std::min(dims_.y - 1, (by + 1) * side),
                        i1 = std::min(dims_.x - 1, (bx + 1) * side);
              for (int k = bz * side; k <= k1; ++k)
                for (int j = by * side; j <= j1; ++j)
                  for (int i = bx * side; i <= i1; ++i) {
                    const float v = kn.at(kn.index(i, j, k));
                    lo = std::min(lo, v);
                    hi = std::max(hi, v);
                  }
              const size_t at = (size_t(bz) * b.blocks.y + by) * b.blocks.x + bx;
              b.lo[at] = lo;
              b.hi[at] = hi;
            }
      });
    });
    lazy_->blocksBuilt = true;
  });
  return lazy_->blocks;
}

size_t Sampler::bytes() const { return lazy_ && lazy_->blocksBuilt ? lazy_->blocks.lo.size() * 2 * sizeof(float) : 0; }

glm::vec3 shadingNormal(glm::vec3 g, glm::vec3 towardEye, float zeroGradient) noexcept {
  const float len = glm::length(g);
  if (!(len > zeroGradient)) return towardEye;
  return -g / len;
}

}  // namespace seed
