// SPDX-License-Identifier: MIT
#pragma once
// Piecewise-linear maps from data value to opacity and colour, and an optional gradient-magnitude
// opacity factor. Opacity is per unit distance of one voxel (the smallest spacing); renderers
// correct it for their step: a' = 1 - (1 - a)^(step / unit).
#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace seed {

struct OpacityPoint {
  float value = 0;    // data value (or gradient magnitude in value units per mm)
  float opacity = 0;  // [0, 1]
  bool operator==(const OpacityPoint&) const = default;
};

struct ColorPoint {
  float value = 0;
  glm::vec3 rgb{1.0f};  // linear, [0, 1]
  bool operator==(const ColorPoint&) const = default;
};

struct TransferFunction {
  std::vector<OpacityPoint> opacity;          // sorted by value; empty = fully transparent
  std::vector<ColorPoint> color;              // sorted by value; empty = white
  std::vector<OpacityPoint> gradientOpacity;  // factor over |gradient|; empty = off (factor 1)
  bool operator==(const TransferFunction&) const = default;
  bool usesGradient() const { return !gradientOpacity.empty(); }
};

// Piecewise-linear evaluation, clamped to the end points. O(log points).
float evalOpacity(const TransferFunction& tf, float value);
glm::vec3 evalColor(const TransferFunction& tf, float value);
float evalGradientFactor(const TransferFunction& tf, float gradientMagnitude);

// Opacity of one step of `stepOverUnit` unit lengths; exact in the log domain (log1p/expm1), so
// opacities near 0 and 1 with tiny steps stay accurate. a in [0,1], stepOverUnit >= 0.
float correctOpacity(float a, float stepOverUnit);

// Named presets spanning a value range [lo, hi]: "mra-vessels", "mri-brain", "ct-bone",
// "ct-skin", and each of them with "-translucent". Empty optional-like: returns false if unknown.
bool presetTransferFunction(const std::string& name, float lo, float hi, TransferFunction& out);
std::vector<std::string> presetNames();

}  // namespace seed
