// SPDX-License-Identifier: MIT
#include "engine/render/sampler.h"

#include <algorithm>
#include <cmath>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"

namespace seed {
namespace {

struct Corner {
  int64_t base;        // index of the lower corner
  int64_t dx, dy, dz;  // index offsets to the upper neighbours (0 at a clamped border)
  float fx, fy, fz;    // fractions
};

inline Corner corner(glm::vec3 p, glm::ivec3 dims) noexcept {
  Corner c;
  int idx[3];
  float frac[3];
  for (int a = 0; a < 3; ++a) {
    const float hi = float(dims[a] - 1);
    float x = p[a];
    x = x > 0.0f ? (x < hi ? x : hi) : 0.0f;  // also maps NaN to 0
    int i = int(x);
    if (i >= dims[a] - 1) i = std::max(0, dims[a] - 2);
    idx[a] = i;
    frac[a] = dims[a] > 1 ? x - float(i) : 0.0f;
  }
  c.base = (int64_t(idx[2]) * dims.y + idx[1]) * dims.x + idx[0];
  c.dx = dims.x > 1 ? 1 : 0;
  c.dy = dims.y > 1 ? dims.x : 0;
  c.dz = dims.z > 1 ? int64_t(dims.x) * dims.y : 0;
  c.fx = frac[0];
  c.fy = frac[1];
  c.fz = frac[2];
  return c;
}

template <typename T>
inline T trilinear(const T* v, const Corner& c) noexcept {
  const T c00 = v[c.base] + (v[c.base + c.dx] - v[c.base]) * c.fx;
  const T c10 = v[c.base + c.dy] + (v[c.base + c.dy + c.dx] - v[c.base + c.dy]) * c.fx;
  const T c01 = v[c.base + c.dz] + (v[c.base + c.dz + c.dx] - v[c.base + c.dz]) * c.fx;
  const T c11 = v[c.base + c.dz + c.dy] + (v[c.base + c.dz + c.dy + c.dx] - v[c.base + c.dz + c.dy]) * c.fx;
  const T c0 = c00 + (c10 - c00) * c.fy;
  const T c1 = c01 + (c11 - c01) * c.fy;
  return c0 + (c1 - c0) * c.fz;
}

// The two buffers of the sampler, allocated inside its memory stage.
std::vector<float> floatsOf(const Volume& v) {
  MemoryStage stage("sampler");
  return v.toFloats();
}
template <typename T>
std::vector<T> sized(size_t n) {
  MemoryStage stage("sampler");
  return std::vector<T>(n);
}

}  // namespace

Sampler::Sampler(std::shared_ptr<const Volume> volume, int threads)
    : volume_(std::move(volume)),
      dims_(volume_->dims()),
      spacing_(volume_->spacingMm()),
      values_(floatsOf(*volume_)),
      gradients_(sized<decltype(gradients_)::value_type>(values_.size())) {
  MemoryStage stage("sampler");
  minValue_ = float(volume_->minValue());
  maxValue_ = float(volume_->maxValue());
  const int nx = dims_.x, ny = dims_.y, nz = dims_.z;
  std::vector<float> sliceMax(nz, 0.0f);
  // Central differences, one-sided at borders, zero along an axis of one voxel.
  auto diff = [&](int64_t i, int at, int n, int64_t stride, float sp) {
    if (n == 1) return 0.0f;
    const int lo = at > 0 ? at - 1 : at, hi = at < n - 1 ? at + 1 : at;
    return (values_[i + (hi - at) * stride] - values_[i - (at - lo) * stride]) / (float(hi - lo) * sp);
  };
  parallelFor(nz, threads, 1, [&](int64_t k0, int64_t k1) {
    for (int k = int(k0); k < k1; ++k) {
      float m = 0.0f;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int64_t id = index(i, j, k);
          const glm::vec3 g(diff(id, i, nx, 1, spacing_.x), diff(id, j, ny, nx, spacing_.y),
                            diff(id, k, nz, int64_t(nx) * ny, spacing_.z));
          gradients_[id] = g;
          m = std::max(m, glm::length(g));
        }
      sliceMax[k] = m;
    }
  });
  maxGradient_ = *std::max_element(sliceMax.begin(), sliceMax.end());
}

float Sampler::value(glm::vec3 voxel) const noexcept { return trilinear(values_.data(), corner(voxel, dims_)); }

void Sampler::sample(glm::vec3 voxel, float& value, glm::vec3& gradientMm) const noexcept {
  const Corner c = corner(voxel, dims_);
  value = trilinear(values_.data(), c);
  gradientMm = trilinear(gradients_.data(), c);
}

glm::vec3 shadingNormal(glm::vec3 g, glm::vec3 towardEye, float zeroGradient) noexcept {
  const float len = glm::length(g);
  if (!(len > zeroGradient)) return towardEye;
  return -g / len;
}

}  // namespace seed
