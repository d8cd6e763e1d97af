// SPDX-License-Identifier: MIT
#pragma once
// Reading and writing JSON documents with errors users can act on (internal to engine/scene and
// engine/studies; public headers stay free of nlohmann). Readers check types and ranges as they
// read, report the first error as `file: /json/pointer: reason`, and refuse unknown keys (typos).
#include <filesystem>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>

#include <glm/glm.hpp>
#include <nlohmann/json.hpp>

#include "engine/base/result.h"

namespace seed::detail {

using json = nlohmann::json;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The shortest decimal that reads back as `f`, as a double, so files show 0.04 and not
// 0.039999999105930328 while reading them back stays exact.
json num(float f);
inline json vec(glm::vec3 v) { return json::array({num(v.x), num(v.y), num(v.z)}); }
std::string fmtNumber(double v);                  // shortest round-trip decimal
std::string shortDump(const json& j);             // at most 40 characters of j's text
std::string escapeToken(const std::string& key);  // a JSON-pointer token (~0, ~1)
// nlohmann's what() is "[json.exception.type_error.302] message"; users need the message.
std::string jsonReason(const std::exception& e);
// The parsed file; a syntax error names its line and column.
Result<json> readJsonFile(const std::filesystem::path& file);
// Two-space indented JSON that keeps points and vectors on one line, so files stay short enough
// to edit by hand. Same value as dump(2).
std::string prettyJson(const json& j);

// Allowed interval of a number; open ends exclude the bound.
struct Limits {
  double lo = -kInf, hi = kInf;
  bool loOpen = false, hiOpen = false;
  bool contains(double v) const { return (loOpen ? v > lo : v >= lo) && (hiOpen ? v < hi : v <= hi); }
  std::string describe() const {
    if (hi == kInf) return std::string(loOpen ? "> " : ">= ") + fmtNumber(lo);
    if (lo == -kInf) return std::string(hiOpen ? "< " : "<= ") + fmtNumber(hi);
    return std::string("in ") + (loOpen ? "(" : "[") + fmtNumber(lo) + ", " + fmtNumber(hi) + (hiOpen ? ")" : "]");
  }
};
inline const Limits kAny{};
inline Limits greaterThan(double lo) { return {lo, kInf, true, false}; }
inline Limits atLeast(double lo) { return {lo, kInf, false, false}; }
inline Limits closed(double lo, double hi) { return {lo, hi, false, false}; }

// The first error wins; every reader is a no-op once one failed.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}
  bool ok() const { return !error_.has_value(); }
  const Error& error() const { return *error_; }
  void fail(const std::string& ptr, const std::string& reason) {
    if (!error_) error_ = Error{file_, ptr, reason};
  }

  // j must be an object with keys from `keys` only.
  bool object(const json& j, const std::string& ptr, std::initializer_list<std::string_view> keys) {
    if (!ok()) return false;
    if (!j.is_object()) {
      fail(ptr, "must be an object, got " + shortDump(j));
      return false;
    }
    for (const auto& [key, value] : j.items()) {
      if (std::find(keys.begin(), keys.end(), key) != keys.end()) continue;
      std::string known;
      for (std::string_view k : keys) known += (known.empty() ? "" : ", ") + std::string(k);
      fail(ptr + "/" + escapeToken(key), "unknown field (known: " + known + ")");
      return false;
    }
    return true;
  }
  bool array(const json& j, const std::string& ptr) {
    if (!ok()) return false;
    if (!j.is_array()) fail(ptr, "must be an array, got " + shortDump(j));
    return ok();
  }

