// SPDX-License-Identifier: MIT
// The scene's pixel probe against analytic answers: probeRay (value and depth under the cursor)
// on a ball of known radius.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/render/sampler.h"
#include "engine/scene/scene.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

// A ball of value 200 (radius radiusMm, centred in the box) in a field of 0.
std::shared_ptr<const Volume> ballVolume(glm::ivec3 dims, glm::dvec3 spacing, double radiusMm) {
  std::vector<float> v(size_t(dims.x) * dims.y * dims.z);
  const glm::dvec3 centre = (glm::dvec3(dims) - 1.0) * 0.5 * spacing;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) {
        const glm::dvec3 p = glm::dvec3(i, j, k) * spacing;
        v[(size_t(k) * dims.y + j) * dims.x + i] = glm::length(p - centre) <= radiusMm ? 200.0f : 0.0f;
      }
  return testing::floatVolume(dims, v, spacing);
}

TransferFunction opaqueAbove(float value) {
  TransferFunction tf;
  tf.opacity = {{0, 0}, {value - 1, 0}, {value, 1}, {1000, 1}};
  return tf;
}

struct ProbeCase {
  glm::dvec3 spacing;
  float azimuth, elevation;
};

class ProbeBall : public ::testing::TestWithParam<ProbeCase> {};

// The centre pixel's ray passes through the ball's centre: an opaque TF stops at the sphere, so
// the depth is the distance from the box entry to the sphere and the voxel lies on the sphere.
TEST_P(ProbeBall, CentrePixelStopsAtTheSphere) {
  const ProbeCase c = GetParam();
  const glm::ivec3 dims(40, 40, 40);
  const double radius = 8.0 * c.spacing.x;
  auto volume = ballVolume(dims, c.spacing, radius);
  const Sampler sampler(volume, 1);
  CameraPose pose;
  pose.width = pose.height = 41;  // odd: pixel 20 is the centre
  pose.azimuthDeg = c.azimuth;
  pose.elevationDeg = c.elevation;
  const ViewGeometry view(pose, volume->geometry());
  Sampling sampling;
  sampling.stepVoxels = 0.25f;
  const Scene::Probe p = probeRay(sampler, view, sampling, opaqueAbove(100), 20, 20);
  ASSERT_TRUE(p.hit);
  const Ray ray = view.ray(20, 20);
  const glm::vec3 centreMm = view.centerMm();
  const float tCentre = glm::dot(centreMm - ray.originMm, ray.dirMm);
  // Sampled in steps of a quarter voxel; trilinear interpolation moves the 100 level by up to
  // half a voxel from the ball's discrete edge.
  const float tolMm = float(glm::length(c.spacing));
  EXPECT_NEAR(p.depthMm, tCentre - float(radius) - ray.tNear, tolMm);
  EXPECT_GE(p.value, 100.0f);
  const glm::vec3 hitMm = p.voxel * glm::vec3(c.spacing);
  EXPECT_NEAR(glm::length(hitMm - centreMm), float(radius), tolMm);
}

INSTANTIATE_TEST_SUITE_P(Views, ProbeBall,
                         ::testing::Values(ProbeCase{{1, 1, 1}, 0, 0}, ProbeCase{{1, 1, 1}, 35, 20},
                                           ProbeCase{{0.7, 1.0, 2.0}, 0, 0}, ProbeCase{{0.7, 1.0, 2.0}, 120, -40}));

TEST(ProbeRay, TransparentTfGivesTheRayMaximum) {
  auto volume = ballVolume({32, 32, 32}, {1, 1, 1}, 6);
  const Sampler sampler(volume, 1);
  CameraPose pose;
  pose.width = pose.height = 33;
  const ViewGeometry view(pose, volume->geometry());
  const Scene::Probe centre = probeRay(sampler, view, Sampling{}, TransferFunction{}, 16, 16);
  ASSERT_TRUE(centre.hit);
  EXPECT_FLOAT_EQ(centre.value, 200.0f);  // nothing opaque: the brightest sample along the ray
  // A corner pixel's ray misses the ball: its maximum is the field's 0.
  const Scene::Probe corner = probeRay(sampler, view, Sampling{}, TransferFunction{}, 0, 0);
  if (corner.hit) {
    EXPECT_FLOAT_EQ(corner.value, 0.0f);
  }
}

