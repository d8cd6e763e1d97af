// SPDX-License-Identifier: MIT
#include "engine/render/compositor.h"

#include <algorithm>
#include <atomic>

#include <cpuid.h>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/render/compositor_loop.h"
#include "engine/render/compositor_simd.h"

namespace seed {
namespace {
// Off: on the CPUs measured (docs/benchmarks.md) the loop is bound by its table loads, and a
// gather costs about one load per lane, so SIMD across rays ran 1.6-4x slower than the scalar
// loop (which is 4-wide across the colour channels). `bench` times both in every run.
std::atomic<bool> simdEnabled{false};
std::atomic<bool> halfEnabled{true};
// AVX2 (with the OS saving its registers: __builtin_cpu_supports checks that) and F16C (CPUID
// leaf 1, ECX bit 29), asked once.
bool cpuRunsHalfLoop() {
  static const bool runs = [] {
    unsigned a = 0, b = 0, c = 0, d = 0;
    return __builtin_cpu_supports("avx2") && __get_cpuid(1, &a, &b, &c, &d) && (c & bit_F16C);
  }();
  return runs;
}
}  // namespace

void Compositor::enableSimd(bool on) { simdEnabled = on; }
void Compositor::enableHalfShading(bool on) { halfEnabled = on; }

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
  half_ = shade_ && halfEnabled && cpuRunsHalfLoop();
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

namespace {
// The float shading table: CPUs without AVX2 and F16C (compositor_f16c.cpp has the half one).
struct FloatShade {
  const ShadingLut::Entry* entries;
  explicit FloatShade(const ShadingLut& lut) : entries(lut.entries.data()) {}
  [[gnu::always_inline]] void operator()(uint16_t code, Compositor::V4& scale, Compositor::V4& add) const noexcept {
    scale = entries[code].scale;
    add = entries[code].add;
  }
};
}  // namespace

void Compositor::shadeRays(const uint32_t* rays, int64_t b, int64_t e, Image& image, int64_t& v) const noexcept {
  if (half_)
    shadeRaysHalf(rays, b, e, image, v);
  else
    shadeRaysWith<FloatShade>(rays, b, e, image, v);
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
