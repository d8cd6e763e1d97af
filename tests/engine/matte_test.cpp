// SPDX-License-Identifier: MIT
#include "engine/render/matte.h"

#include <cmath>

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(Matte, PaperFormula) {
  Seed s;
  s.positionVoxel = {10, 10, 10};
  s.mn = 0.2f;
  s.mx = 0.9f;
  s.radiusMm = 8;
  const glm::vec3 sp(1.0f), eye(0, 0, 1), c(10, 10, 10);
  EXPECT_NEAR(evalMatte({s}, sp, c, eye), 0.9f, 1e-6);
  // d = r/2: cos^2(pi/4) = 1/2.
  EXPECT_NEAR(evalMatte({s}, sp, c + glm::vec3(4, 0, 0), eye), 0.2f + 0.7f * 0.5f, 1e-6);
  // d = r/3: cos^2(pi/6) = 3/4.
  EXPECT_NEAR(evalMatte({s}, sp, c + glm::vec3(0, 8.0f / 3, 0), eye), 0.2f + 0.7f * 0.75f, 1e-6);
  EXPECT_NEAR(evalMatte({s}, sp, c + glm::vec3(0, 0, 8), eye), 0.2f, 1e-6);
  EXPECT_NEAR(evalMatte({s}, sp, c + glm::vec3(50, 0, 0), eye), 0.2f, 1e-6);
}

TEST(Matte, ZeroRadiusGivesMnAndNoSeedsGiveOne) {
  Seed s;
  s.radiusMm = 0;
  s.mn = 0.3f;
  EXPECT_FLOAT_EQ(matteBeta(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(evalMatte({s}, glm::vec3(1), s.positionVoxel, {0, 0, 1}), 0.3f);
  EXPECT_FLOAT_EQ(evalMatte({}, glm::vec3(1), {1, 2, 3}, {0, 0, 1}), 1.0f);
  s.enabled = false;
  EXPECT_FLOAT_EQ(evalMatte({s}, glm::vec3(1), {1, 2, 3}, {0, 0, 1}), 1.0f);
  EXPECT_FLOAT_EQ(matteBeta(1, 1e30f), 1.0f);  // huge radius: full matte
}

TEST(Matte, MnGreaterThanMxCarvesAHole) {
  Seed s;
  s.mn = 1.0f;
  s.mx = 0.0f;
  s.radiusMm = 4;
  EXPECT_FLOAT_EQ(evalMatte({s}, glm::vec3(1), s.positionVoxel, {0, 0, 1}), 0.0f);
  EXPECT_FLOAT_EQ(evalMatte({s}, glm::vec3(1), s.positionVoxel + glm::vec3(5, 0, 0), {0, 0, 1}), 1.0f);
}

TEST(Matte, AnisotropicSpacingMeasuresMillimetres) {
  Seed s;
  s.positionVoxel = {0, 0, 0};
  s.mn = 0;
  s.mx = 1;
  s.radiusMm = 10;
  const glm::vec3 sp(0.5f, 0.5f, 5.0f);
  // Voxel (0,0,1) is 5 mm away: beta = cos^2(pi/4) = 0.5.
  EXPECT_NEAR(evalMatte({s}, sp, glm::vec3(0, 0, 1) * sp, {0, 0, 1}), 0.5f, 1e-6);
}

TEST(Matte, CutAwayRemovesTheSideTowardTheEye) {
  Seed s;
  s.mn = s.mx = 1;
  s.cut = CutSide::KeepBehind;
  const glm::vec3 eye(0, 0, 1);
  EXPECT_EQ(evalMatte({s}, glm::vec3(1), {0, 0, 2}, eye), 0.0f);
  EXPECT_EQ(evalMatte({s}, glm::vec3(1), {0, 0, -2}, eye), 1.0f);
  s.cut = CutSide::KeepFront;
  EXPECT_EQ(evalMatte({s}, glm::vec3(1), {0, 0, 2}, eye), 1.0f);
  EXPECT_EQ(evalMatte({s}, glm::vec3(1), {0, 0, -2}, eye), 0.0f);
}

TEST(Matte, FixedCutPlaneIgnoresTheViewAndRemovesTheSideItsNormalPointsTo) {
  Seed s;
  s.mn = s.mx = 1;
  s.positionVoxel = {1, 1, 1};
  s.cut = CutSide::KeepBehind;
  s.cutNormalMm = {2, 0, 0};  // any length: normalised
  const glm::vec3 sp(1, 1, 1);
  for (const glm::vec3 eye : {glm::vec3(0, 0, 1), glm::vec3(0, -1, 0), glm::vec3(-1, 0, 0)}) {
    EXPECT_EQ(evalMatte({s}, sp, {3, 1, 1}, eye), 0.0f);  // +x of the seed: removed
    EXPECT_EQ(evalMatte({s}, sp, {-1, 1, 1}, eye), 1.0f);
    EXPECT_EQ(cutPlaneNormal(s, eye), glm::vec3(1, 0, 0));
  }
  s.cut = CutSide::KeepFront;
  EXPECT_EQ(evalMatte({s}, sp, {3, 1, 1}, {0, 0, 1}), 1.0f);
  EXPECT_EQ(evalMatte({s}, sp, {-1, 1, 1}, {0, 0, 1}), 0.0f);
  // An oblique plane through the seed: the sign of (p - seed) . n decides, in millimetres.
  s.cut = CutSide::KeepBehind;
  s.cutNormalMm = {1, 1, 0};
  const glm::vec3 aniso(2, 1, 1);                                      // the seed sits at (2, 1, 1) mm
  EXPECT_EQ(evalMatte({s}, aniso, {2.6f, 0.5f, 1}, {0, 0, 1}), 0.0f);  // (0.6, -0.5) . (1, 1) > 0
  EXPECT_EQ(evalMatte({s}, aniso, {2.4f, 0.5f, 1}, {0, 0, 1}), 1.0f);  // (0.4, -0.5) . (1, 1) < 0
  // A zero or non-finite normal falls back to the plane facing the viewer.
  s.cutNormalMm = {0, 0, 0};
  EXPECT_EQ(cutPlaneNormal(s, {0, 1, 0}), glm::vec3(0, 1, 0));
  s.cutNormalMm = {NAN, 0, 0};
  EXPECT_EQ(cutPlaneNormal(s, {0, 1, 0}), glm::vec3(0, 1, 0));
}

}  // namespace
}  // namespace seed