TEST(ProbeRay, AccumulatedOpacityIsTheRaysAsTheTransferFunctionGivesIt) {
  // A ball of radius 6 voxels with opacity 0.05 per voxel inside: through the centre the ray
  // crosses 12 voxels of it, so 1 - 0.95^12 = 0.460 (the rim's interpolated samples within a
  // voxel either way); opaque: at least the 0.999 the probe stops at; no opacity: 0.
  auto volume = ballVolume({32, 32, 32}, {1, 1, 1}, 6);
  const Sampler sampler(volume, 1);
  CameraPose pose;
  pose.width = pose.height = 33;
  const ViewGeometry view(pose, volume->geometry());
  Sampling sampling;
  sampling.stepVoxels = 0.25f;
  TransferFunction haze;
  haze.opacity = {{0, 0}, {99, 0}, {100, 0.05f}, {1000, 0.05f}};
  const Scene::Probe p = probeRay(sampler, view, sampling, haze, 16, 16);
  ASSERT_TRUE(p.hit);
  EXPECT_NEAR(p.opacity, 1.0 - std::pow(0.95, 12.0), 0.03);
  EXPECT_GE(probeRay(sampler, view, sampling, opaqueAbove(100), 16, 16).opacity, 0.999f);
  EXPECT_EQ(probeRay(sampler, view, sampling, TransferFunction{}, 16, 16).opacity, 0.0f);
}

TEST(ProbeRay, TransparentRangeIsSkipped) {
  // The ball's own value lies in the transparent range: an opaque TF never stops on it.
  auto volume = ballVolume({32, 32, 32}, {1, 1, 1}, 6);
  const Sampler sampler(volume, 1);
  CameraPose pose;
  pose.width = pose.height = 33;
  const ViewGeometry view(pose, volume->geometry());
  Sampling sampling;
  sampling.stepVoxels = 0.05f;  // the rim's 100-150 band is about a quarter voxel deep
  sampling.transparent = {true, 150, 250};
  const Scene::Probe p = probeRay(sampler, view, sampling, opaqueAbove(100), 16, 16);
  ASSERT_TRUE(p.hit);
  const Ray ray = view.ray(16, 16);
  // Only the samples between 100 and 150 on the ball's rim are opaque and not skipped.
  EXPECT_GE(p.value, 100.0f);
  EXPECT_LT(p.value, 150.0f);
  EXPECT_LT(p.depthMm, ray.tFar - ray.tNear);
}

TEST(ProbeRay, PixelsOutsideTheViewOrMissingTheBoxDoNotHit) {
  auto volume = ballVolume({16, 16, 16}, {1, 1, 1}, 4);
  const Sampler sampler(volume, 1);
  CameraPose pose;
  pose.width = 20;
  pose.height = 10;
  const ViewGeometry view(pose, volume->geometry());
  for (glm::ivec2 xy : {glm::ivec2(-1, 0), glm::ivec2(0, -1), glm::ivec2(20, 5), glm::ivec2(5, 10)})
    EXPECT_FALSE(probeRay(sampler, view, Sampling{}, opaqueAbove(100), xy.x, xy.y).hit) << xy.x << "," << xy.y;
  CameraPose far = pose;
  far.zoom = 0.2f;  // the box is a small spot in the middle: the corner ray misses it
  const ViewGeometry small(far, volume->geometry());
  ASSERT_FALSE(small.ray(0, 0).hits());
  EXPECT_FALSE(probeRay(sampler, small, Sampling{}, opaqueAbove(100), 0, 0).hit);
}

}  // namespace
}  // namespace seed
