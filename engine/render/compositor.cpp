// SPDX-License-Identifier: MIT
#include "engine/render/compositor.h"

#include <algorithm>
#include <atomic>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"

namespace seed {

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
  SEED_CHECK_EQ(int(shading.lights.size()), cache.lightCount());
  SEED_CHECK_GE(cache.lightCount(), 1);
  for (const Light& l : shading.lights) lightColor_.push_back(l.color * (l.intensity / 255.0f));
  matte_ = anySeedActive(maps.seeds);
  SEED_CHECK_LE(int(maps.seedlings.size()), cache.channels().seedlings);
  for (int i = 0; i < int(maps.seedlings.size()); ++i) {
    const SeedlingMatte& sm = maps.seedlings[i];
    if (!sm.enabled) continue;
    SeedlingLut lut;
    lut.channel = i;
    const float r = std::min(sm.radiusMm, cache.channels().maxDistanceMm);
    for (int c = 0; c < 256; ++c) {
      const float beta = c == 255 ? 0.0f : matteBeta(c * cache.distanceScale(), r);
      lut.matte[c] = std::clamp(sm.mn + (sm.mx - sm.mn) * beta, 0.0f, 1.0f);
      lut.tint[c] = std::clamp(sm.tintStrength, 0.0f, 1.0f) * beta;
    }
    lut.tintColor = V4{sm.tint.r, sm.tint.g, sm.tint.b, 0.0f};
    seedlingLuts_.push_back(lut);
  }
  const Material& m = shading.material;
  const float* lut[3] = {luts_.r, luts_.g, luts_.b};
  for (int c = 0; c < 256; ++c) {
    Entry& e = entries_[c];
    for (int ch = 0; ch < 3; ++ch) {
      e.ambient[ch] = lut[ch][c] * m.ambient;
      e.diffuse[ch] = lut[ch][c] * m.diffuse * lightColor_[0][ch];
    }
    e.ambient[3] = 1.0f;
    e.diffuse[3] = 0.0f;
    alpha_[c] = luts_.a[c];
  }
  for (int ch = 0; ch < 3; ++ch) specular0_[ch] = m.specular * lightColor_[0][ch];
  specular0_[3] = 0.0f;
}

// The hot loop: one specialisation per (matte, gradient factor, single light) so the common
// case carries no branches for features it does not use. Front to back in transmittance form.
template <bool kMatte, bool kSeedling, bool kGradient, bool kOneLight>
glm::vec4 Compositor::compositeRay(int64_t r, int64_t& visited) const noexcept {
  const SampleCache::RaySpan rec = cache_.ray(r);
  const glm::vec3 bg = shading_.background;
  if (rec.runCount == 0) return glm::vec4(bg, 0.0f);
  const CacheRun* run = cache_.runs().data() + rec.firstRun;
  const CacheRun* runEnd = run + rec.runCount;
  const uint8_t* val = cache_.values();
  const uint8_t* grad = cache_.gradients();
  const uint8_t* dif0 = cache_.diffuse(0);
  const uint8_t* spe0 = cache_.specular(0);
  const float stopAt = cache_.sampling().earlyTermination;

  Ray ray;  // sample positions are needed only for mattes
  if constexpr (kMatte) {
    const int w = cache_.view().width();
    ray = cache_.view().ray(int(r % w), int(r / w));
  }
  const float step = cache_.stepMm();
  const glm::vec3 toEye = cache_.view().towardEyeMm();
  const glm::vec3 spacing = cache_.spacingMm();
  const V4 spec = specular0_;

  V4 acc = {0, 0, 0, 0};  // premultiplied colour; lane 3 is the accumulated opacity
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
      const float w = (1.0f - acc[3]) * alpha;
      V4 c;
      if constexpr (kOneLight) {
        const Entry& e = entries_[code];
        c = e.ambient + e.diffuse * float(dif0[s]) + spec * float(spe0[s]);
      } else {
        c = shadeAllLights(V4{luts_.r[code], luts_.g[code], luts_.b[code], 0.0f}, s);
      }
      if constexpr (kSeedling) {
        if (tintWeight > 0.0f) c = c + tintWeight * (tinted(*tintLut, s) - c);
      }
      acc += w * c;
      if (acc[3] >= stopAt) {
        visited -= int64_t(end - s - 1);
        break;
      }
    }
    if (acc[3] >= stopAt) break;
  }
  const float t = 1.0f - acc[3];
  return glm::vec4(acc[0] + t * bg.r, acc[1] + t * bg.g, acc[2] + t * bg.b, acc[3]);
}

