// SPDX-License-Identifier: MIT
#pragma once
// Evaluation of a Volume (data stays in Volume): trilinear value and gradient at continuous
// voxel positions. Gradients are central differences at voxels (one-sided at borders), in value
// units per mm (anisotropic spacing respected), interpolated trilinearly.
//
// Nothing is precomputed per voxel: values are read in the volume's native type and the eight
// corner gradients of a sample are computed on demand from the voxels around it (32 voxels),
// with the same arithmetic a stored float copy and float3 gradient field would use, so the
// results are bit-identical to that formulation (tests/engine/sampler_test.cpp checks it against
// a brute-force reference) at no memory beyond the volume itself.
#include <atomic>
#include <cmath>
#include <cstring>
#include <memory>
#include <mutex>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/volume.h"

namespace seed {

namespace detail {

struct Corner {
  int idx[3];     // lower corner voxel, clamped so that idx + 1 <= dims - 1 where dims > 1
  float frac[3];  // fractions
  int hiStep[3];  // 1 along an axis with more than one voxel, else 0
};

[[gnu::always_inline]] inline Corner corner(glm::vec3 p, glm::ivec3 dims) noexcept {
  Corner c;
  for (int a = 0; a < 3; ++a) {
    const float hi = float(dims[a] - 1);
    float x = p[a];
    x = x > 0.0f ? (x < hi ? x : hi) : 0.0f;  // also maps NaN to 0
    int i = int(x);
    if (i >= dims[a] - 1) i = dims[a] >= 2 ? dims[a] - 2 : 0;
    c.idx[a] = i;
    c.frac[a] = dims[a] > 1 ? x - float(i) : 0.0f;
    c.hiStep[a] = dims[a] > 1 ? 1 : 0;
  }
  return c;
}

// Trilinear over eight corner values, v[a + 2b + 4c] at corner (a, b, c).
template <typename T>
[[gnu::always_inline]] inline T trilinear8(const T* v, float fx, float fy, float fz) noexcept {
  const T c00 = v[0] + (v[1] - v[0]) * fx;
  const T c10 = v[2] + (v[3] - v[2]) * fx;
  const T c01 = v[4] + (v[5] - v[4]) * fx;
  const T c11 = v[6] + (v[7] - v[6]) * fx;
  const T c0 = c00 + (c10 - c00) * fy;
  const T c1 = c01 + (c11 - c01) * fy;
  return c0 + (c1 - c0) * fz;
}

// Reads one voxel type. Sanitize: NaN/Inf voxels read as `fill` (the finite minimum).
template <typename T, bool Sanitize>
struct SamplerKernel {
  const uint8_t* data;
  glm::ivec3 dims;
  glm::vec3 spacing;
  float fill;
  // 1 / spacing and 1 / (2 spacing) per axis where x / den == x * (1 / den) for every x (den a
  // power of two), else 0 (divide).
  float inv1[3], inv2[3];

  [[gnu::always_inline]] float at(int64_t i) const noexcept {
    T raw;
    std::memcpy(&raw, data + i * int64_t(sizeof(T)), sizeof(T));
    const float x = float(raw);
    if constexpr (Sanitize) return std::isfinite(x) ? x : fill;
    return x;
  }
  int64_t index(int i, int j, int k) const noexcept { return (int64_t(k) * dims.y + j) * dims.x + i; }

  // The cell around a position: its lower corner voxel, neighbour strides and fractions.
  struct Cell {
    int64_t base;
    int64_t step[3];  // index offsets to the upper neighbours (0 along a one-voxel axis)
    Corner c;
  };
  [[gnu::always_inline]] Cell cell(glm::vec3 p) const noexcept {
    Cell q;
    q.c = corner(p, dims);
    q.base = index(q.c.idx[0], q.c.idx[1], q.c.idx[2]);
    q.step[0] = q.c.hiStep[0];
    q.step[1] = q.c.hiStep[1] * int64_t(dims.x);
    q.step[2] = q.c.hiStep[2] * int64_t(dims.x) * dims.y;
    return q;
  }
  [[gnu::always_inline]] float value(const Cell& q) const noexcept {
    const int64_t b = q.base, dx = q.step[0], dy = q.step[1], dz = q.step[2];
    const float v[8] = {at(b),      at(b + dx),      at(b + dy),      at(b + dy + dx),
                        at(b + dz), at(b + dz + dx), at(b + dz + dy), at(b + dz + dy + dx)};
    return trilinear8(v, q.c.frac[0], q.c.frac[1], q.c.frac[2]);
  }
  float value(glm::vec3 p) const noexcept { return value(cell(p)); }

