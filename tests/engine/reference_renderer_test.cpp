// SPDX-License-Identifier: MIT
#include "engine/render/reference_renderer.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"

namespace seed {
namespace {

// Emission-absorption with ambient-only white shading: a ray that travels L mm through a medium
// of per-mm opacity a0 ends with alpha = 1 - (1-a0)^L = 1 - exp(-sigma L).
struct AnalyticSetup {
  Sampling sampling;
  Shading shading;
  MapSettings maps;
};

AnalyticSetup analyticSetup(float a0, float stepVoxels) {
  AnalyticSetup s;
  s.sampling.stepVoxels = stepVoxels;
  s.sampling.earlyTermination = 1.0f;  // no early stop: the closed form has none
  s.shading.material = Material{1.0f, 0.0f, 0.0f, 1.0f};
  s.shading.lights = {Light{}};
  // Inside (signed distance < 0) is the medium; a 0.02 mm wide edge makes it a step.
  s.maps.transfer.opacity = {{-1e6f, a0}, {-0.01f, a0}, {0.01f, 0.0f}, {1e6f, 0.0f}};
  s.maps.transfer.color = {{0, {1, 1, 1}}};
  return s;
}

TEST(ReferenceRenderer, SlabTransmitsExpOfMinusSigmaL) {
  const float half = 6.3f, a0 = 0.08f;
  auto vol = std::make_shared<const Volume>(makeSlabVolume({48, 16, 16}, {1, 1, 1}, half));
  Sampler sampler(vol);
  CameraPose pose;
  pose.width = pose.height = 5;
  pose.zoom = 3;         // rays well inside the slab's face
  pose.azimuthDeg = 90;  // looking along -i, across the slab
  const ViewGeometry view(pose, vol->geometry());
  const double sigma = -std::log1p(-double(a0));
  const double expected = -std::expm1(-sigma * 2 * half);
  for (float step : {1.0f, 0.5f, 0.25f, 0.125f, 0.0625f}) {
    AnalyticSetup s = analyticSetup(a0, step);
    const Image img = renderReference(sampler, view, s.sampling, s.shading, s.maps);
    // The chord is measured to within one step (half a step at each face): the pixel is within
    // sigma * step * exp(-sigma (L - step)) of the closed form.
    const double bound = sigma * step * std::exp(-sigma * (2 * half - step)) + 1e-5;
    EXPECT_NEAR(img.at(2, 2).r, expected, bound) << "step " << step;
    EXPECT_NEAR(img.at(2, 2).a, expected, bound) << "step " << step;
  }
}

// Sphere: chord 2 sqrt(R^2 - b^2) for a ray at distance b from the centre. RMSE over the image
// shrinks linearly with the step (a sharp boundary found by point sampling), order ~1.
TEST(ReferenceRenderer, SphereConvergesAtFirstOrderInTheStep) {
  const float radius = 20.3f, a0 = 0.1f;
  auto vol = std::make_shared<const Volume>(makeSphereVolume({56, 56, 56}, {1, 1, 1}, radius));
  Sampler sampler(vol);
  CameraPose pose;
  pose.width = pose.height = 48;
  pose.azimuthDeg = 17;
  pose.elevationDeg = 11;
  const ViewGeometry view(pose, vol->geometry());
  const double sigma = -std::log1p(-double(a0));
  std::vector<double> steps = {2, 1, 0.5, 0.25, 0.125}, errors;
  for (double step : steps) {
    AnalyticSetup s = analyticSetup(a0, float(step));
    const Image img = renderReference(sampler, view, s.sampling, s.shading, s.maps);
    double sum = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        const Ray r = view.ray(x, y);
        const glm::vec3 d = view.centerMm() - r.originMm;
        const double b2 = glm::dot(d, d) - std::pow(glm::dot(d, r.dirMm), 2);
        const double chord = b2 < radius * radius ? 2 * std::sqrt(radius * radius - b2) : 0;
        const double e = img.at(x, y).r - (-std::expm1(-sigma * chord));
        sum += e * e;
      }
    errors.push_back(std::sqrt(sum / (48 * 48)));
  }
  for (size_t i = 1; i < steps.size(); ++i) {
    const double order = std::log(errors[i - 1] / errors[i]) / std::log(steps[i - 1] / steps[i]);
    std::printf("step %.4f rmse %.3g order %.2f\n", steps[i], errors[i], order);
    EXPECT_LT(errors[i], errors[i - 1]);
  }
  const double fitted = std::log(errors.front() / errors.back()) / std::log(steps.front() / steps.back());
  EXPECT_GT(fitted, 0.7);
  EXPECT_LT(fitted, 1.6);
  EXPECT_LT(errors.back(), 0.01);
}

TEST(ReferenceRenderer, EarlyTerminationChangesLittle) {
  auto vol = std::make_shared<const Volume>(makeSphereVolume({32, 32, 32}, {1, 1, 1}, 12));
  Sampler sampler(vol);
  CameraPose pose;
  pose.width = pose.height = 24;
  const ViewGeometry view(pose, vol->geometry());
  AnalyticSetup s = analyticSetup(0.5f, 0.5f);
  s.maps.transfer.color = {{-20, {1, 0, 0}}, {0, {0, 0, 1}}};  // depth-varying colour
  const Image full = renderReference(sampler, view, s.sampling, s.shading, s.maps);
  s.sampling.earlyTermination = 0.99f;
  const Image early = renderReference(sampler, view, s.sampling, s.shading, s.maps);
  const ImageDifference d = compareImages(full, early);
  EXPECT_LE(d.maxAbs, 0.0101);  // at most the 1% of opacity left behind
  EXPECT_GT(d.maxAbs, 0.0);     // and it did stop early somewhere
}

// The per-ray eye (Quantization::eyePerRay): the same image for orthographic rays, which all
// have the view's direction; a different one in a wide perspective with a shiny surface (the
// approximation the cache's shading table makes, measured by the accuracy study).
TEST(ReferenceRenderer, PerRayEyeMattersOnlyInPerspective) {
  auto vol = std::make_shared<const Volume>(makeSphereVolume({32, 32, 32}, {1, 1, 1}, 12));
  Sampler sampler(vol);
  AnalyticSetup s = analyticSetup(1.0f, 0.5f);
  s.shading.material = Material{0.1f, 0.5f, 0.8f, 30.0f};
  s.shading.lights = {Light{{0.3f, 0.4f, 1.0f}, {1, 1, 1}, 1.0f}};
  Quantization perRay;
  perRay.eyePerRay = true;
  CameraPose pose;
  pose.width = pose.height = 40;
  const ViewGeometry ortho(pose, vol->geometry());
  const ImageDifference same = compareImages(
      renderReference(sampler, ortho, s.sampling, s.shading, s.maps),
      renderReference(sampler, ortho, s.sampling, s.shading, s.maps, RenderMode::Composite, 0, nullptr, perRay));
  EXPECT_LT(same.maxAbs, 1e-5);
  pose.projection = Projection::Perspective;
  pose.fovDeg = 60;
  pose.distanceScale = 1.2f;
  const ViewGeometry wide(pose, vol->geometry());
  const ImageDifference d = compareImages(
      renderReference(sampler, wide, s.sampling, s.shading, s.maps),
      renderReference(sampler, wide, s.sampling, s.shading, s.maps, RenderMode::Composite, 0, nullptr, perRay));
  EXPECT_GT(d.maxAbs, 0.01);  // the highlight moves
  EXPECT_TRUE(d.finite);
}

}  // namespace
}  // namespace seed
