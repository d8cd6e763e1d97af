// SPDX-License-Identifier: MIT
#pragma once
// Re-renders an image from a SampleCache after any transfer-function, matte or shading change
// (lights, their count, directions and colours, material, shininess): small LUTs baked per
// change, then front-to-back compositing of the stored samples in transmittance form with early
// termination. Whole image or a list of dirty rays; bit-identical for any thread count, and the
// SIMD path (compositor_simd.h: no matte, no seedling) is bit-identical to the scalar one.
#include <cstdint>
#include <memory>
#include <vector>

#include "engine/io/image.h"
#include "engine/render/render_settings.h"
#include "engine/render/sample_cache.h"

namespace seed {

// Per-change tables (a few KiB, stay in L1): value code -> premultiplied-ready rgb and
// step-corrected opacity; gradient code -> opacity factor.
struct CompositeLuts {
  float r[256], g[256], b[256], a[256];
  float gradientFactor[256];
  bool useGradient = false;
};
CompositeLuts bakeLuts(const SampleCache& cache, const TransferFunction& tf);

class Compositor {
 public:
  // Prepares LUTs for the given maps: 256-entry TF tables (microseconds); the 64K-entry shading
  // table comes from the cache's memo (SampleCache::shadingLut), baked only when shading changed.
  Compositor(const SampleCache& cache, const Shading& shading, const MapSettings& maps,
             RenderMode mode = RenderMode::Composite);
  // Every ray into `image` (resized to the view).
  void compositeAll(Image& image, int threads = 0) const;
  // Only the listed ray indices (y * width + x); image must already have the view's size.
  void compositeRays(const std::vector<uint32_t>& rays, Image& image, int threads = 0) const;
  // Samples visited in the last call (for statistics; summed across threads).
  int64_t lastSamplesVisited() const { return lastVisited_; }
  // True when this compositor's rays go through the SIMD loop.
  bool simd() const { return simd_; }
  // Process-wide switch (benchmarks and tests compare both paths in one run); off by default.
  static void enableSimd(bool on);
  // True when the scalar loop reads the half shading table (shading_lut.h): a CPU with AVX2 and
  // F16C, unless switched off (process-wide; tests and `bench` compare both tables, which give
  // the same image bit for bit).
  bool halfShading() const { return half_; }
  static void enableHalfShading(bool on);

  typedef float V4 __attribute__((vector_size(16)));

 private:
  // The per-ray loop (compositor_loop.h), over a shading-table fetch (Shade).
  template <class Shade, bool kMatte, bool kSeedling, bool kGradient>
  glm::vec4 compositeRay(const Shade& shade, int64_t ray, const SampleCache::RaySpan& span,
                         int64_t& visited) const noexcept;
  template <class Shade>
  glm::vec4 shadeRay(const Shade& shade, int64_t ray, const SampleCache::RaySpan& span,
                     int64_t& visited) const noexcept;
  // Rays [b, e) of `rays` (null: ray indices b..e-1) through the scalar loop, into image: the
  // half table's (shadeRaysHalf, compositor_f16c.cpp) where half_, else the float table's.
  void shadeRays(const uint32_t* rays, int64_t b, int64_t e, Image& image, int64_t& visited) const noexcept;
  template <class Shade>
  void shadeRaysWith(const uint32_t* rays, int64_t b, int64_t e, Image& image, int64_t& visited) const noexcept;
  void shadeRaysHalf(const uint32_t* rays, int64_t b, int64_t e, Image& image, int64_t& visited) const noexcept;
  glm::vec4 mipRay(int64_t ray) const noexcept;
  // Rays [b, e) of `rays` (null: ray indices b..e-1) through the SIMD loop; returns samples visited.
  int64_t simdRays(const uint32_t* rays, int64_t b, int64_t e, Image& image) const;
  const SampleCache& cache_;
  Shading shading_;
  MapSettings maps_;
  RenderMode mode_;
  CompositeLuts luts_;
  std::shared_ptr<const ShadingLut> shade_;  // null for MIP
  V4 rgb_[256];                              // TF colour per value code, 1 in the fourth lane
  float alpha_[256];                         // step-corrected opacity per value code
  bool matte_ = false;
  bool simd_ = false;
  bool half_ = false;
  // Seedling mattes: per enabled seedling, distance code -> matte and tint weight.
  struct SeedlingLut {
    int channel;
    float matte[256];
    float tint[256];
    float mipTint[256];  // MIP: the seedling tinted where the brightest sample lies on it
    V4 tintColor;        // tint rgb, 1
  };
  std::vector<SeedlingLut> seedlingLuts_;
  template <class Shade>
  float seedlingMatte(uint64_t sample, float& tintWeight, const SeedlingLut*& tintLut) const noexcept;
  mutable int64_t lastVisited_ = 0;
};

}  // namespace seed
