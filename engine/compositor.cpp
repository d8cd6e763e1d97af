// SPDX-License-Identifier: MIT
#include "engine/compositor.h"

#include <algorithm>
#include <atomic>

#include "engine/parallel.h"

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

Compositor::Compositor(const SampleCache& cache, const Shading& shading, const MapSettings& maps,
                       RenderMode mode)
    : cache_(cache), shading_(shading), maps_(maps), mode_(mode), luts_(bakeLuts(cache, maps.transfer)) {
  SEED_CHECK_EQ(int(shading.lights.size()), cache.lightCount());
  for (const Light& l : shading.lights) lightColor_.push_back(l.color * (l.intensity / 255.0f));
  matte_ = anySeedActive(maps.seeds);
}

glm::vec4 Compositor::compositeRay(int64_t r, int64_t& visited) const noexcept {
  const auto& rays = cache_.rays();
  const SampleCache::RayRecord& rec = rays[r];
  const glm::vec3 bg = shading_.background;
  if (rec.runCount == 0) return glm::vec4(bg, 0.0f);
  const CacheRun* run = cache_.runs().data() + rec.firstRun;
  const CacheRun* runEnd = run + rec.runCount;
  const uint8_t* val = cache_.values();
  const uint8_t* grad = cache_.gradients();
  const int lights = cache_.lightCount();
  const uint8_t* dif0 = cache_.diffuse(0);
  const uint8_t* spe0 = cache_.specular(0);
  const Material& m = shading_.material;
  const float term = cache_.sampling().earlyTermination;
  const glm::vec3 lc0 = lightColor_[0];

  // Sample positions are needed only for mattes.
  Ray ray;
  if (matte_) {
    const int w = cache_.view().width();
    ray = cache_.view().ray(int(r % w), int(r / w));
  }
  const float step = cache_.stepMm();
  const glm::vec3 toEye = cache_.view().towardEyeMm();
  const glm::vec3 spacing = cache_.spacingMm();

  float cr = 0, cg = 0, cb = 0, a = 0;
  uint64_t s = rec.firstSample;
  int64_t k = 0;
  int64_t seen = 0;
  for (; run != runEnd; ++run) {
    k += run->skip;
    const uint64_t end = s + run->count;
    for (; s < end; ++s, ++k) {
      const uint8_t code = val[s];
      float alpha = luts_.a[code];
      ++seen;
      if (alpha <= 0.0f) continue;
      if (luts_.useGradient) alpha *= luts_.gradientFactor[grad[s]];
      if (matte_) {
        const glm::vec3 p = ray.originMm + ray.dirMm * (rec.tNear + (float(k) + 0.5f) * step);
        alpha *= evalMatte(maps_.seeds, spacing, p, toEye);
        if (alpha <= 0.0f) continue;
      }
      float dr = lc0.r * dif0[s], dg = lc0.g * dif0[s], db = lc0.b * dif0[s];
      float sr = lc0.r * spe0[s], sg = lc0.g * spe0[s], sb = lc0.b * spe0[s];
      for (int l = 1; l < lights; ++l) {
        const glm::vec3 lc = lightColor_[l];
        const float d = cache_.diffuse(l)[s], sp = cache_.specular(l)[s];
        dr += lc.r * d; dg += lc.g * d; db += lc.b * d;
        sr += lc.r * sp; sg += lc.g * sp; sb += lc.b * sp;
      }
      const float w = (1.0f - a) * alpha;
      cr += w * (luts_.r[code] * (m.ambient + m.diffuse * dr) + m.specular * sr);
      cg += w * (luts_.g[code] * (m.ambient + m.diffuse * dg) + m.specular * sg);
      cb += w * (luts_.b[code] * (m.ambient + m.diffuse * db) + m.specular * sb);
      a += w;
      if (a >= term) {
        visited += seen;
        return glm::vec4(cr + (1 - a) * bg.r, cg + (1 - a) * bg.g, cb + (1 - a) * bg.b, a);
      }
    }
  }
  visited += seen;
  return glm::vec4(cr + (1 - a) * bg.r, cg + (1 - a) * bg.g, cb + (1 - a) * bg.b, a);
}

glm::vec4 Compositor::mipRay(int64_t r) const noexcept {
  const auto& rays = cache_.rays();
  const uint64_t b = rays[r].firstSample, e = rays[r + 1].firstSample;
  if (b == e) return glm::vec4(shading_.background, 0.0f);
  const uint8_t* val = cache_.values();
  uint8_t mx = 0;
  for (uint64_t s = b; s < e; ++s) mx = std::max(mx, val[s]);
  const float gray = cache_.valueScale() > 0 ? mx / 255.0f : 1.0f;
  return glm::vec4(gray, gray, gray, 1.0f);
}

void Compositor::compositeAll(Image& image, int threads) const {
  const ViewGeometry& view = cache_.view();
  if (image.width != view.width() || image.height != view.height()) image = Image(view.width(), view.height());
  std::atomic<int64_t> visited{0};
  parallelFor(view.rayCount(), threads, 2048, [&](int64_t b, int64_t e) {
    int64_t v = 0;
    for (int64_t r = b; r < e; ++r)
      image.pixels[r] = mode_ == RenderMode::Mip ? mipRay(r) : compositeRay(r, v);
    visited += v;
  });
  lastVisited_ = visited;
}

void Compositor::compositeRays(const std::vector<uint32_t>& rays, Image& image, int threads) const {
  SEED_CHECK_EQ(image.width, cache_.view().width());
  SEED_CHECK_EQ(image.height, cache_.view().height());
  std::atomic<int64_t> visited{0};
  parallelFor(int64_t(rays.size()), threads, 1024, [&](int64_t b, int64_t e) {
    int64_t v = 0;
    for (int64_t i = b; i < e; ++i) {
      const uint32_t r = rays[i];
      image.pixels[r] = mode_ == RenderMode::Mip ? mipRay(r) : compositeRay(r, v);
    }
    visited += v;
  });
  lastVisited_ = visited;
}

}  // namespace seed
