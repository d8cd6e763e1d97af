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
#include <vector>

#include "engine/render/render_settings.h"

namespace seed {

struct ShadingLut {
  typedef float V4 __attribute__((vector_size(16)));
  struct alignas(32) Entry {
    V4 scale, add;
  };
  std::vector<Entry> entries;  // kNormalCodes (2 MiB)
  // When every entry's scale and add are gray (white lights): (scale, add) per code, 512 KiB, for
  // the SIMD compositor (compositor_simd.h); empty otherwise.
  std::vector<float> gray;
  std::vector<Light> lights;  // what it was baked for
  Material material;
  bool bakedFor(const Shading& s) const { return lights == s.lights && material == s.material; }
};

// About 1 ms per light on 2 threads; bit-identical for any thread count (0 = all cores).
ShadingLut bakeShadingLut(const Shading& shading, int threads = 0);

}  // namespace seed
