// SPDX-License-Identifier: MIT
#include "engine/render/slice.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace seed {
namespace {

VolumeGeometry box(glm::ivec3 dims, glm::dvec3 spacing) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  return g;
}

std::vector<glm::vec3> boxCorners(const ViewGeometry& v) {
  std::vector<glm::vec3> c;
  for (int n = 0; n < 8; ++n)
    c.emplace_back((n & 1) ? v.boxMaxMm().x : v.boxMinMm().x, (n & 2) ? v.boxMaxMm().y : v.boxMinMm().y,
                   (n & 4) ? v.boxMaxMm().z : v.boxMinMm().z);
  return c;
}

struct PoseCase {
  float azimuthDeg, elevationDeg;
  Projection projection;
};
const PoseCase kPoses[] = {{0, 0, Projection::Orthographic},
                           {37, -21, Projection::Orthographic},
                           {200, 60, Projection::Orthographic},
                           {-75, 10, Projection::Perspective},
                           {130, -40, Projection::Perspective}};

ViewGeometry makeView(const PoseCase& pc, const VolumeGeometry& g, int w = 160, int h = 120) {
  CameraPose pose;
  pose.azimuthDeg = pc.azimuthDeg;
  pose.elevationDeg = pc.elevationDeg;
  pose.projection = pc.projection;
  pose.width = w;
  pose.height = h;
  return ViewGeometry(pose, g);
}

// Tolerances: float arithmetic on ~50 mm coordinates, 1e-4 relative.
TEST(Slice, HalfDepthCentreIsTheBoxCentre) {
  const VolumeGeometry g = box({30, 40, 50}, {0.7, 1.0, 1.3});
  for (const PoseCase& pc : kPoses) {
    const ViewGeometry view = makeView(pc, g);
    const SliceGeometry s = sliceGeometry(view, {0.5f});
    const SlicePick pick = pickOnSlice(s, g, {0.5f, 0.5f});
    EXPECT_LT(glm::length(pick.pointMm - view.centerMm()), 1e-4f) << pc.azimuthDeg;
    EXPECT_TRUE(pick.inside);
    EXPECT_LT(glm::length(pick.voxel - (glm::vec3(g.dims) - 1.0f) * 0.5f), 1e-4f);
    EXPECT_LT(glm::length(s.normalMm - view.towardEyeMm()), 1e-6f);
    EXPECT_LT(glm::length(s.uMm - view.rightMm()), 1e-6f);
    EXPECT_LT(glm::length(s.vMm - view.upMm()), 1e-6f);
  }
}

// Depth 0 touches the box corner nearest the eye, 1 the farthest, linearly in between; the
// square covers the box's projection and touches it (the half extent is tight).
TEST(Slice, DepthSpansTheBoxAndTheSquareCoversIt) {
  const VolumeGeometry g = box({20, 33, 12}, {1.0, 0.5, 2.5});
  for (const PoseCase& pc : kPoses) {
    const ViewGeometry view = makeView(pc, g);
    const std::vector<glm::vec3> corners = boxCorners(view);
    auto range = [&](float depth) {
      const SliceGeometry s = sliceGeometry(view, {depth});
      float lo = 1e30f, hi = -1e30f;
      for (glm::vec3 c : corners) {
        lo = std::min(lo, distanceFromSlice(s, c));
        hi = std::max(hi, distanceFromSlice(s, c));
      }
      return glm::vec2(lo, hi);
    };
    const glm::vec2 near = range(0.0f), far = range(1.0f), quarter = range(0.25f);
    EXPECT_NEAR(near.y, 0.0f, 1e-4f);  // every corner on or behind the plane
    EXPECT_NEAR(far.x, 0.0f, 1e-4f);   // every corner on or in front of it
    const float thickness = near.y - near.x;
    EXPECT_NEAR(quarter.y, 0.25f * thickness, 1e-4f);
    EXPECT_NEAR(range(-3.0f).y, 0.0f, 1e-4f);  // clamped
    const SliceGeometry s = sliceGeometry(view, {0.3f});
    float maxAbs = 0;
    for (glm::vec3 c : corners) {
      const glm::vec3 r = c - s.centerMm;
      const float a = std::max(std::fabs(glm::dot(r, s.uMm)), std::fabs(glm::dot(r, s.vMm)));
      EXPECT_LE(a, s.halfExtentMm * (1 + 1e-5f));
      maxAbs = std::max(maxAbs, a);
    }
    EXPECT_NEAR(maxAbs, s.halfExtentMm, 1e-4f);
  }
}

