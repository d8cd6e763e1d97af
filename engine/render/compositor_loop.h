// SPDX-License-Identifier: MIT
#pragma once
// The compositor's per-ray loop (compositor.h), as templates over the shading-table fetch, for the
// two translation units that instantiate it: compositor.cpp (the float table, baseline x86-64)
// and compositor_f16c.cpp (the half table, compiled for AVX2 and F16C). Include it nowhere else,
// and only after every other header: in compositor_f16c.cpp it sits inside a target region, and
// what it instantiates must be the only code compiled for that target (other headers' inline
// functions keep the baseline, so the linker can pick any copy of them).
//
// Shade: constructed from the ShadingLut; operator()(normal code, scale, add) yields the entry.
#include <algorithm>

#include "engine/render/compositor.h"
#include "engine/render/matte.h"

namespace seed {

// Inlined into the hot loop (a call per sample cost 10-20% of a seedling composite).
template <class Shade>
[[gnu::always_inline]] inline float Compositor::seedlingMatte(uint64_t s, float& tintWeight,
                                                              const SeedlingLut*& tintLut) const noexcept {
  float best = 0.0f;
  for (const SeedlingLut& lut : seedlingLuts_) {
    const uint8_t code = cache_.distances(lut.channel)[s];
    const float m = lut.matte[code];
    if (m > best || tintLut == nullptr) {
      best = std::max(best, m);
      tintWeight = lut.tint[code];
      tintLut = &lut;
    }
  }
  return best;
}

// The hot loop: one specialisation per (matte, seedlings, gradient factor) so the common case
// carries no branches for features it does not use. Front to back in transmittance form: the
// loop-carried chain is one multiply (T *= 1 - alpha), so loads and LUT lookups overlap.
template <class Shade, bool kMatte, bool kSeedling, bool kGradient>
[[gnu::always_inline]] inline glm::vec4 Compositor::compositeRay(const Shade& shade, int64_t r,
                                                                 const SampleCache::RaySpan& rec,
                                                                 int64_t& visited) const noexcept {
  const glm::vec3 bg = shading_.background;
  if (rec.runCount == 0) return glm::vec4(bg, 0.0f);
  const uint8_t* val = cache_.values();
  const uint8_t* grad = cache_.gradients();
  const uint16_t* nrm = cache_.normals();
  const float stopBelow = 1.0f - cache_.sampling().earlyTermination;

  Ray ray;  // sample positions are needed only for mattes
  if constexpr (kMatte) {
    const int w = cache_.view().width();
    ray = cache_.view().ray(int(r % w), int(r / w));
  }
  const float step = cache_.stepMm();
  const glm::vec3 toEye = cache_.view().towardEyeMm();
  const glm::vec3 spacing = cache_.spacingMm();

  V4 acc = {0, 0, 0, 0};  // premultiplied colour; lane 3 the accumulated opacity
  float T = 1.0f;         // transmittance so far
  // Stored sample s, k-th of the ray counting skipped ones (used by mattes only); true once the
  // ray is opaque. Only a sample can end a ray: a run that ends with T at the bound (early
  // termination 0) goes on.
  auto sample = [&](uint64_t s, [[maybe_unused]] int64_t k) __attribute__((always_inline)) {
    const uint8_t code = val[s];
    float alpha = alpha_[code];
    [[maybe_unused]] float tintWeight = 0.0f;
    [[maybe_unused]] const SeedlingLut* tintLut = nullptr;
    if constexpr (kMatte) {
      if (alpha <= 0.0f) return false;
      float other = -1.0f;
      if constexpr (kSeedling) other = seedlingMatte<Shade>(s, tintWeight, tintLut);
      const glm::vec3 p = ray.originMm + ray.dirMm * (ray.tNear + (float(k) + 0.5f) * step);
      alpha *= evalMatte(maps_.seeds, spacing, p, toEye, other);
    } else if constexpr (kSeedling) {
      if (alpha <= 0.0f) return false;
      alpha *= seedlingMatte<Shade>(s, tintWeight, tintLut);
    }
    if (alpha <= 0.0f) return false;
    if constexpr (kGradient) alpha *= luts_.gradientFactor[grad[s]];
    V4 scale, add;
    shade(nrm[s], scale, add);
    V4 c = rgb_[code] * scale + add;
    if constexpr (kSeedling) {
      if (tintWeight > 0.0f) c = c + tintWeight * (tintLut->tintColor * scale + add - c);
    }
    acc += (T * alpha) * c;
    T *= 1.0f - alpha;
    return T <= stopBelow;
  };
  const uint64_t first = rec.firstSample, last = rec.endSample;
  uint64_t s = first;
  if constexpr (kMatte) {
    // A matte needs each sample's position along the ray: walk the runs, counting skipped ones.
    int64_t k = 0;
    for (const CacheRun *run = cache_.runs().data() + rec.firstRun, *runEnd = run + rec.runCount; run != runEnd;
         ++run) {
      k += run->skip;
      for (const uint64_t end = s + run->count; s < end; ++s, ++k)
        if (sample(s, k)) goto done;
    }
  } else {
    // Otherwise a ray's stored samples are one span: one loop, no branch mispredicted at every
    // run's end (translucent ch2: 9-12% faster than walking the runs).
    for (; s < last; ++s)
      if (sample(s, 0)) goto done;
  }
  s = last - 1;
done:
  visited += int64_t(s + 1 - first);
  // Lane 3 of every shaded colour is 1, so acc[3] is the opacity summed as sum(T * alpha): exact
  // for tiny opacities where 1 - T cancels (1 - 1e-9 rounds to 1 in float).
  return glm::vec4(acc[0] + T * bg.r, acc[1] + T * bg.g, acc[2] + T * bg.b, std::min(acc[3], 1.0f));
}

template <class Shade>
[[gnu::always_inline]] inline glm::vec4 Compositor::shadeRay(const Shade& shade, int64_t r,
                                                             const SampleCache::RaySpan& span,
                                                             int64_t& visited) const noexcept {
  const bool grad = luts_.useGradient;
  const bool sl = !seedlingLuts_.empty();
  // Dispatch to the 8 specialisations of compositeRay.
#define SEED_DISPATCH(M, S)                                              \
  return grad ? compositeRay<Shade, M, S, true>(shade, r, span, visited) \
              : compositeRay<Shade, M, S, false>(shade, r, span, visited);
  if (matte_) {
    if (sl) {
      SEED_DISPATCH(true, true)
    }
    SEED_DISPATCH(true, false)
  }
  if (sl) {
    SEED_DISPATCH(false, true)
  }
  SEED_DISPATCH(false, false)
#undef SEED_DISPATCH
}

template <class Shade>
void Compositor::shadeRaysWith(const uint32_t* rays, int64_t b, int64_t e, Image& image, int64_t& v) const noexcept {
  const Shade shade(*shade_);
  const glm::vec4 empty(shading_.background, 0.0f);
  if (rays) {
    for (int64_t i = b; i < e; ++i) image.pixels[rays[i]] = shadeRay(shade, rays[i], cache_.ray(rays[i]), v);
    return;
  }
  // The whole image: rays in order, so their records are consecutive (no rank per ray), and the
  // first samples of the ray kAhead records on are prefetched: an opaque ray ends early, so the
  // next one starts on lines the hardware prefetcher has not seen coming. ch2 opaque: 4 rays
  // ahead gained 4% on an idle machine; 16 rays and the second normals line gained another 7-15%
  // in a slow phase of this VM (memory latency up, bandwidth halved), translucent no worse.
  constexpr uint32_t kAhead = 16;
  const uint8_t* values = cache_.values();
  const uint16_t* normals = cache_.normals();
  const uint32_t records = cache_.storedRayCount();
  uint32_t i = cache_.recordsBefore(b);
  for (int64_t r = b; r < e; ++r) {
    if ((r & 63) == 0 && r + 64 <= e && cache_.rayWord(r >> 6) == 0) {  // 64 empty rays at once
      std::fill_n(image.pixels.begin() + r, 64, empty);
      r += 63;
      continue;
    }
    if (!cache_.hasSamples(r)) {
      image.pixels[r] = empty;
      continue;
    }
    if (i + kAhead < records) {
      const uint64_t ahead = cache_.storedRay(i + kAhead).firstSample;
      __builtin_prefetch(values + ahead);
      __builtin_prefetch(normals + ahead);
      __builtin_prefetch(normals + ahead + 32);  // an opaque ray's ~18 normals often cross a line
    }
    image.pixels[r] = shadeRay(shade, r, cache_.storedRay(i++), v);
  }
}

}  // namespace seed
