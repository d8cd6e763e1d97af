// SPDX-License-Identifier: MIT
#include "engine/render/reference_renderer.h"

#include <algorithm>
#include <cmath>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/render/normal_codec.h"
#include "engine/render/shading_lut.h"

namespace seed {

Image renderReference(const Sampler& sampler, const ViewGeometry& view, const Sampling& sampling,
                      const Shading& shading, const MapSettings& maps, RenderMode mode, int threads, Progress* progress,
                      const Quantization& q) {
  MemoryStage stage("reference render");
  Image image(view.width(), view.height());
  const glm::vec3 spacing = sampler.spacingMm();
  const glm::vec3 invSpacing = 1.0f / spacing;
  const float step = stepMm(sampling, spacing);
  const float stepOverUnit = sampling.stepVoxels;
  const glm::vec3 toEye = view.towardEyeMm();
  const bool matte = anySeedActive(maps.seeds);
  const float range = sampler.maxValue() - sampler.minValue();
  const float zeroGradient = 1e-6f * std::max(range, 1e-30f) / std::min({spacing.x, spacing.y, spacing.z});
  std::vector<glm::vec3> toLight;
  for (const Light& l : shading.lights) toLight.push_back(glm::normalize(view.volumeFromView(l.directionView)));
  const Material& mat = shading.material;
  const float term = sampling.earlyTermination;
  // Optional quantization (accuracy studies): rounding to `levels - 1` steps.
  auto roundTo = [](float x, float lo, float scale, int bits) {
    if (bits <= 0 || !(scale > 0.0f)) return x;
    const float levels = float((1 << bits) - 1);
    return lo + std::round(std::clamp((x - lo) / scale, 0.0f, 1.0f) * levels) / levels * scale;
  };
  const float distanceQuantum = q.distanceBits > 0 ? q.maxDistanceMm / float((1 << q.distanceBits) - 2) : 0.0f;
  std::atomic<int64_t> rowsDone{0};

  parallelFor(view.height(), threads, 1, [&](int64_t y0, int64_t y1) {
    for (int y = int(y0); y < y1; ++y) {
      if (cancelled(progress)) return;
      for (int x = 0; x < view.width(); ++x) {
        const Ray ray = view.ray(x, y);
        const glm::vec3 eye = q.eyePerRay ? -glm::normalize(ray.dirMm) : toEye;
        const int n = sampleCount(ray, step);
        glm::vec3 c(0.0f);
        float a = 0.0f;
        float maxValue = -INFINITY;
        for (int k = 0; k < n; ++k) {
          const glm::vec3 p = ray.originMm + ray.dirMm * (ray.tNear + (k + 0.5f) * step);
          float v;
          glm::vec3 g;
          sampler.sample(p * invSpacing, v, g);
          if (sampling.transparent.contains(v)) continue;
          v = roundTo(v, sampler.minValue(), range, q.valueBits);
          if (mode == RenderMode::Mip) {
            maxValue = std::max(maxValue, v);
            continue;
          }
          float alpha = correctOpacity(evalOpacity(maps.transfer, v), stepOverUnit);
          if (maps.transfer.usesGradient()) alpha *= evalGradientFactor(maps.transfer, glm::length(g));
          if (matte) alpha *= evalMatte(maps.seeds, spacing, p, toEye, -1.0f, distanceQuantum);
          if (!(alpha > 0.0f)) continue;
          const glm::vec3 normal = shadingNormal(g, eye, zeroGradient);
          // Emulated normal codes (the cache's): -g in the view frame turned toward the viewer,
          // encoded, decoded, shaded in the view frame (the eye at +z).
          glm::vec3 codedNormal(0.0f, 0.0f, 1.0f);
          if (q.normalBits > 0) {
            glm::vec3 nv = -glm::vec3(glm::dot(g, view.rightMm()), glm::dot(g, view.upMm()), glm::dot(g, toEye));
            if (nv.z < 0.0f) nv = -nv;
            const uint32_t code =
                glm::length(g) > zeroGradient ? encodeNormal(nv, q.normalBits) : zeroGradientCode(q.normalBits);
            codedNormal = decodeFacingNormal(code, q.normalBits);
          }
          glm::vec3 diffuse(0.0f), specular(0.0f);
          for (size_t l = 0; l < toLight.size(); ++l) {
            float d, s;
            if (q.normalBits > 0) {
              phongTerms(codedNormal, glm::normalize(shading.lights[l].directionView), glm::vec3(0.0f, 0.0f, 1.0f),
                         mat.shininess, d, s);
            } else {
              phongTerms(normal, toLight[l], eye, mat.shininess, d, s);
            }
            d = roundTo(d, 0.0f, 1.0f, q.illuminationBits);
            s = roundTo(s, 0.0f, 1.0f, q.illuminationBits);
            const glm::vec3 lc = shading.lights[l].color * shading.lights[l].intensity;
            diffuse += lc * d;
            specular += lc * s;
          }
          const glm::vec3 rgb = evalColor(maps.transfer, v);
          glm::vec3 scale = mat.ambient + mat.diffuse * diffuse, add = mat.specular * specular;
          if (q.halfShading)
            for (int i = 0; i < 3; ++i) {
              scale[i] = halfToFloat(floatToHalf(scale[i]));
              add[i] = halfToFloat(floatToHalf(add[i]));
            }
          const glm::vec3 shaded = rgb * scale + add;
          c += (1.0f - a) * alpha * shaded;
          a += (1.0f - a) * alpha;
          if (a >= term) break;
        }
        glm::vec4& out = image.at(x, y);
        if (mode == RenderMode::Mip) {
          if (maxValue == -INFINITY) {
            out = glm::vec4(shading.background, 0.0f);
          } else {
            const float gray = range > 0 ? (maxValue - sampler.minValue()) / range : 1.0f;
            out = glm::vec4(glm::vec3(std::clamp(gray, 0.0f, 1.0f)), 1.0f);
          }
        } else {
          out = glm::vec4(c + (1.0f - a) * shading.background, a);
        }
      }
      reportProgress(progress, double(rowsDone.fetch_add(1) + 1) / view.height());
    }
  });
  return image;
}

}  // namespace seed
