// SPDX-License-Identifier: MIT
#include "engine/render/slice.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/base/check.h"

namespace seed {
namespace {

glm::vec3 boxMinMm(const VolumeGeometry& g) { return -0.5f * glm::vec3(g.spacingMm); }
glm::vec3 boxMaxMm(const VolumeGeometry& g) { return (glm::vec3(g.dims) - 0.5f) * glm::vec3(g.spacingMm); }

glm::vec3 pointAt(const SliceGeometry& s, glm::vec2 st) {
  return s.centerMm + ((2.0f * st.x - 1.0f) * s.halfExtentMm) * s.uMm + ((1.0f - 2.0f * st.y) * s.halfExtentMm) * s.vMm;
}

// Where the line of `ray` meets the plane (the plane is never parallel to a view ray).
glm::vec3 meetPlane(const Ray& ray, const SliceGeometry& s) {
  const float along = glm::dot(ray.dirMm, s.normalMm);
  const float t = glm::dot(s.centerMm - ray.originMm, s.normalMm) / along;
  return ray.originMm + t * ray.dirMm;
}

}  // namespace

SliceGeometry sliceGeometry(const ViewGeometry& view, const SlicePlane& plane) {
  SliceGeometry s;
  s.normalMm = view.towardEyeMm();
  s.uMm = view.rightMm();
  s.vMm = view.upMm();
  const glm::vec3 c = view.centerMm(), lo = view.boxMinMm(), hi = view.boxMaxMm();
  float nearest = -std::numeric_limits<float>::infinity();
  float farthest = std::numeric_limits<float>::infinity();
  float extent = 0.0f;
  for (int corner = 0; corner < 8; ++corner) {
    const glm::vec3 p((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
    const glm::vec3 r = p - c;
    const float d = glm::dot(r, s.normalMm);
    nearest = std::max(nearest, d);
    farthest = std::min(farthest, d);
    extent = std::max({extent, std::fabs(glm::dot(r, s.uMm)), std::fabs(glm::dot(r, s.vMm))});
  }
  const float depth = std::isfinite(plane.depth) ? std::clamp(plane.depth, 0.0f, 1.0f) : 0.5f;
  s.centerMm = c + (nearest + (farthest - nearest) * depth) * s.normalMm;
  s.halfExtentMm = std::max(extent, 1e-6f);
  return s;
}

std::vector<glm::vec2> sampleSlice(const Sampler& sampler, const SliceGeometry& slice, int width, int height) {
  SEED_CHECK(width >= 1 && height >= 1);
  const VolumeGeometry& g = sampler.volume().geometry();
  const glm::vec3 spacing(g.spacingMm), lo = boxMinMm(g), hi = boxMaxMm(g);
  const float minV = sampler.minValue(), range = sampler.maxValue() - sampler.minValue();
  const float scale = range > 0.0f ? 1.0f / range : 0.0f;
  std::vector<glm::vec2> texels(size_t(width) * height, glm::vec2(0.0f));
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const glm::vec3 p = pointAt(slice, {(x + 0.5f) / width, (y + 0.5f) / height});
      if (!glm::all(glm::greaterThanEqual(p, lo)) || !glm::all(glm::lessThanEqual(p, hi))) continue;
      const float v = (sampler.value(p / spacing) - minV) * scale;
      texels[size_t(y) * width + x] = {std::clamp(v, 0.0f, 1.0f), 1.0f};
    }
  return texels;
}

SlicePick pickOnSlice(const SliceGeometry& slice, const VolumeGeometry& volume, glm::vec2 st) {
  SlicePick pick;
  pick.pointMm = pointAt(slice, st);
  pick.voxel = pick.pointMm / glm::vec3(volume.spacingMm);
  // A little slack so that a point computed on a box face counts as inside.
  const glm::vec3 slack(1e-4f);
  pick.inside = glm::all(glm::greaterThanEqual(pick.voxel, glm::vec3(-0.5f) - slack)) &&
                glm::all(glm::lessThanEqual(pick.voxel, glm::vec3(volume.dims) - 0.5f + slack));
  return pick;
}

glm::vec2 sliceTexCoordAtPixel(const ViewGeometry& view, const SliceGeometry& slice, glm::vec2 pixel) {
  // The plane is orthogonal to the view axis, so the point hit is affine in the pixel position
  // for both projections: three rays fix it (ray(x, y) is defined for any x, y).
  // pixel-centre rays: far apart, so rounding is not amplified across the image.
  const int xs = std::max(1, view.width() - 1), ys = std::max(1, view.height() - 1);
  const glm::vec3 p00 = meetPlane(view.ray(0, 0), slice);
  const glm::vec3 dx = (meetPlane(view.ray(xs, 0), slice) - p00) / float(xs);
  const glm::vec3 dy = (meetPlane(view.ray(0, ys), slice) - p00) / float(ys);
  const glm::vec3 p = p00 + (pixel.x - 0.5f) * dx + (pixel.y - 0.5f) * dy;
  const glm::vec3 r = p - slice.centerMm;
  const float inv = 0.5f / slice.halfExtentMm;
  return {0.5f + glm::dot(r, slice.uMm) * inv, 0.5f - glm::dot(r, slice.vMm) * inv};
}

}  // namespace seed
