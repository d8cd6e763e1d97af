// SPDX-License-Identifier: MIT
#include "engine/render/camera.h"

#include <cmath>

#include <gtest/gtest.h>

namespace seed {
namespace {

VolumeGeometry box(glm::ivec3 dims, glm::dvec3 spacing = {1, 1, 1}) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  return g;
}

float distanceToLine(glm::vec3 p, const Ray& r) {
  const glm::vec3 d = p - r.originMm;
  return glm::length(d - glm::dot(d, r.dirMm) * r.dirMm);
}

TEST(Camera, CentreRayPassesThroughTheBoxCentre) {
  for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
    CameraPose pose;
    pose.width = pose.height = 101;  // odd: a pixel centre sits on the axis
    pose.azimuthDeg = 37;
    pose.elevationDeg = -21;
    pose.projection = proj;
    ViewGeometry view(pose, box({30, 40, 50}, {0.7, 1.0, 1.3}));
    const Ray r = view.ray(50, 50);
    ASSERT_TRUE(r.hits());
    EXPECT_LT(distanceToLine(view.centerMm(), r), 1e-3f);
    EXPECT_NEAR(glm::length(r.dirMm), 1.0f, 1e-6);
  }
}

TEST(Camera, ViewFrameIsOrthonormalAndUpIsK) {
  ViewGeometry view(CameraPose{}, box({10, 10, 10}));
  EXPECT_NEAR(glm::dot(view.rightMm(), view.upMm()), 0, 1e-6);
  EXPECT_NEAR(glm::dot(view.rightMm(), view.towardEyeMm()), 0, 1e-6);
  EXPECT_NEAR(view.upMm().z, 1.0f, 1e-6);         // elevation 0: image up is +k
  EXPECT_NEAR(view.towardEyeMm().y, 1.0f, 1e-6);  // azimuth 0: eye on the +j side
  // Top rows look at larger k.
  EXPECT_GT(view.ray(5, 0).originMm.z, view.ray(5, 511).originMm.z);
}

TEST(Camera, ProjectInvertsRay) {
  for (Projection proj : {Projection::Orthographic, Projection::Perspective}) {
    CameraPose pose;
    pose.width = 64;
    pose.height = 48;
    pose.azimuthDeg = 120;
    pose.elevationDeg = 30;
    pose.projection = proj;
    ViewGeometry view(pose, box({20, 25, 30}));
    for (glm::ivec2 px : {glm::ivec2(3, 4), glm::ivec2(32, 24), glm::ivec2(60, 40)}) {
      const Ray r = view.ray(px.x, px.y);
      if (!r.hits()) continue;
      const glm::vec3 q = view.project(r.originMm + r.dirMm * (0.5f * (r.tNear + r.tFar)));
      EXPECT_NEAR(q.x, px.x + 0.5f, 1e-2) << int(proj);
      EXPECT_NEAR(q.y, px.y + 0.5f, 1e-2) << int(proj);
    }
  }
}

TEST(Camera, ClipsToTheFullVoxelExtent) {
  CameraPose pose;
  pose.width = pose.height = 1;
  pose.azimuthDeg = 90;  // looking along -i
  ViewGeometry view(pose, box({10, 4, 4}, {2, 1, 1}));
  const Ray r = view.ray(0, 0);
  ASSERT_TRUE(r.hits());
  EXPECT_NEAR(r.tFar - r.tNear, 20.0f, 1e-4);  // 10 voxels of 2 mm
}

TEST(Camera, GrazingAndMissingRays) {
  CameraPose pose;
  pose.width = pose.height = 256;
  ViewGeometry view(pose, box({16, 16, 16}));
  int hits = 0;
  for (int y = 0; y < 256; ++y)
    for (int x = 0; x < 256; ++x) {
      const Ray r = view.ray(x, y);
      if (!r.hits()) continue;
      ++hits;
      EXPECT_TRUE(std::isfinite(r.tNear) && std::isfinite(r.tFar));
      EXPECT_GE(r.tNear, 0.0f);
    }
  // The box face seen head-on covers (16 / diagonal)^2 of the frame.
  const double expected = 256.0 * 256.0 * (16.0 * 16.0) / (3 * 16.0 * 16.0);
  EXPECT_NEAR(hits, expected, 0.03 * expected);
}

TEST(Camera, EyeInsideTheVolumeStartsAtTheEye) {
  CameraPose pose;
  pose.projection = Projection::Perspective;
  pose.distanceScale = 0.2f;  // inside the bounding box
  pose.width = pose.height = 9;
  ViewGeometry view(pose, box({50, 50, 50}));
  const Ray r = view.ray(4, 4);
  ASSERT_TRUE(r.hits());
  EXPECT_EQ(r.tNear, 0.0f);
  EXPECT_GT(r.tFar, 0.0f);
}

TEST(Camera, SinglePixelAndSingleVoxel) {
  CameraPose pose;
  pose.width = pose.height = 1;
  ViewGeometry view(pose, box({1, 1, 1}));
  EXPECT_TRUE(view.ray(0, 0).hits());
}

}  // namespace
}  // namespace seed
