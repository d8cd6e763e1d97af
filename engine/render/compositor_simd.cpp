// SPDX-License-Identifier: MIT
// Compiled once per SIMD target (hwy/foreach_target.h re-includes this file); see
// compositor_simd.h. Built with -ffp-contract=off so no target fuses a multiply and an add that
// the scalar path keeps apart.
#undef HWY_TARGET_INCLUDE
#define HWY_TARGET_INCLUDE "engine/render/compositor_simd.cpp"
#include "hwy/foreach_target.h"  // IWYU pragma: keep
// The include above must come first.
#include <algorithm>

#include "engine/render/compositor_simd.h"
#include "hwy/highway.h"

HWY_BEFORE_NAMESPACE();
namespace seed {
namespace HWY_NAMESPACE {
namespace hn = hwy::HWY_NAMESPACE;

// Lane state lives in vectors during the loop and in these arrays while finished lanes are
// refilled (once per ray, not per sample).
template <bool kGradient, bool kGray>
int64_t spans(const SimdCompositeInputs& in, const uint32_t* first, const uint32_t* end, const uint32_t* pixel,
              size_t n, glm::vec4* image) {
  const hn::ScalableTag<float> df;
  const hn::RebindToSigned<decltype(df)> di;
  using VF = hn::Vec<decltype(df)>;
  using VI = hn::Vec<decltype(di)>;
  constexpr size_t kMaxLanes = HWY_MAX_BYTES / sizeof(float);
  const size_t lanes = hn::Lanes(df);
  HWY_ALIGN float T[kMaxLanes], R[kMaxLanes], G[kMaxLanes], B[kMaxLanes], A[kMaxLanes];
  HWY_ALIGN int32_t S[kMaxLanes], E[kMaxLanes], live[kMaxLanes], done[kMaxLanes];
  int64_t ray[kMaxLanes];  // the list index a lane holds
  size_t next = 0;
  int64_t visited = 0;
  const glm::vec3 bg = in.background;
  // Gives lane l the next non-empty ray; false (lane dead) when the list is done.
  auto take = [&](size_t l) {
    for (; next < n; ++next) {
      if (first[next] == end[next]) {
        image[pixel[next]] = glm::vec4(bg, 0.0f);
        continue;
      }
      ray[l] = int64_t(next);
      S[l] = int32_t(first[next]);
      E[l] = int32_t(end[next]);
      T[l] = 1.0f;
      R[l] = G[l] = B[l] = A[l] = 0.0f;
      live[l] = -1;
      ++next;
      return true;
    }
    S[l] = E[l] = 0;
    T[l] = 1.0f;
    R[l] = G[l] = B[l] = A[l] = 0.0f;
    live[l] = 0;
    return false;
  };
  size_t liveCount = 0;
  for (size_t l = 0; l < lanes; ++l) liveCount += take(l);

  const auto* values = reinterpret_cast<const int32_t*>(in.values);
  const auto* normals = reinterpret_cast<const int32_t*>(in.normals);
  const auto* gradients = reinterpret_cast<const int32_t*>(in.gradients);
  const VI byteMask = hn::Set(di, 0xFF), shortMask = hn::Set(di, 0xFFFF), one = hn::Set(di, 1);
  const VF onef = hn::Set(df, 1.0f), zero = hn::Zero(df), stop = hn::Set(df, in.stopBelow);
  while (liveCount > 0) {
    VF t = hn::Load(df, T), r = hn::Load(df, R), g = hn::Load(df, G), b = hn::Load(df, B), a = hn::Load(df, A);
    VI s = hn::Load(di, S);
    const VI e = hn::Load(di, E);
    const auto liveI = hn::MaskFromVec(hn::Load(di, live));
    const auto liveF = hn::RebindMask(df, liveI);
    for (;;) {
      const VI at = hn::IfThenElseZero(liveI, s);  // dead lanes read sample 0
      const VI code = hn::And(hn::GatherOffset(di, values, at), byteMask);
      const VF alphaTf = hn::IfThenElseZero(liveF, hn::GatherIndex(df, in.alpha, code));
      VF alpha = alphaTf;
      if constexpr (kGradient)
        alpha = hn::Mul(alpha,
                        hn::GatherIndex(df, in.gradientFactor, hn::And(hn::GatherOffset(di, gradients, at), byteMask)));
      const VI normal = hn::And(hn::GatherOffset(di, normals, hn::Add(at, at)), shortMask);
      VF cr, cg, cb;
      if constexpr (kGray) {
        const VI row = hn::ShiftLeft<1>(normal);
        const VF scale = hn::GatherIndex(df, in.shadeGray, row), add = hn::GatherIndex(df, in.shadeGray + 1, row);
        cr = hn::Add(hn::Mul(hn::GatherIndex(df, in.r, code), scale), add);
        cg = hn::Add(hn::Mul(hn::GatherIndex(df, in.g, code), scale), add);
        cb = hn::Add(hn::Mul(hn::GatherIndex(df, in.b, code), scale), add);
      } else {
        const VI row = hn::ShiftLeft<3>(normal);
        const float* sh = in.shadeColor;
        cr = hn::Add(hn::Mul(hn::GatherIndex(df, in.r, code), hn::GatherIndex(df, sh, row)),
                     hn::GatherIndex(df, sh + 4, row));
        cg = hn::Add(hn::Mul(hn::GatherIndex(df, in.g, code), hn::GatherIndex(df, sh + 1, row)),
                     hn::GatherIndex(df, sh + 5, row));
        cb = hn::Add(hn::Mul(hn::GatherIndex(df, in.b, code), hn::GatherIndex(df, sh + 2, row)),
                     hn::GatherIndex(df, sh + 6, row));
      }
      // As the scalar loop: acc += (T * alpha) * c with c's fourth lane 1, T *= 1 - alpha.
      const VF w = hn::Mul(t, alpha);
      r = hn::Add(r, hn::Mul(w, cr));
      g = hn::Add(g, hn::Mul(w, cg));
      b = hn::Add(b, hn::Mul(w, cb));
      a = hn::Add(a, w);
      t = hn::Mul(t, hn::Sub(onef, alpha));
      s = hn::Add(s, one);
      // The scalar loop tests termination only after a sample the TF gives opacity.
      const auto doneF = hn::Or(hn::RebindMask(df, hn::Not(s < e)), hn::And(alphaTf > zero, t <= stop));
      const auto finished = hn::And(liveF, doneF);
      if (!hn::AllFalse(df, finished)) {
        hn::Store(hn::VecFromMask(di, hn::RebindMask(di, finished)), di, done);
        break;
      }
    }
    hn::Store(t, df, T);
    hn::Store(r, df, R);
    hn::Store(g, df, G);
    hn::Store(b, df, B);
    hn::Store(a, df, A);
    hn::Store(s, di, S);
    for (size_t l = 0; l < lanes; ++l) {
      if (!done[l]) continue;
      const int64_t i = ray[l];
      visited += S[l] - int64_t(first[i]);
      image[pixel[i]] = glm::vec4(R[l] + T[l] * bg.r, G[l] + T[l] * bg.g, B[l] + T[l] * bg.b, std::min(A[l], 1.0f));
      liveCount -= !take(l);
    }
  }
  return visited;
}

int64_t CompositeSpans(const SimdCompositeInputs& in, const uint32_t* first, const uint32_t* end, const uint32_t* pixel,
                       size_t n, glm::vec4* image) {
  const bool gray = in.shadeGray != nullptr;
  if (in.gradientFactor)
    return gray ? spans<true, true>(in, first, end, pixel, n, image)
                : spans<true, false>(in, first, end, pixel, n, image);
  return gray ? spans<false, true>(in, first, end, pixel, n, image)
              : spans<false, false>(in, first, end, pixel, n, image);
}

}  // namespace HWY_NAMESPACE
}  // namespace seed
HWY_AFTER_NAMESPACE();

#if HWY_ONCE
namespace seed {

HWY_EXPORT(CompositeSpans);

int64_t compositeSpansSimd(const SimdCompositeInputs& in, const uint32_t* first, const uint32_t* end,
                           const uint32_t* pixel, size_t n, glm::vec4* image) {
  return HWY_DYNAMIC_DISPATCH(CompositeSpans)(in, first, end, pixel, n, image);
}

}  // namespace seed
#endif