  // Central difference (one-sided at borders, zero along a one-voxel axis) at voxel coordinate
  // `a` of an axis with n voxels: index offsets and divisor.
  struct Diff {
    int lo, hi;  // offsets from the voxel, in voxels along the axis
    float den;   // (hi - lo) * spacing
    float inv;   // 1 / den when that is exact (den a power of two: x / den == x * inv), else 0
    bool zero;
  };
  [[gnu::always_inline]] Diff diffAt(int a, int axis) const noexcept {
    Diff d;
    const int n = dims[axis];
    d.zero = n == 1;
    const int lo = a > 0 ? a - 1 : a, hi = a < n - 1 ? a + 1 : a;
    d.lo = lo - a;
    d.hi = hi - a;
    d.den = float(hi - lo) * spacing[axis];
    d.inv = hi - lo == 2 ? inv2[axis] : inv1[axis];
    return d;
  }
  // (hi - lo) / den, bit for bit, by a multiply where that is exact.
  [[gnu::always_inline]] static float quotient(float num, const Diff& d) noexcept {
    return d.inv != 0.0f ? num * d.inv : num / d.den;
  }

  glm::vec3 voxelGradient(int i, int j, int k) const noexcept {
    const int64_t id = index(i, j, k);
    const int64_t sy = dims.x, sz = int64_t(dims.x) * dims.y;
    const Diff x = diffAt(i, 0), y = diffAt(j, 1), z = diffAt(k, 2);
    return {x.zero ? 0.0f : (at(id + x.hi) - at(id + x.lo)) / x.den,
            y.zero ? 0.0f : (at(id + y.hi * sy) - at(id + y.lo * sy)) / y.den,
            z.zero ? 0.0f : (at(id + z.hi * sz) - at(id + z.lo * sz)) / z.den};
  }

  // Interior cells: every corner has both neighbours on every axis (central differences).
  template <bool Multiply>
  [[gnu::always_inline]] glm::vec3 interiorGradient(const Cell& q) const noexcept {
    const int64_t sy = dims.x, sz = int64_t(dims.x) * dims.y;
    const float den[3] = {2.0f * spacing.x, 2.0f * spacing.y, 2.0f * spacing.z};
    glm::vec3 g[8];
    for (int n = 0; n < 8; ++n) {
      const int64_t id = q.base + ((n & 1) ? 1 : 0) + ((n & 2) ? sy : 0) + ((n & 4) ? sz : 0);
      const float nx = at(id + 1) - at(id - 1), ny = at(id + sy) - at(id - sy), nz = at(id + sz) - at(id - sz);
      if constexpr (Multiply)
        g[n] = glm::vec3(nx * inv2[0], ny * inv2[1], nz * inv2[2]);
      else
        g[n] = glm::vec3(nx / den[0], ny / den[1], nz / den[2]);
    }
    return trilinear8(g, q.c.frac[0], q.c.frac[1], q.c.frac[2]);
  }

  // The trilinear blend of the eight corner gradients.
  [[gnu::always_inline]] glm::vec3 gradient(const Cell& q) const noexcept {
    if (q.c.idx[0] >= 1 && q.c.idx[0] <= dims.x - 3 && q.c.idx[1] >= 1 && q.c.idx[1] <= dims.y - 3 && q.c.idx[2] >= 1 &&
        q.c.idx[2] <= dims.z - 3)
      return inv2[0] != 0.0f && inv2[1] != 0.0f && inv2[2] != 0.0f ? interiorGradient<true>(q)
                                                                   : interiorGradient<false>(q);
    const int64_t sy = dims.x, sz = int64_t(dims.x) * dims.y;
    Diff d[3][2];
    for (int a = 0; a < 3; ++a) {
      d[a][0] = diffAt(q.c.idx[a], a);
      d[a][1] = diffAt(q.c.idx[a] + q.c.hiStep[a], a);
    }
    glm::vec3 g[8];
    for (int n = 0; n < 8; ++n) {
      const int a = n & 1, b = (n >> 1) & 1, cc = n >> 2;
      const int64_t id = q.base + (a ? q.step[0] : 0) + (b ? q.step[1] : 0) + (cc ? q.step[2] : 0);
      const Diff& x = d[0][a];
      const Diff& y = d[1][b];
      const Diff& z = d[2][cc];
      g[n] = glm::vec3(x.zero ? 0.0f : quotient(at(id + x.hi) - at(id + x.lo), x),
                       y.zero ? 0.0f : quotient(at(id + y.hi * sy) - at(id + y.lo * sy), y),
                       z.zero ? 0.0f : quotient(at(id + z.hi * sz) - at(id + z.lo * sz), z));
    }
    return trilinear8(g, q.c.frac[0], q.c.frac[1], q.c.frac[2]);
  }

