// SPDX-License-Identifier: MIT
#pragma once
// Shading per normal code (normal_codec.h), every light summed: the colour of a sample with
// transfer-function colour rgb and normal code n is (r, g, b, 1) * scale[n] + add[n], where
//   scale = ka + kd * sum(light colour * intensity * |n.l|), 1 in the fourth lane,
//   add   = ks * sum(light colour * intensity * |n.h|^shininess), 0 in the fourth lane.
// Normals are in the view frame, the eye toward +z: lights (fixed to the camera) and the eye
// direction are the same for every view, so one table serves any cache. Exact for both
// projections: the reference, too, shades with the view's one toward-eye direction (viewer at
// infinity for the half vector and the two-sided flip), also in perspective.
#include <cstdint>
#include <vector>

#include "engine/render/render_settings.h"

namespace seed {

// Every entry is rounded to IEEE half precision (11 significant bits: at most 2.5e-4 off for the
// usual scale <= 1, a sixteenth of the display's 1/255 step; magnitudes clamp at 65504), and the
// table is kept twice: as floats (what CPUs without F16C and the SIMD loop read) and as halves,
// 16 B an entry, 1 MiB: the compositor's default loop reads those on CPUs with AVX2 and F16C
// (compositor_f16c.cpp). Both hold the same numbers, so both loops give the same image bit for
// bit; the half table's smaller footprint stays in L2 (ch2 re-composite 9% faster, translucent).
struct ShadingLut {
  typedef float V4 __attribute__((vector_size(16)));
  struct alignas(32) Entry {
    V4 scale, add;
  };
  struct alignas(16) HalfEntry {
    uint16_t scale[4], add[4];  // IEEE binary16 bits, lanes as Entry
  };
  std::vector<Entry> entries;     // kNormalCodes (2 MiB)
  std::vector<HalfEntry> halves;  // kNormalCodes (1 MiB), the same values
  // When every entry's scale and add are gray (white lights): (scale, add) per code, 512 KiB, for
  // the SIMD compositor (compositor_simd.h); empty otherwise.
  std::vector<float> gray;
  std::vector<Light> lights;  // what it was baked for
  Material material;
  bool bakedFor(const Shading& s) const { return lights == s.lights && material == s.material; }
};

// IEEE binary16 from float, rounded to nearest even; beyond the largest finite half (65504) it
// clamps to it (the table's use: a saturated colour), NaN stays NaN. halfToFloat is exact.
uint16_t floatToHalf(float f) noexcept;
float halfToFloat(uint16_t h) noexcept;

// About 1 ms per light on 2 threads; bit-identical for any thread count (0 = all cores).
ShadingLut bakeShadingLut(const Shading& shading, int threads = 0);

}  // namespace seed
