// SPDX-License-Identifier: MIT
#pragma once
// Re-renders an image from a SampleCache after any transfer-function, matte or light-colour
// change: small LUTs baked per change, then front-to-back compositing of the stored samples with
// early termination. Whole image or a list of dirty rays; bit-identical for any thread count.
#include <cstdint>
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
  // Prepares LUTs and per-light colour terms for the given maps. Cheap (microseconds).
  Compositor(const SampleCache& cache, const Shading& shading, const MapSettings& maps,
             RenderMode mode = RenderMode::Composite);
  // Every ray into `image` (resized to the view).
  void compositeAll(Image& image, int threads = 0) const;
  // Only the listed ray indices (y * width + x); image must already have the view's size.
  void compositeRays(const std::vector<uint32_t>& rays, Image& image, int threads = 0) const;
  // Samples visited in the last call (for statistics; summed across threads).
  int64_t lastSamplesVisited() const { return lastVisited_; }

  // Per value code, shading folded in: colour = ambient + diffuse * D + specular * S, as four
  // lanes (r, g, b, 1) so the fourth lane of the accumulated colour is the opacity.
  typedef float V4 __attribute__((vector_size(16)));
  struct alignas(32) Entry {
    V4 ambient;  // rgb * ka, and 1 in the fourth lane
    V4 diffuse;  // rgb * kd * light colour / 255 (first light), 0 in the fourth lane
  };

 private:
  template <bool kMatte, bool kSeedling, bool kGradient, bool kOneLight>
  glm::vec4 compositeRay(int64_t ray, int64_t& visited) const noexcept;
  glm::vec4 shadeRay(int64_t ray, int64_t& visited) const noexcept;
  glm::vec4 mipRay(int64_t ray) const noexcept;
  const SampleCache& cache_;
  Shading shading_;
  MapSettings maps_;
  RenderMode mode_;
  CompositeLuts luts_;
  std::vector<glm::vec3> lightColor_;  // color * intensity / 255 per light
  Entry entries_[256];
  float alpha_[256];          // step-corrected opacity per value code
  V4 specular0_{0, 0, 0, 0};  // ks * first light colour / 255
  bool matte_ = false;
  // Seedling mattes: per enabled seedling, distance code -> matte and tint weight.
  struct SeedlingLut {
    int channel;
    float matte[256];
    float tint[256];
    V4 tintColor;  // tint rgb, 0
  };
  std::vector<SeedlingLut> seedlingLuts_;
  float seedlingMatte(uint64_t sample, float& tintWeight, const SeedlingLut*& tintLut) const noexcept;
  V4 tinted(const SeedlingLut& lut, uint64_t sample) const noexcept;
  V4 shadeAllLights(V4 rgb, uint64_t sample) const noexcept;
  mutable int64_t lastVisited_ = 0;
};

}  // namespace seed