  void sample(glm::vec3 p, float& value, glm::vec3& gradientMm) const noexcept {
    const Cell q = cell(p);
    value = this->value(q);
    gradientMm = gradient(q);
  }
};

}  // namespace detail

class Sampler {
 public:
  // Calls f(kernel) with the volume's typed kernel (detail::SamplerKernel<T, Sanitize>), so a hot
  // loop runs on one voxel type without a per-sample dispatch.
  template <typename F>
  decltype(auto) visit(F&& f) const {
    switch (volume_->type()) {
      case ScalarType::U8:
        return f(kernel<uint8_t, false>());
      case ScalarType::I16:
        return f(kernel<int16_t, false>());
      case ScalarType::U16:
        return f(kernel<uint16_t, false>());
      case ScalarType::F32:
        break;
    }
    return sanitize_ ? f(kernel<float, true>()) : f(kernel<float, false>());
  }

  // Keeps the volume; per-voxel data is read from it (no copy). `threads` is used for the one
  // whole-volume pass, the largest gradient magnitude, done on first use.
  explicit Sampler(std::shared_ptr<const Volume> volume, int threads = 0);
  Sampler(Sampler&&) = default;
  Sampler(const Sampler&) = delete;

  const Volume& volume() const { return *volume_; }
  const std::shared_ptr<const Volume>& volumePtr() const { return volume_; }
  glm::vec3 spacingMm() const { return spacing_; }
  // Continuous voxel position, clamped to [0, dims-1]. Thread-safe, noexcept, no allocation.
  float value(glm::vec3 voxel) const noexcept {
    return visit([&](const auto& k) { return k.value(voxel); });
  }
  void sample(glm::vec3 voxel, float& value, glm::vec3& gradientMm) const noexcept {
    visit([&](const auto& k) { k.sample(voxel, value, gradientMm); });
  }
  // NaN/Inf voxels read as minValue().
  float voxelValue(int i, int j, int k) const noexcept {
    return visit([&](const auto& kn) { return kn.at(kn.index(i, j, k)); });
  }
  glm::vec3 voxelGradient(int i, int j, int k) const noexcept {
    return visit([&](const auto& kn) { return kn.voxelGradient(i, j, k); });
  }
  // Over all voxels; computed once, on first call (thread-safe).
  float maxGradientMagnitude() const;
  float minValue() const { return minValue_; }
  float maxValue() const { return maxValue_; }

  // Value range per block of cells, for empty-space skipping: block (bx, by, bz) holds the cells
  // whose lower corner is in [8 b, 8 b + 7] on each axis, so its range covers voxels
  // [8 b, 8 b + 8] (clipped to the grid), every corner those cells interpolate. Computed once, on
  // first call (thread-safe): 8 bytes per 512 voxels.
  struct BlockRanges {
    static constexpr int kShift = 3;  // 8 cells a side
    glm::ivec3 blocks{1};
    std::vector<float> lo, hi;  // per block, x fastest
    int64_t index(const int idx[3]) const noexcept {
      return (int64_t(idx[2] >> kShift) * blocks.y + (idx[1] >> kShift)) * blocks.x + (idx[0] >> kShift);
    }
  };
  const BlockRanges& blockRanges() const;
  // Memory held beyond the volume: nothing per voxel; the block ranges once computed.
  size_t bytes() const;

 private:
  template <typename T, bool S>
  detail::SamplerKernel<T, S> kernel() const noexcept {
    return {volume_->bytes().data(),       dims_, spacing_, minValue_, {inv1_[0], inv1_[1], inv1_[2]},
            {inv2_[0], inv2_[1], inv2_[2]}};
  }
  std::shared_ptr<const Volume> volume_;
  glm::ivec3 dims_;
  glm::vec3 spacing_;
  bool sanitize_ = false;  // float voxels with NaN/Inf
  float minValue_ = 0, maxValue_ = 0;
  int threads_ = 0;
  float inv1_[3] = {0, 0, 0}, inv2_[3] = {0, 0, 0};  // SamplerKernel::inv1, inv2
  struct Lazy {
    std::once_flag once, blocksOnce;
    float maxGradient = 0;
    BlockRanges blocks;
    std::atomic<bool> blocksBuilt{false};
  };
  std::unique_ptr<Lazy> lazy_ = std::make_unique<Lazy>();
};

// Shading normal from a gradient: -gradient/|gradient| (points out of dense material); for a
// gradient shorter than 1e-12 of the value range per mm, the direction toward the eye.
glm::vec3 shadingNormal(glm::vec3 gradientMm, glm::vec3 towardEyeMm, float zeroGradient) noexcept;

}  // namespace seed