glm::vec4 Compositor::shadeRay(int64_t r, int64_t& visited) const noexcept {
  const bool one = cache_.lightCount() == 1;
  const bool grad = luts_.useGradient;
  const bool sl = !seedlingLuts_.empty();
  // Dispatch to the 16 specialisations of compositeRay.
#define SEED_DISPATCH(M, S)                                                                                        \
  if (grad) return one ? compositeRay<M, S, true, true>(r, visited) : compositeRay<M, S, true, false>(r, visited); \
  return one ? compositeRay<M, S, false, true>(r, visited) : compositeRay<M, S, false, false>(r, visited);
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

float Compositor::seedlingMatte(uint64_t s, float& tintWeight, const SeedlingLut*& tintLut) const noexcept {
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

// The shaded colour of sample s had its transfer-function colour been the seedling's tint.
Compositor::V4 Compositor::tinted(const SeedlingLut& lut, uint64_t s) const noexcept {
  return shadeAllLights(lut.tintColor, s);
}

// Phong over every light for colour rgb at sample s; the fourth lane is 1 (opacity weight).
Compositor::V4 Compositor::shadeAllLights(V4 rgb, uint64_t s) const noexcept {
  const Material& m = shading_.material;
  V4 dsum = {0, 0, 0, 0}, ssum = {0, 0, 0, 0};
  for (int l = 0; l < cache_.lightCount(); ++l) {
    const V4 lc = {lightColor_[l].r, lightColor_[l].g, lightColor_[l].b, 0.0f};
    dsum += lc * float(cache_.diffuse(l)[s]);
    ssum += lc * float(cache_.specular(l)[s]);
  }
  V4 c = rgb * (m.ambient + m.diffuse * dsum) + m.specular * ssum;
  c[3] = 1.0f;
  return c;
}

glm::vec4 Compositor::mipRay(int64_t r) const noexcept {
  const SampleCache::RaySpan rec = cache_.ray(r);
  const uint64_t b = rec.firstSample, e = rec.endSample;
  if (b == e) return glm::vec4(shading_.background, 0.0f);
  const uint8_t* val = cache_.values();
  uint8_t mx = 0;
  for (uint64_t s = b; s < e; ++s) mx = std::max(mx, val[s]);
  const float gray = cache_.valueScale() > 0 ? mx / 255.0f : 1.0f;
  return glm::vec4(gray, gray, gray, 1.0f);
}

void Compositor::compositeAll(Image& image, int threads) const {
  MemoryStage stage("composite");
  const ViewGeometry& view = cache_.view();
  if (image.width != view.width() || image.height != view.height()) image = Image(view.width(), view.height());
  std::atomic<int64_t> visited{0};
  parallelFor(view.rayCount(), threads, 2048, [&](int64_t b, int64_t e) {
    int64_t v = 0;
    for (int64_t r = b; r < e; ++r) image.pixels[r] = mode_ == RenderMode::Mip ? mipRay(r) : shadeRay(r, v);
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
    for (int64_t i = b; i < e; ++i) {
      const uint32_t r = rays[i];
      image.pixels[r] = mode_ == RenderMode::Mip ? mipRay(r) : shadeRay(r, v);
    }
    visited += v;
  });
  lastVisited_ = visited;
}

}  // namespace seed
