// SPDX-License-Identifier: MIT
#include "engine/render/transfer_function.h"

#include <cmath>

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(TransferFunction, PiecewiseLinearAndClamped) {
  TransferFunction tf;
  tf.opacity = {{10, 0.0f}, {20, 1.0f}, {30, 0.5f}};
  EXPECT_FLOAT_EQ(evalOpacity(tf, 0), 0.0f);
  EXPECT_FLOAT_EQ(evalOpacity(tf, 15), 0.5f);
  EXPECT_FLOAT_EQ(evalOpacity(tf, 25), 0.75f);
  EXPECT_FLOAT_EQ(evalOpacity(tf, 99), 0.5f);
  EXPECT_FLOAT_EQ(evalOpacity(tf, NAN), 0.0f);
  EXPECT_FLOAT_EQ(evalOpacity(TransferFunction{}, 5), 0.0f);
  EXPECT_EQ(evalColor(TransferFunction{}, 5), glm::vec3(1.0f));
  tf.color = {{0, {0, 0, 0}}, {10, {1, 0.5f, 0}}};
  EXPECT_NEAR(evalColor(tf, 5).g, 0.25f, 1e-6);
  EXPECT_FLOAT_EQ(evalGradientFactor(tf, 123), 1.0f);
}

TEST(TransferFunction, DuplicateValuesGiveAStep) {
  TransferFunction tf;
  tf.opacity = {{0, 0.0f}, {5, 0.0f}, {5, 1.0f}, {10, 1.0f}};
  EXPECT_FLOAT_EQ(evalOpacity(tf, 4.999f), 0.0f);
  EXPECT_FLOAT_EQ(evalOpacity(tf, 5.001f), 1.0f);
}

TEST(OpacityCorrection, MatchesClosedFormAcrossScales) {
  // 1 - (1-a)^k computed in long double as the reference.
  for (double a : {1e-9, 1e-5, 0.01, 0.5, 0.99, 1 - 1e-6}) {
    for (double k : {1e-4, 0.125, 1.0, 2.0, 50.0}) {
      // The reference starts from the same float inputs: float(1 - 1e-6) is not 1 - 1e-6.
      const long double af = float(a), kf = float(k);
      const long double ref = 1.0L - std::pow(1.0L - af, kf);
      const float got = correctOpacity(float(a), float(k));
      EXPECT_NEAR(got, double(ref), 1e-6 * double(ref) + 1e-12) << "a=" << a << " k=" << k;
    }
  }
  EXPECT_EQ(correctOpacity(0.0f, 1.0f), 0.0f);
  EXPECT_EQ(correctOpacity(1.0f, 0.01f), 1.0f);
  EXPECT_EQ(correctOpacity(1.0f, 0.0f), 0.0f);
  EXPECT_EQ(correctOpacity(NAN, 1.0f), 0.0f);
  // Composing two half steps equals one full step.
  const float a = 0.3f, half = correctOpacity(a, 0.5f);
  EXPECT_NEAR(1 - (1 - half) * (1 - half), a, 1e-6);
}

TEST(TransferFunction, PresetsExistAndScale) {
  for (const std::string& name : presetNames()) {
    TransferFunction tf;
    ASSERT_TRUE(presetTransferFunction(name, 100, 200, tf)) << name;
    EXPECT_GE(tf.opacity.front().value, 100.0f);
    EXPECT_LE(tf.opacity.back().value, 200.0f);
    for (size_t i = 1; i < tf.opacity.size(); ++i) EXPECT_LE(tf.opacity[i - 1].value, tf.opacity[i].value);
  }
  TransferFunction opaque, translucent;
  ASSERT_TRUE(presetTransferFunction("mri-brain", 0, 1, opaque));
  ASSERT_TRUE(presetTransferFunction("mri-brain-translucent", 0, 1, translucent));
  EXPECT_LT(evalOpacity(translucent, 0.8f), 0.2f * evalOpacity(opaque, 0.8f));
  TransferFunction unused;
  EXPECT_FALSE(presetTransferFunction("nope", 0, 1, unused));
}

}  // namespace
}  // namespace seed