TEST(Slice, PicksLieOnThePlaneAndKnowTheBox) {
  const VolumeGeometry g = box({25, 30, 20}, {1.0, 0.8, 1.5});
  for (const PoseCase& pc : kPoses) {
    const ViewGeometry view = makeView(pc, g);
    for (float depth : {0.0f, 0.3f, 0.5f, 0.9f}) {
      const SliceGeometry s = sliceGeometry(view, {depth});
      for (float st0 : {0.0f, 0.1f, 0.5f, 0.77f, 1.0f})
        for (float st1 : {0.0f, 0.4f, 0.5f, 1.0f}) {
          const SlicePick p = pickOnSlice(s, g, {st0, st1});
          EXPECT_NEAR(distanceFromSlice(s, p.pointMm), 0.0f, 1e-4f);
          // s grows along right, t grows downward: against up.
          const glm::vec3 r = p.pointMm - s.centerMm;
          EXPECT_NEAR(glm::dot(r, s.uMm), (2 * st0 - 1) * s.halfExtentMm, 1e-4f);
          EXPECT_NEAR(glm::dot(r, s.vMm), (1 - 2 * st1) * s.halfExtentMm, 1e-4f);
          EXPECT_LT(glm::length(p.voxel * glm::vec3(g.spacingMm) - p.pointMm), 1e-4f);
          const bool inBox = glm::all(glm::greaterThanEqual(p.pointMm, view.boxMinMm() - 1e-3f)) &&
                             glm::all(glm::lessThanEqual(p.pointMm, view.boxMaxMm() + 1e-3f));
          const bool wellInside = glm::all(glm::greaterThan(p.pointMm, view.boxMinMm() + 1e-3f)) &&
                                  glm::all(glm::lessThan(p.pointMm, view.boxMaxMm() - 1e-3f));
          if (wellInside) {
            EXPECT_TRUE(p.inside);
          }
          if (!inBox) {
            EXPECT_FALSE(p.inside);
          }
        }
    }
  }
}

// What is tested: for a user's click at a fractional image position (pixel units of
// ViewGeometry::project), sliceTexCoordAtPixel -> pickOnSlice gives a point on the plane that
// projects back to the clicked position within 2e-3 pixels, for both projections, at depths
// across the box, including clicks outside the square (st outside [0,1]) and outside the box.
TEST(Slice, PickRoundTripsThroughProject) {
  const VolumeGeometry g = box({30, 40, 50}, {0.7, 1.0, 1.3});
  for (const PoseCase& pc : kPoses) {
    const ViewGeometry view = makeView(pc, g, 160, 120);
    for (float depth : {0.05f, 0.5f, 0.95f}) {
      const SliceGeometry s = sliceGeometry(view, {depth});
      for (glm::vec2 click : {glm::vec2(80, 60), glm::vec2(10.25f, 100.5f), glm::vec2(159.9f, 0.1f),
                              glm::vec2(0.5f, 0.5f), glm::vec2(121.3f, 33.7f)}) {
        const glm::vec2 st = sliceTexCoordAtPixel(view, s, click);
        const SlicePick p = pickOnSlice(s, g, st);
        EXPECT_NEAR(distanceFromSlice(s, p.pointMm), 0.0f, 1e-3f);
        const glm::vec3 back = view.project(p.pointMm);
        EXPECT_NEAR(back.x, click.x, 2e-3f) << pc.azimuthDeg << " depth " << depth;
        EXPECT_NEAR(back.y, click.y, 2e-3f) << pc.azimuthDeg << " depth " << depth;
      }
    }
  }
  // Orthographic: the image centre is the square's centre; the box corners' images land inside
  // the square.
  const ViewGeometry ortho = makeView(kPoses[1], g, 100, 100);
  const SliceGeometry s = sliceGeometry(ortho, {0.5f});
  const glm::vec2 mid = sliceTexCoordAtPixel(ortho, s, {50, 50});
  EXPECT_NEAR(mid.x, 0.5f, 1e-5f);
  EXPECT_NEAR(mid.y, 0.5f, 1e-5f);
  for (glm::vec3 c : boxCorners(ortho)) {
    const glm::vec3 px = ortho.project(c);
    const glm::vec2 st = sliceTexCoordAtPixel(ortho, s, {px.x, px.y});
    EXPECT_GE(std::min(st.x, st.y), -1e-5f);
    EXPECT_LE(std::max(st.x, st.y), 1 + 1e-5f);
  }
}

