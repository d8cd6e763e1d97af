// SPDX-License-Identifier: MIT
// The compositor's scalar loop over the half shading table (shading_lut.h), compiled for AVX2 and
// F16C: one load and one conversion per sample fetch 1 MiB of table instead of 2 MiB, which
// stays in this machine's L2 (docs/benchmarks.md). The same loop as compositor.cpp's, the same
// arithmetic (no FMA: -ffp-contract=off, and the target has none), so the same bits.
#include <immintrin.h>

#include <algorithm>

#include "engine/render/compositor.h"
#include "engine/render/matte.h"
#include "hwy/base.h"

// From here on every function is compiled for AVX2 and F16C; only code instantiated here.
HWY_PUSH_ATTRIBUTES("avx2,f16c")
#include "engine/render/compositor_loop.h"

namespace seed {
namespace {
struct HalfShade {
  const ShadingLut::HalfEntry* entries;
  explicit HalfShade(const ShadingLut& lut) : entries(lut.halves.data()) {}
  [[gnu::always_inline]] void operator()(uint16_t code, Compositor::V4& scale, Compositor::V4& add) const noexcept {
    const __m128i h = _mm_load_si128(reinterpret_cast<const __m128i*>(entries + code));
    scale = Compositor::V4(_mm_cvtph_ps(h));
    add = Compositor::V4(_mm_cvtph_ps(_mm_unpackhi_epi64(h, h)));
  }
};
}  // namespace

void Compositor::shadeRaysHalf(const uint32_t* rays, int64_t b, int64_t e, Image& image, int64_t& v) const noexcept {
  shadeRaysWith<HalfShade>(rays, b, e, image, v);
}

}  // namespace seed
HWY_POP_ATTRIBUTES
