// SPDX-License-Identifier: MIT
// Compiled once per SIMD target (hwy/foreach_target.h re-includes this file); see
// ray_values_simd.h. Built with -ffp-contract=off: no target may fuse what the scalar sampler
// computes as a multiply and an add.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/render/ray_values_simd.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// The include above must come first.
#include <algorithm>
#include <cmath>

#include "engine/render/ray_values_simd.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace seed {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Voxel values at element indices `idx` as float. 8- and 16-bit voxels come from a 32-bit word
// that holds them: the aligned one, or for the volume's last bytes the word that ends at its
// last byte, so no read leaves the volume's bytes (`bytes` >= 4).
template <typename T, class DF, class VI>
HWY_INLINE hn::Vec<DF> voxels(DF df, const uint8_t* data, int32_t bytes, VI idx) {
  const hn::RebindToSigned<DF> di;
  const hn::RebindToUnsigned<DF> du;
  if constexpr (std::is_same_v<T, float>) {
    return hn::GatherIndex(df, reinterpret_cast<const float*>(data), idx);
  } else {
    const VI at = sizeof(T) == 1 ? idx : hn::Add(idx, idx);  // byte offset
    const VI start = hn::Min(hn::And(at, hn::Set(di, ~3)), hn::Set(di, bytes - 4));
    const auto word = hn::BitCast(du, hn::GatherOffset(di, reinterpret_cast<const int32_t*>(data), start));
    const auto shift = hn::BitCast(du, hn::ShiftLeft<3>(hn::Sub(at, start)));
    const auto part = hn::BitCast(di, word >> shift);
    if constexpr (sizeof(T) == 1) return hn::ConvertTo(df, hn::And(part, hn::Set(di, 0xFF)));
    if constexpr (std::is_signed_v<T>) return hn::ConvertTo(df, hn::ShiftRight<16>(hn::ShiftLeft<16>(part)));
    return hn::ConvertTo(df, hn::And(part, hn::Set(di, 0xFFFF)));
  }
}

// SamplerKernel's trilinear8 on lanes, the same order of operations: v[a + 2b + 4c] at corner
// (a, b, c).
template <class VF>
HWY_INLINE VF trilinear(const VF* v, VF fx, VF fy, VF fz) {
  const VF c00 = hn::Add(v[0], hn::Mul(hn::Sub(v[1], v[0]), fx));
  const VF c10 = hn::Add(v[2], hn::Mul(hn::Sub(v[3], v[2]), fx));
  const VF c01 = hn::Add(v[4], hn::Mul(hn::Sub(v[5], v[4]), fx));
  const VF c11 = hn::Add(v[6], hn::Mul(hn::Sub(v[7], v[6]), fx));
  const VF c0 = hn::Add(c00, hn::Mul(hn::Sub(c10, c00), fy));
  const VF c1 = hn::Add(c01, hn::Mul(hn::Sub(c11, c01), fy));
  return hn::Add(c0, hn::Mul(hn::Sub(c1, c0), fz));
}

