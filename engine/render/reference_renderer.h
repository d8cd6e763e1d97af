// SPDX-License-Identifier: MIT
#pragma once
// The oracle: a plain front-to-back ray caster with no cache and no quantization. Float
// everywhere, continuous transfer functions, Phong per sample, opacity corrected for the step,
// early termination at Sampling::earlyTermination. Same rays and sample positions as the cache.
#include <vector>

#include "engine/base/progress.h"
#include "engine/io/image.h"
#include "engine/render/camera.h"
#include "engine/render/matte.h"
#include "engine/render/render_settings.h"
#include "engine/render/sampler.h"
#include "engine/render/transfer_function.h"

namespace seed {

// Quantization applied by the reference for accuracy studies (0 = float): value to 2^bits levels
// over the volume's range, diffuse/specular to 2^bits levels over [0,1], seed distances to
// maxDistanceMm / (2^bits - 2) steps, the shading normal to an octahedral code of `normalBits`
// per axis (normal_codec.h, in the view frame). The cache stores value 8, normal 8 (a 16-bit
// code, shading from it in float) and distance 8 bits; illuminationBits emulates the former
// layout (8-bit diffuse and specular per light). halfShading rounds the summed shading terms
// (ka + kd * diffuse, ks * specular, per channel) to IEEE half, as the cache's shading table does.
struct Quantization {
  int valueBits = 0;
  int illuminationBits = 0;
  int normalBits = 0;
  int distanceBits = 0;
  bool halfShading = false;
  // Perspective views: the float path shades with each ray's own direction to the eye (the half
  // vector, the two-sided flip) instead of the view's one toward-eye direction, which is what the
  // cache's per-code table needs and what the reference does otherwise. For measuring that
  // approximation (the accuracy study); orthographic rays all have the view's direction.
  bool eyePerRay = false;
  float maxDistanceMm = 12.0f;
  bool operator==(const Quantization&) const = default;
};

// Bit-identical for any thread count. Cancel via progress leaves a partial image.
Image renderReference(const Sampler& sampler, const ViewGeometry& view, const Sampling& sampling,
                      const Shading& shading, const MapSettings& maps, RenderMode mode = RenderMode::Composite,
                      int threads = 0, Progress* progress = nullptr, const Quantization& quantization = {});

}  // namespace seed
