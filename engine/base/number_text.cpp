// SPDX-License-Identifier: MIT
#include "engine/base/number_text.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace seed {
namespace {

template <typename T>
std::string shortest(T value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value);
  return std::string(buf, res.ptr);
}

}  // namespace

std::string numberText(double value) { return shortest(value); }
std::string numberText(float value) { return shortest(value); }

double tidyFloat(float value) {
  if (!std::isfinite(value)) return double(value);
  const double d = std::strtod(shortest(value).c_str(), nullptr);
  return float(d) == value ? d : double(value);
}

std::string fixedText(double value, int decimals) {
  if (!std::isfinite(value)) return shortest(value);
  char buf[64];
  const auto res = std::to_chars(buf, buf + sizeof buf, value, std::chars_format::fixed, decimals);
  std::string s(buf, res.ptr);
  if (s.find('.') != std::string::npos) {
    while (s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
  }
  if (s == "-0") s = "0";
  return s;
}

std::string significantText(double value, int digits) {
  if (!std::isfinite(value)) return shortest(value);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, value == 0 ? 0.0 : value);
  return buf;
}

}  // namespace seed