template <typename T>
void values(const RaySamples& r, int n, float* out) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VF = hn::Vec<decltype(df)>;
  const int lanes = int(hn::Lanes(df));
  const int dims[3] = {r.dims.x, r.dims.y, r.dims.z};
  VF o[3], d[3], inv[3], hi[3];
  hn::Vec<decltype(di)> last[3];
  for (int a = 0; a < 3; ++a) {
    o[a] = hn::Set(df, r.originMm[a]);
    d[a] = hn::Set(df, r.dirMm[a]);
    inv[a] = hn::Set(df, r.invSpacing[a]);
    hi[a] = hn::Set(df, float(dims[a] - 1));
    last[a] = hn::Set(di, std::max(dims[a] - 2, 0));  // the largest lower corner
  }
  const auto dimX = hn::Set(di, dims[0]), dimY = hn::Set(di, dims[1]);
  const int32_t sx = dims[0] > 1 ? 1 : 0, sy = dims[1] > 1 ? dims[0] : 0, sz = dims[2] > 1 ? dims[0] * dims[1] : 0;
  const VF tNear = hn::Set(df, r.tNear), step = hn::Set(df, r.stepMm), half = hn::Set(df, 0.5f);
  for (int k0 = 0; k0 < n; k0 += lanes) {
    const VF t = hn::Add(tNear, hn::Mul(hn::Add(hn::Iota(df, float(k0)), half), step));
    hn::Vec<decltype(di)> idx[3];
    VF frac[3];
    for (int a = 0; a < 3; ++a) {
      const VF p = hn::Mul(hn::Add(o[a], hn::Mul(d[a], t)), inv[a]);
      const VF x = hn::IfThenElseZero(p > hn::Zero(df), hn::Min(p, hi[a]));  // NaN -> 0, as corner()
      idx[a] = hn::Min(hn::ConvertTo(di, x), last[a]);
      frac[a] = hn::Sub(x, hn::ConvertTo(df, idx[a]));
    }
    const auto b = hn::Add(hn::Mul(hn::Add(hn::Mul(idx[2], dimY), idx[1]), dimX), idx[0]);
    const auto bx = hn::Add(b, hn::Set(di, sx)), by = hn::Add(b, hn::Set(di, sy)), byx = hn::Add(by, hn::Set(di, sx));
    const auto dz = hn::Set(di, sz);
    const VF v[8] = {voxels<T>(df, r.data, r.bytes, b),
                     voxels<T>(df, r.data, r.bytes, bx),
                     voxels<T>(df, r.data, r.bytes, by),
                     voxels<T>(df, r.data, r.bytes, byx),
                     voxels<T>(df, r.data, r.bytes, hn::Add(b, dz)),
                     voxels<T>(df, r.data, r.bytes, hn::Add(bx, dz)),
                     voxels<T>(df, r.data, r.bytes, hn::Add(by, dz)),
                     voxels<T>(df, r.data, r.bytes, hn::Add(byx, dz))};
    hn::StoreU(trilinear(v, frac[0], frac[1], frac[2]), df, out + k0);
  }
}

// Lane positions of samples ks (as `values`): cell index per axis and fractions.
template <class DF, class VI>
HWY_INLINE void cells(DF df, const RaySamples& r, VI k, VI idx[3], hn::Vec<DF> frac[3]) {
  const hn::RebindToSigned<DF> di;
  const auto t =
      hn::Add(hn::Set(df, r.tNear), hn::Mul(hn::Add(hn::ConvertTo(df, k), hn::Set(df, 0.5f)), hn::Set(df, r.stepMm)));
  for (int a = 0; a < 3; ++a) {
    const auto p =
        hn::Mul(hn::Add(hn::Set(df, r.originMm[a]), hn::Mul(hn::Set(df, r.dirMm[a]), t)), hn::Set(df, r.invSpacing[a]));
    const auto x = hn::IfThenElseZero(p > hn::Zero(df), hn::Min(p, hn::Set(df, float(r.dims[a] - 1))));
    idx[a] = hn::Min(hn::ConvertTo(di, x), hn::Set(di, std::max(r.dims[a] - 2, 0)));
    frac[a] = hn::Sub(x, hn::ConvertTo(df, idx[a]));
  }
}

