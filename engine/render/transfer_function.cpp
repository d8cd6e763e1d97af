// SPDX-License-Identifier: MIT
#include "engine/render/transfer_function.h"

#include <algorithm>
#include <cmath>

namespace seed {
namespace {

template <typename Point, typename Get>
auto evalPiecewise(const std::vector<Point>& pts, float x, Get get) -> decltype(get(pts[0])) {
  if (x <= pts.front().value || std::isnan(x)) return get(pts.front());
  if (x >= pts.back().value) return get(pts.back());
  auto hi = std::upper_bound(pts.begin(), pts.end(), x, [](float v, const Point& p) { return v < p.value; });
  auto lo = hi - 1;
  const float span = hi->value - lo->value;
  const float t = span > 0 ? (x - lo->value) / span : 1.0f;
  return get(*lo) + (get(*hi) - get(*lo)) * t;
}

struct NormalizedPoint {
  float x, a;
};
struct NormalizedColor {
  float x;
  glm::vec3 rgb;
};

TransferFunction makeTf(std::initializer_list<NormalizedPoint> alpha, std::initializer_list<NormalizedColor> color,
                        float lo, float hi, float opacityScale) {
  TransferFunction tf;
  for (const auto& p : alpha) tf.opacity.push_back({lo + p.x * (hi - lo), p.a * opacityScale});
  for (const auto& c : color) tf.color.push_back({lo + c.x * (hi - lo), c.rgb});
  return tf;
}

}  // namespace

float evalOpacity(const TransferFunction& tf, float value) {
  if (tf.opacity.empty()) return 0.0f;
  return std::clamp(evalPiecewise(tf.opacity, value, [](const OpacityPoint& p) { return p.opacity; }), 0.0f, 1.0f);
}

glm::vec3 evalColor(const TransferFunction& tf, float value) {
  if (tf.color.empty()) return glm::vec3(1.0f);
  return glm::clamp(evalPiecewise(tf.color, value, [](const ColorPoint& p) { return p.rgb; }), glm::vec3(0.0f),
                    glm::vec3(1.0f));
}

float evalGradientFactor(const TransferFunction& tf, float g) {
  if (tf.gradientOpacity.empty()) return 1.0f;
  return std::clamp(evalPiecewise(tf.gradientOpacity, g, [](const OpacityPoint& p) { return p.opacity; }), 0.0f, 1.0f);
}

float correctOpacity(float a, float stepOverUnit) {
  if (!(a > 0.0f)) return 0.0f;  // also NaN
  if (a >= 1.0f) return stepOverUnit > 0.0f ? 1.0f : 0.0f;
  // 1 - (1-a)^k = -expm1(k * log1p(-a)): no cancellation for tiny a or tiny k.
  return float(-std::expm1(double(stepOverUnit) * std::log1p(-double(a))));
}

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const char* n : {"mra-vessels", "mri-brain", "ct-bone", "ct-skin"}) {
    names.push_back(n);
    names.push_back(std::string(n) + "-translucent");
  }
  return names;
}

bool presetTransferFunction(const std::string& name, float lo, float hi, TransferFunction& out) {
  std::string base = name;
  float scale = 1.0f;
  const std::string suffix = "-translucent";
  if (base.size() > suffix.size() && base.ends_with(suffix)) {
    base.resize(base.size() - suffix.size());
    scale = 0.06f;
  }
  const glm::vec3 red(0.75f, 0.12f, 0.1f), cream(1.0f, 0.93f, 0.82f);
  if (base == "mra-vessels") {
    out = makeTf({{0.0f, 0.0f}, {0.3f, 0.0f}, {0.5f, 0.7f}, {1.0f, 1.0f}},
                 {{0.3f, red}, {0.6f, glm::vec3(0.95f, 0.45f, 0.3f)}, {1.0f, cream}}, lo, hi, scale);
  } else if (base == "mri-brain") {
    out = makeTf({{0.0f, 0.0f}, {0.2f, 0.0f}, {0.35f, 0.25f}, {0.6f, 0.85f}, {1.0f, 1.0f}},
                 {{0.2f, glm::vec3(0.55f, 0.3f, 0.25f)}, {0.45f, glm::vec3(0.9f, 0.7f, 0.6f)}, {1.0f, cream}}, lo, hi,
                 scale);
  } else if (base == "ct-bone") {
    out = makeTf({{0.0f, 0.0f}, {0.45f, 0.0f}, {0.6f, 0.9f}, {1.0f, 1.0f}},
                 {{0.45f, glm::vec3(0.9f, 0.8f, 0.65f)}, {1.0f, glm::vec3(1.0f)}}, lo, hi, scale);
  } else if (base == "ct-skin") {
    out = makeTf({{0.0f, 0.0f}, {0.15f, 0.0f}, {0.22f, 0.4f}, {0.45f, 0.4f}, {0.6f, 0.9f}, {1.0f, 1.0f}},
                 {{0.15f, glm::vec3(0.85f, 0.6f, 0.5f)},
                  {0.45f, glm::vec3(0.9f, 0.7f, 0.6f)},
                  {0.6f, glm::vec3(1.0f, 0.97f, 0.9f)}},
                 lo, hi, scale);
  } else {
    return false;
  }
  return true;
}

}  // namespace seed