std::shared_ptr<const Volume> linearVolume(glm::ivec3 dims, glm::dvec3 sp, glm::vec3 coef) {
  VolumeGeometry g = box(dims, sp);
  std::vector<float> v;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) v.push_back(5 + glm::dot(coef, glm::vec3(i, j, k)));
  return std::make_shared<const Volume>(Volume::fromFloats(g, v, "linear"));
}

// Trilinear interpolation reproduces a linear field exactly (clamped to the outer voxel
// centres between them and the box faces); tolerance is float rounding of values ~ 100.
TEST(Slice, SampleOfALinearVolumeIsAnalytic) {
  const glm::ivec3 d(20, 16, 12);
  const glm::dvec3 sp(1.0, 0.8, 1.5);
  const glm::vec3 coef(2.0f, 3.0f, -1.0f);
  const auto vol = linearVolume(d, sp, coef);
  const Sampler sampler(vol, 1);
  const float lo = 5 + coef.z * (d.z - 1), hi = 5 + coef.x * (d.x - 1) + coef.y * (d.y - 1);
  ASSERT_FLOAT_EQ(sampler.minValue(), lo);
  ASSERT_FLOAT_EQ(sampler.maxValue(), hi);
  for (const PoseCase& pc : kPoses) {
    const ViewGeometry view = makeView(pc, vol->geometry());
    for (float depth : {0.2f, 0.5f, 0.8f}) {
      const SliceGeometry s = sliceGeometry(view, {depth});
      const int w = 48, h = 40;
      const std::vector<glm::vec2> img = sampleSlice(sampler, s, w, h);
      ASSERT_EQ(img.size(), size_t(w * h));
      int inside = 0, outside = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const glm::vec2 texel = img[size_t(y) * w + x];
          const SlicePick p = pickOnSlice(s, vol->geometry(), {(x + 0.5f) / w, (y + 0.5f) / h});
          ASSERT_TRUE(std::isfinite(texel.x) && std::isfinite(texel.y));
          if (texel.y == 0.0f) {
            ++outside;
            EXPECT_EQ(texel.x, 0.0f);
            // Outside the box, give or take rounding on its faces.
            const glm::vec3 v = p.voxel;
            const bool deep =
                glm::all(glm::greaterThan(v, glm::vec3(-0.49f))) && glm::all(glm::lessThan(v, glm::vec3(d) - 0.51f));
            EXPECT_FALSE(deep) << x << "," << y;
            continue;
          }
          ++inside;
          EXPECT_EQ(texel.y, 1.0f);
          const glm::vec3 clamped = glm::clamp(p.voxel, glm::vec3(0.0f), glm::vec3(d - 1));
          const float expect = (5 + glm::dot(coef, clamped) - lo) / (hi - lo);
          EXPECT_NEAR(texel.x, expect, 2e-5f) << x << "," << y;
        }
      EXPECT_GT(inside, 100) << pc.azimuthDeg;
      EXPECT_GT(outside, 0) << pc.azimuthDeg;  // the square is larger than the box's section
    }
  }
}

TEST(Slice, SampleIsNanFree) {
  VolumeGeometry g = box({8, 8, 8}, {1, 1, 1});
  std::vector<float> v(512, 2.0f);
  for (size_t i = 0; i < v.size(); i += 3) v[i] = NAN;
  v[1] = INFINITY;
  const Sampler sampler(std::make_shared<const Volume>(Volume::fromFloats(g, v, "nan")), 1);
  const ViewGeometry view = makeView(kPoses[2], g);
  for (const glm::vec2& t : sampleSlice(sampler, sliceGeometry(view, {0.5f}), 32, 32)) {
    EXPECT_TRUE(std::isfinite(t.x) && std::isfinite(t.y));
    EXPECT_GE(t.x, 0.0f);
    EXPECT_LE(t.x, 1.0f);
  }
}

}  // namespace
}  // namespace seed