template <typename T, bool kMultiply>
void gradients(const RaySamples& r, const int32_t* ks, int m, float* gx, float* gy, float* gz, int32_t* interior) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VF = hn::Vec<decltype(df)>;
  using VI = hn::Vec<decltype(di)>;
  const int lanes = int(hn::Lanes(df));
  const int32_t sy = r.dims.x, sz = r.dims.x * r.dims.y;
  const VI one = hn::Set(di, 1), vsy = hn::Set(di, sy), vsz = hn::Set(di, sz);
  const VI safe = hn::Set(di, 1 + sy + sz);  // voxel (1, 1, 1): every neighbour exists
  const VF inv[3] = {hn::Set(df, r.inv2.x), hn::Set(df, r.inv2.y), hn::Set(df, r.inv2.z)};
  const VF den[3] = {hn::Set(df, r.den2.x), hn::Set(df, r.den2.y), hn::Set(df, r.den2.z)};
  auto scaled = [&](VF num, int a) { return kMultiply ? hn::Mul(num, inv[a]) : hn::Div(num, den[a]); };
  for (int i0 = 0; i0 < m; i0 += lanes) {
    VI idx[3];
    VF frac[3];
    cells(df, r, hn::LoadU(di, ks + i0), idx, frac);
    auto inside = hn::And(idx[0] > hn::Zero(di), idx[0] < hn::Set(di, r.dims.x - 2));
    inside = hn::And(inside, hn::And(idx[1] > hn::Zero(di), idx[1] < hn::Set(di, r.dims.y - 2)));
    inside = hn::And(inside, hn::And(idx[2] > hn::Zero(di), idx[2] < hn::Set(di, r.dims.z - 2)));
    const VI b = hn::IfThenElse(
        inside,
        hn::Add(hn::Mul(hn::Add(hn::Mul(idx[2], hn::Set(di, r.dims.y)), idx[1]), hn::Set(di, r.dims.x)), idx[0]), safe);
    VF cx[8], cy[8], cz[8];
    for (int n = 0; n < 8; ++n) {
      const VI id = hn::Add(b, hn::Set(di, ((n & 1) ? 1 : 0) + ((n & 2) ? sy : 0) + ((n & 4) ? sz : 0)));
      cx[n] = scaled(
          hn::Sub(voxels<T>(df, r.data, r.bytes, hn::Add(id, one)), voxels<T>(df, r.data, r.bytes, hn::Sub(id, one))),
          0);
      cy[n] = scaled(
          hn::Sub(voxels<T>(df, r.data, r.bytes, hn::Add(id, vsy)), voxels<T>(df, r.data, r.bytes, hn::Sub(id, vsy))),
          1);
      cz[n] = scaled(
          hn::Sub(voxels<T>(df, r.data, r.bytes, hn::Add(id, vsz)), voxels<T>(df, r.data, r.bytes, hn::Sub(id, vsz))),
          2);
    }
    hn::StoreU(trilinear(cx, frac[0], frac[1], frac[2]), df, gx + i0);
    hn::StoreU(trilinear(cy, frac[0], frac[1], frac[2]), df, gy + i0);
    hn::StoreU(trilinear(cz, frac[0], frac[1], frac[2]), df, gz + i0);
    hn::StoreU(hn::VecFromMask(di, inside), di, interior + i0);
  }
}

void RayGradients(const RaySamples& r, const int32_t* ks, int m, float* gx, float* gy, float* gz, int32_t* in) {
  auto run = [&](auto t) {
    using T = decltype(t);
    if (r.multiply) return gradients<T, true>(r, ks, m, gx, gy, gz, in);
    return gradients<T, false>(r, ks, m, gx, gy, gz, in);
  };
  switch (r.type) {
    case ScalarType::U8:
      return run(uint8_t());
    case ScalarType::I16:
      return run(int16_t());
    case ScalarType::U16:
      return run(uint16_t());
    case ScalarType::F32:
      return run(float());
  }
}

void RayValues(const RaySamples& r, int n, float* out) {
  switch (r.type) {
    case ScalarType::U8:
      return values<uint8_t>(r, n, out);
    case ScalarType::I16:
      return values<int16_t>(r, n, out);
    case ScalarType::U16:
      return values<uint16_t>(r, n, out);
    case ScalarType::F32:
      return values<float>(r, n, out);
  }
}