  // Field readers: an absent key keeps `out` (the default). Values are checked as read (as
  // doubles), so messages show what the file says.
  void number(const json& obj, const std::string& ptr, const char* key, double& out, Limits lim = kAny) {
    const json* v = find(obj, key);
    if (v) numberValue(*v, ptr + "/" + key, out, lim);
  }
  void number(const json& obj, const std::string& ptr, const char* key, float& out, Limits lim = kAny) {
    double d = out;
    number(obj, ptr, key, d, lim);
    if (ok()) out = float(d);
  }
  void integer(const json& obj, const std::string& ptr, const char* key, int& out, Limits lim = kAny) {
    const json* v = find(obj, key);
    if (!v) return;
    const std::string p = ptr + "/" + key;
    if (!v->is_number_integer()) return fail(p, "must be an integer, got " + shortDump(*v));
    if (v->is_number_unsigned() ? v->get<uint64_t>() > uint64_t(std::numeric_limits<int>::max())
                                : (v->get<int64_t>() < std::numeric_limits<int>::min() ||
                                   v->get<int64_t>() > std::numeric_limits<int>::max()))
      return fail(p, "must be " + lim.describe() + ", got " + shortDump(*v));
    const int i = v->get<int>();
    if (!lim.contains(i)) return fail(p, "must be " + lim.describe() + ", got " + shortDump(*v));
    out = i;
  }
  void unsignedInt(const json& obj, const std::string& ptr, const char* key, uint64_t& out, uint64_t min = 0) {
    const json* v = find(obj, key);
    if (!v) return;
    const std::string p = ptr + "/" + key;
    if (!v->is_number_integer()) return fail(p, "must be a non-negative integer, got " + shortDump(*v));
    if (!v->is_number_unsigned() && v->get<int64_t>() < 0)
      return fail(p, "must be >= " + std::to_string(min) + ", got " + shortDump(*v));
    const uint64_t u = v->get<uint64_t>();
    if (u < min) return fail(p, "must be >= " + std::to_string(min) + ", got " + shortDump(*v));
    out = u;
  }
  void boolean(const json& obj, const std::string& ptr, const char* key, bool& out) {
    const json* v = find(obj, key);
    if (!v) return;
    if (!v->is_boolean()) return fail(ptr + "/" + key, "must be true or false, got " + shortDump(*v));
    out = v->get<bool>();
  }
  void string(const json& obj, const std::string& ptr, const char* key, std::string& out) {
    const json* v = find(obj, key);
    if (!v) return;
    if (!v->is_string()) return fail(ptr + "/" + key, "must be a string, got " + shortDump(*v));
    out = v->get<std::string>();
  }
  // A fixed-size array of numbers, each within `lim`.
  template <int N, typename T>
  void numbers(const json& obj, const std::string& ptr, const char* key, glm::vec<N, T>& out, Limits lim = kAny) {
    const json* v = find(obj, key);
    if (!v) return;
    const std::string p = ptr + "/" + key;
    if (!v->is_array() || v->size() != size_t(N))
      return fail(p, "must be an array of " + std::to_string(N) + " numbers, got " + shortDump(*v));
    glm::vec<N, T> tmp;
    for (int i = 0; i < N; ++i) {
      const std::string pi = p + "/" + std::to_string(i);
      if constexpr (std::is_integral_v<T>) {
        if (!(*v)[i].is_number_integer()) return fail(pi, "must be an integer, got " + shortDump((*v)[i]));
        const int64_t x = (*v)[i].get<int64_t>();
        if (!lim.contains(double(x)) || x > std::numeric_limits<int>::max())
          return fail(pi, "must be " + lim.describe() + ", got " + shortDump((*v)[i]));
        tmp[i] = T(x);
      } else {
        double d = 0;
        numberValue((*v)[i], pi, d, lim);
        if (!ok()) return;
        tmp[i] = T(d);
      }
    }
    out = tmp;
  }

  static const json* find(const json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }

 private:
  void numberValue(const json& v, const std::string& p, double& out, Limits lim) {
    if (!ok()) return;
    if (!v.is_number()) return fail(p, "must be a number, got " + shortDump(v));
    const double d = v.get<double>();
    if (!std::isfinite(d) || std::abs(d) > std::numeric_limits<float>::max())
      return fail(p, "must be a finite number, got " + shortDump(v));
    if (!lim.contains(d)) return fail(p, "must be " + lim.describe() + ", got " + shortDump(v));
    out = d;
  }

  std::string file_;
  std::optional<Error> error_;
};

}  // namespace seed::detail
