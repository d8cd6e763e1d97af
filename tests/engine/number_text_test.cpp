// SPDX-License-Identifier: MIT
#include "engine/base/number_text.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(NumberText, FloatsPrintTheirShortestDecimal) {
  EXPECT_EQ(numberText(38.1f), "38.1");
  EXPECT_EQ(numberText(0.04f), "0.04");
  EXPECT_EQ(numberText(3.0f), "3");
  EXPECT_EQ(numberText(0.1), "0.1");
  EXPECT_EQ(numberText(-2.5), "-2.5");
  EXPECT_EQ(numberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(numberText(std::numeric_limits<float>::quiet_NaN()), "nan");
}

// Property: the text reads back to the same value, for random bit patterns (seed printed).
TEST(NumberText, RoundTripsRandomValues) {
  const unsigned seed = 20261215;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> exponent(-30, 30), mantissa(-1, 1);
  for (int i = 0; i < 20000; ++i) {
    const double d = mantissa(rng) * std::pow(10.0, exponent(rng));
    const float f = float(d);
    ASSERT_EQ(std::strtod(numberText(d).c_str(), nullptr), d) << "seed " << seed << " i " << i;
    ASSERT_EQ(std::strtof(numberText(f).c_str(), nullptr), f) << "seed " << seed << " i " << i;
    ASSERT_EQ(float(tidyFloat(f)), f) << "seed " << seed << " i " << i;
  }
}

TEST(NumberText, TidyFloatGivesTheDoubleOfTheShortestText) {
  EXPECT_EQ(tidyFloat(0.04f), 0.04);
  EXPECT_EQ(tidyFloat(38.1f), 38.1);
  EXPECT_NE(double(0.04f), 0.04);  // why it exists
}

TEST(NumberText, FixedTextDropsTrailingZeros) {
  EXPECT_EQ(fixedText(12.50, 2), "12.5");
  EXPECT_EQ(fixedText(3.0, 1), "3");
  EXPECT_EQ(fixedText(2.345, 1), "2.3");
  EXPECT_EQ(fixedText(-0.01, 1), "0");
  EXPECT_EQ(fixedText(1234.5678, 0), "1235");
}

TEST(NumberText, SignificantTextHidesFloatNoise) {
  EXPECT_EQ(significantText(50.00000000000001, 6), "50");
  EXPECT_EQ(significantText(0.19999999999999998, 6), "0.2");
  EXPECT_EQ(significantText(0.0001, 6), "0.0001");
  EXPECT_EQ(significantText(-0.0, 6), "0");
}

}  // namespace
}  // namespace seed