// normalCode on lanes, operation for operation: the dot products in glm's order, the flip toward
// the viewer, encodeNormal's L1 fold (its lower-half unfold cannot happen after the flip: z >= 0
// or NaN, and a NaN fails the finite test first) and its rounding.
void NormalCodes(const NormalFrame& f, const float* gx, const float* gy, const float* gz, int m, uint16_t* codes) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  const hn::Rebind<uint16_t, decltype(df)> d16;
  using VF = hn::Vec<decltype(df)>;
  const int lanes = int(hn::Lanes(df));
  auto dot = [&](VF x, VF y, VF z, glm::vec3 a) {
    return hn::Add(hn::Add(hn::Mul(x, hn::Set(df, a.x)), hn::Mul(y, hn::Set(df, a.y))), hn::Mul(z, hn::Set(df, a.z)));
  };
  const float half = float((1u << kNormalBits) - 2u) * 0.5f;
  const VF vhalf = hn::Set(df, half), one = hn::Set(df, 1.0f), zero = hn::Zero(df);
  auto q = [&](VF x) {
    const VF t = hn::Add(hn::Mul(hn::Min(hn::Max(x, hn::Neg(one)), one), vhalf), vhalf);
    const auto i = hn::ConvertTo(di, t);  // truncates; t in [0, 2 half]
    const auto roundUp = hn::RebindMask(di, hn::Ge(hn::Sub(t, hn::ConvertTo(df, i)), hn::Set(df, 0.5f)));
    return hn::IfThenElse(roundUp, hn::Add(i, hn::Set(di, 1)), i);
  };
  for (int i0 = 0; i0 < m; i0 += lanes) {
    const VF x = hn::LoadU(df, gx + i0), y = hn::LoadU(df, gy + i0), z = hn::LoadU(df, gz + i0);
    const VF len2 = hn::Add(hn::Add(hn::Mul(x, x), hn::Mul(y, y)), hn::Mul(z, z));
    const auto direction =
        hn::Or(hn::Gt(len2, hn::Set(df, f.zero2Hi)),
               hn::AndNot(hn::Le(len2, hn::Set(df, f.zero2Lo)), hn::Gt(hn::Sqrt(len2), hn::Set(df, f.zero))));
    VF nx = hn::Neg(dot(x, y, z, f.right)), ny = hn::Neg(dot(x, y, z, f.up)), nz = hn::Neg(dot(x, y, z, f.back));
    const auto flip = hn::Lt(nz, zero);
    nx = hn::IfThenElse(flip, hn::Neg(nx), nx);
    ny = hn::IfThenElse(flip, hn::Neg(ny), ny);
    nz = hn::IfThenElse(flip, hn::Neg(nz), nz);
    const VF l1 = hn::Add(hn::Add(hn::Abs(nx), hn::Abs(ny)), hn::Abs(nz));
    const auto folds = hn::And(hn::Gt(l1, hn::Set(df, 1e-30f)), hn::Lt(l1, hn::Set(df, INFINITY)));
    // Lanes that do not fold divide anyway (by whatever l1 is); their quotient is discarded.
    const VF u = hn::IfThenElseZero(folds, hn::Div(nx, l1)), w = hn::IfThenElseZero(folds, hn::Div(ny, l1));
    const auto code = hn::Or(hn::ShiftLeft<kNormalBits>(q(u)), q(w));
    const auto out = hn::IfThenElse(hn::RebindMask(di, direction), code, hn::Set(di, int32_t(f.zeroCode)));
    hn::StoreU(hn::DemoteTo(d16, out), d16, codes + i0);
  }
}

}  // namespace HWY_NAMESPACE
}  // namespace seed
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace seed {

HWY_EXPORT(RayValues);
HWY_EXPORT(RayGradients);
HWY_EXPORT(NormalCodes);

void normalCodesSimd(const NormalFrame& f, const float* gx, const float* gy, const float* gz, int m, uint16_t* codes) {
  HWY_DYNAMIC_DISPATCH(NormalCodes)(f, gx, gy, gz, m, codes);
}

void rayGradientsSimd(const RaySamples& ray, const int32_t* ks, int m, float* gx, float* gy, float* gz,
                      int32_t* interior) {
  // Without a cell that has both neighbours on every axis, every sample is a border one.
  if (ray.dims.x < 4 || ray.dims.y < 4 || ray.dims.z < 4) {
    std::fill(interior, interior + m, 0);
    return;
  }
  HWY_DYNAMIC_DISPATCH(RayGradients)(ray, ks, m, gx, gy, gz, interior);
}

void rayValuesSimd(const RaySamples& ray, int n, float* values) { HWY_DYNAMIC_DISPATCH(RayValues)(ray, n, values); }

bool rayValuesSimdSupported(const Volume& volume) {
  if (volume.bytes().size() < 4 || volume.bytes().size() >= (size_t(1) << 31) - 64) return false;
  return volume.type() != ScalarType::F32 || volume.nonFiniteCount() == 0;
}

}  // namespace seed
#endif
