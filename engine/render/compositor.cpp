// SPDX-License-Identifier: MIT
#include "engine/render/compositor.h"

#include <algorithm>
#include <atomic>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/render/compositor_simd.h"

namespace seed {
namespace {
// Off: on the CPUs measured (docs/benchmarks.md) the loop is bound by its table loads, and a
// gather costs about one load per lane, so SIMD across rays ran 1.6-4x slower than the scalar
// loop (which is 4-wide across the colour channels). `bench` times both in every run.
std::atomic<bool> simdEnabled{false};
}  // namespace

void Compositor::enableSimd(bool on) { simdEnabled = on; }

CompositeLuts bakeLuts(const SampleCache& cache, const TransferFunction& tf) {
  CompositeLuts l;
  const float stepOverUnit = cache.sampling().stepVoxels;
  for (int c = 0; c < 256; ++c) {
    const float v = cache.valueMin() + c * cache.valueScale();
    const glm::vec3 rgb = evalColor(tf, v);
    l.r[c] = rgb.r;
    l.g[c] = rgb.g;
    l.b[c] = rgb.b;
    l.a[c] = correctOpacity(evalOpacity(tf, v), stepOverUnit);
    l.gradientFactor[c] = evalGradientFactor(tf, c * cache.gradientScale());
  }
  l.useGradient = tf.usesGradient();
  SEED_CHECK(!l.useGradient || cache.channels().gradientMagnitude);
  return l;
}

Compositor::Compositor(const SampleCache& cache, const Shading& shading, const MapSettings& maps, RenderMode mode)
    : cache_(cache), shading_(shading), maps_(maps), mode_(mode), luts_(bakeLuts(cache, maps.transfer)) {
  if (mode != RenderMode::Mip) shade_ = cache.shadingLut(shading);
  matte_ = anySeedActive(maps.seeds);
  SEED_CHECK_LE(int(maps.seedlings.size()), cache.channels().seedlings);
  for (int i = 0; i < int(maps.seedlings.size()); ++i) {
    const SeedlingMatte& sm = maps.seedlings[i];
    if (!sm.enabled) continue;
    SeedlingLut lut;
    lut.channel = i;
    const float core = std::clamp(sm.coreMm, 0.0f, cache.channels().maxDistanceMm);
    const float r = std::min(sm.radiusMm, cache.channels().maxDistanceMm - core);
    for (int c = 0; c < 256; ++c) {
      const float d = c * cache.distanceScale();
      const float beta = c == 255 ? 0.0f : d <= core ? 1.0f : matteBeta(d - core, r);
      lut.matte[c] = std::clamp(sm.mn + (sm.mx - sm.mn) * beta, 0.0f, 1.0f);
      lut.tint[c] = std::clamp(sm.tintStrength, 0.0f, 1.0f) * beta;
      // The MIP shows the seedling growing even without a composite tint: at least half strength.
      lut.mipTint[c] = std::max(0.5f, std::clamp(sm.tintStrength, 0.0f, 1.0f)) * beta;
    }
    lut.tintColor = V4{sm.tint.r, sm.tint.g, sm.tint.b, 1.0f};
    seedlingLuts_.push_back(lut);
  }
  for (int c = 0; c < 256; ++c) {
    rgb_[c] = V4{luts_.r[c], luts_.g[c], luts_.b[c], 1.0f};
    alpha_[c] = luts_.a[c];
  }
  // Lanes index samples with 32-bit offsets.
  simd_ = mode == RenderMode::Composite && !matte_ && seedlingLuts_.empty() && simdEnabled &&
          cache.samplesKept() < (int64_t(1) << 30);
}

int64_t Compositor::simdRays(const uint32_t* rays, int64_t b, int64_t e, Image& image) const {
  SimdCompositeInputs in;
  in.values = cache_.values();
  in.normals = cache_.normals();
  in.gradients = cache_.gradients();
  in.alpha = alpha_;
  in.r = luts_.r;
  in.g = luts_.g;
  in.b = luts_.b;
  in.gradientFactor = luts_.useGradient ? luts_.gradientFactor : nullptr;
  if (!shade_->gray.empty())
    in.shadeGray = shade_->gray.data();
  else
    in.shadeColor = reinterpret_cast<const float*>(shade_->entries.data());
  in.stopBelow = 1.0f - cache_.sampling().earlyTermination;
  in.background = shading_.background;
  constexpr int64_t kBatch = 256;
  uint32_t first[kBatch], end[kBatch], pixel[kBatch];
  int64_t visited = 0;
  for (int64_t i = b; i < e; i += kBatch) {
    const int64_t m = std::min(kBatch, e - i);
    for (int64_t j = 0; j < m; ++j) {
      const uint32_t r = rays ? rays[i + j] : uint32_t(i + j);
      const SampleCache::RaySpan span = cache_.ray(r);
      first[j] = uint32_t(span.firstSample);
      end[j] = uint32_t(span.endSample);
      pixel[j] = r;
    }
    visited += compositeSpansSimd(in, first, end, pixel, size_t(m), image.pixels.data());
  }
  return visited;
}

// Inlined into the hot loop (a call per sample cost 10-20% of a seedling composite).
inline float Compositor::seedlingMatte(uint64_t s, float& tintWeight, const SeedlingLut*& tintLut) const noexcept {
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
template <bool kMatte, bool kSeedling, bool kGradient>
[[gnu::always_inline]] inline glm::vec4 Compositor::compositeRay(int64_t r, int64_t& visited) const noexcept {
  const SampleCache::RaySpan rec = cache_.ray(r);
  const glm::vec3 bg = shading_.background;
  if (rec.runCount == 0) return glm::vec4(bg, 0.0f);
  const CacheRun* run = cache_.runs().data() + rec.firstRun;
  const CacheRun* runEnd = run + rec.runCount;
  const uint8_t* val = cache_.values();
  const uint8_t* grad = cache_.gradients();
  const uint16_t* nrm = cache_.normals();
  const ShadingLut::Entry* shade = shade_->entries.data();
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
  uint64_t s = rec.firstSample;
  [[maybe_unused]] int64_t k = 0;
  for (; run != runEnd; ++run) {
    if constexpr (kMatte) k += run->skip;
    const uint64_t end = s + run->count;
    visited += run->count;
    for (; s < end; ++s) {
      const uint8_t code = val[s];
      float alpha = alpha_[code];
      [[maybe_unused]] float tintWeight = 0.0f;
      [[maybe_unused]] const SeedlingLut* tintLut = nullptr;
      if constexpr (kMatte) {
        const float kk = float(k++);
        if (alpha <= 0.0f) continue;
        float other = -1.0f;
        if constexpr (kSeedling) other = seedlingMatte(s, tintWeight, tintLut);
        const glm::vec3 p = ray.originMm + ray.dirMm * (ray.tNear + (kk + 0.5f) * step);
        alpha *= evalMatte(maps_.seeds, spacing, p, toEye, other);
      } else if constexpr (kSeedling) {
        if (alpha <= 0.0f) continue;
        alpha *= seedlingMatte(s, tintWeight, tintLut);
      }
      if (alpha <= 0.0f) continue;
      if constexpr (kGradient) alpha *= luts_.gradientFactor[grad[s]];
      const ShadingLut::Entry& e = shade[nrm[s]];
      V4 c = rgb_[code] * e.scale + e.add;
      if constexpr (kSeedling) {
        if (tintWeight > 0.0f) c = c + tintWeight * (tintLut->tintColor * e.scale + e.add - c);
      }
      acc += (T * alpha) * c;
      T *= 1.0f - alpha;
      if (T <= stopBelow) {
        visited -= int64_t(end - s - 1);
        goto done;  // only here: a run that ends with T at the bound (early termination 0) goes on
      }
    }
  }
done:
  // Lane 3 of every shaded colour is 1, so acc[3] is the opacity summed as sum(T * alpha): exact
  // for tiny opacities where 1 - T cancels (1 - 1e-9 rounds to 1 in float).
  return glm::vec4(acc[0] + T * bg.r, acc[1] + T * bg.g, acc[2] + T * bg.b, std::min(acc[3], 1.0f));
}

[[gnu::always_inline]] inline glm::vec4 Compositor::shadeRay(int64_t r, int64_t& visited) const noexcept {
  const bool grad = luts_.useGradient;
  const bool sl = !seedlingLuts_.empty();
  // Dispatch to the 8 specialisations of compositeRay.
#define SEED_DISPATCH(M, S) return grad ? compositeRay<M, S, true>(r, visited) : compositeRay<M, S, false>(r, visited);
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

glm::vec4 Compositor::mipRay(int64_t r) const noexcept {
  const SampleCache::RaySpan rec = cache_.ray(r);
  const uint64_t b = rec.firstSample, e = rec.endSample;
  if (b == e) return glm::vec4(shading_.background, 0.0f);
  const uint8_t* val = cache_.values();
  uint8_t mx = 0;
  uint64_t at = b;  // the first brightest sample
  for (uint64_t s = b; s < e; ++s)
    if (val[s] > mx) {
      mx = val[s];
      at = s;
    }
  const float gray = cache_.valueScale() > 0 ? mx / 255.0f : 1.0f;
  // Seedlings (issue 12): the pixel takes the tint of the nearest seedling at that sample, so
  // the MIP shows the seedling as it grows (its dirty rays are re-composited like the image's).
  float w = 0.0f;
  const SeedlingLut* tint = nullptr;
  for (const SeedlingLut& lut : seedlingLuts_) {
    const float t = lut.mipTint[cache_.distances(lut.channel)[at]];
    if (t > w) {
      w = t;
      tint = &lut;
    }
  }
  if (!tint) return glm::vec4(gray, gray, gray, 1.0f);
  const float lit = 0.35f + 0.65f * gray;
  const glm::vec3 c =
      glm::mix(glm::vec3(gray), glm::vec3(tint->tintColor[0], tint->tintColor[1], tint->tintColor[2]) * lit, w);
  return glm::vec4(c, 1.0f);
}

// Compiled for AVX2 too and picked at load time (GCC's target clones): the same operations (no
// FMA: that needs -mfma), with 3-operand VEX encodings. Not under ThreadSanitizer: the clones'
// resolver runs during relocation, before TSan's runtime, and crashes there.
#if defined(__SANITIZE_THREAD__)
#define SEED_AVX2_CLONE
#else
#define SEED_AVX2_CLONE __attribute__((target_clones("avx2", "default")))
#endif
SEED_AVX2_CLONE void Compositor::shadeRays(const uint32_t* rays, int64_t b, int64_t e, Image& image,
                                           int64_t& v) const noexcept {
  const glm::vec4 empty(shading_.background, 0.0f);
  for (int64_t i = b; i < e; ++i) {
    const int64_t r = rays ? rays[i] : i;
    if (!rays && (r & 63) == 0 && r + 64 <= e && cache_.rayWord(r >> 6) == 0) {  // 64 empty rays at once
      std::fill_n(image.pixels.begin() + r, 64, empty);
      i += 63;
      continue;
    }
    image.pixels[r] = shadeRay(r, v);
  }
}

void Compositor::compositeAll(Image& image, int threads) const {
  MemoryStage stage("composite");
  const ViewGeometry& view = cache_.view();
  if (image.width != view.width() || image.height != view.height()) image = Image(view.width(), view.height());
  std::atomic<int64_t> visited{0};
  parallelFor(view.rayCount(), threads, 2048, [&](int64_t b, int64_t e) {
    int64_t v = 0;
    if (simd_) {
      visited += simdRays(nullptr, b, e, image);
      return;
    }
    if (mode_ == RenderMode::Mip) {
      for (int64_t r = b; r < e; ++r) image.pixels[r] = mipRay(r);
    } else {
      shadeRays(nullptr, b, e, image, v);
    }
    visited += v;
  });
  lastVisited_ = visited;
}

void Compositor::compositeRays(const std::vector<uint32_t>& rays, Image& image, int threads) const {
  MemoryStage stage("composite");
  SEED_CHECK_EQ(image.width, cache_.view().width());
  SEED_CHECK_EQ(image.height, cache_.view().height());
  std::atomic<int64_t> visited{0};
  parallelFor(int64_t(rays.size()), threads, 1024, [&](int64_t b, int64_t e) {
    int64_t v = 0;
    if (simd_) {
      visited += simdRays(rays.data(), b, e, image);
      return;
    }
    if (mode_ == RenderMode::Mip) {
      for (int64_t i = b; i < e; ++i) image.pixels[rays[i]] = mipRay(rays[i]);
    } else {
      shadeRays(rays.data(), b, e, image, v);
    }
    visited += v;
  });
  lastVisited_ = visited;
}

}  // namespace seed
