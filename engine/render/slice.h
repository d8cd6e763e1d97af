// SPDX-License-Identifier: MIT
#pragma once
// The picker's slice plane: orthogonal to the rendering's view direction at a chosen depth
// through the volume. Sampling it gives the data image drawn on the plane; a point on it gives a
// seed position. All positions in the volume frame (mm) unless named otherwise.
#include <glm/glm.hpp>
#include <vector>

#include "engine/render/camera.h"
#include "engine/render/sampler.h"

namespace seed {

struct SlicePlane {
  float depth = 0.5f;  // 0 = nearest to the eye, 1 = farthest point of the volume box
  bool operator==(const SlicePlane&) const = default;
};

struct SliceGeometry {
  glm::vec3 centerMm{0.0f};        // the plane's point on the view axis
  glm::vec3 normalMm{0.0f};        // toward the eye
  glm::vec3 uMm{0.0f}, vMm{0.0f};  // in-plane unit axes (the view's right and up)
  float halfExtentMm = 1;          // half side of the square that covers the box's projection
};
// depth is clamped to [0, 1] and runs linearly along -towardEye between the box corners nearest
// to and farthest from the eye; the square is centred on the view axis (the box centre's line).
SliceGeometry sliceGeometry(const ViewGeometry& view, const SlicePlane& plane);

// A width x height grey image of the data on the plane (values over the volume's range, 0..1),
// NaN-free; texels outside the volume box are 0 with alpha 0 (vec2: value, inside). Row 0 is
// the top (t = 0); texel (x, y) is sampled at st = ((x + 0.5) / width, (y + 0.5) / height).
std::vector<glm::vec2> sampleSlice(const Sampler& sampler, const SliceGeometry& slice, int width, int height);

// Point on the plane at texture coordinates (s, t) in [0,1]^2 (t = 0 at the top), and its
// continuous voxel index. `inside` false when that point lies outside the volume box.
struct SlicePick {
  glm::vec3 pointMm{0.0f};
  glm::vec3 voxel{0.0f};
  bool inside = false;
};
SlicePick pickOnSlice(const SliceGeometry& slice, const VolumeGeometry& volume, glm::vec2 st);

// Texture coordinates (s, t) where the ray through image position `pixel` of `view` meets the
// plane; pixel in ViewGeometry::project's units (y down, pixel (x, y)'s centre at x+0.5, y+0.5).
// May fall outside [0,1]^2. Exact for both projections because the plane is orthogonal to the
// view axis. A perspective plane behind the eye still gives the line's intersection.
glm::vec2 sliceTexCoordAtPixel(const ViewGeometry& view, const SliceGeometry& slice, glm::vec2 pixel);

// Signed distance of a point from the plane (positive toward the eye): colours the isosurface
// white away from the slice and red where the slice cuts it.
inline float distanceFromSlice(const SliceGeometry& s, glm::vec3 pMm) { return glm::dot(pMm - s.centerMm, s.normalMm); }

}  // namespace seed
