// SPDX-License-Identifier: MIT
#include "engine/scene/session.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <regex>
#include <sstream>
#include <string_view>

#include "engine/base/atomic_file.h"
#include "engine/base/check.h"
#include "engine/scene/json_limits.h"

namespace seed {

const TransferFunction& Session::activeTf() const {
  auto it = transferFunctions.find(activeTransferFunction);
  SEED_CHECK(it != transferFunctions.end());
  return it->second;
}

namespace {

using json = nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kMaxImageSide = 16384;

// ---------------------------------------------------------------------------------------------
// Writing

// The shortest decimal that reads back as `f`, as a double, so files show 0.04 and not
// 0.039999999105930328 while sessionFromJson(toJson(s)) stays exact.
json num(float f) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, f);
  const double d = std::strtod(std::string(buf, res.ptr).c_str(), nullptr);
  return float(d) == f ? json(d) : json(double(f));
}
json vec(glm::vec3 v) { return json::array({num(v.x), num(v.y), num(v.z)}); }

const char* projectionName(Projection p) {
  switch (p) {
    case Projection::Orthographic:
      return "orthographic";
    case Projection::Perspective:
      return "perspective";
  }
  return "?";
}

const char* cutName(CutSide c) {
  switch (c) {
    case CutSide::None:
      return "none";
    case CutSide::KeepBehind:
      return "keepBehind";
    case CutSide::KeepFront:
      return "keepFront";
  }
  return "?";
}

json pointsJson(const std::vector<OpacityPoint>& points) {
  json a = json::array();
  for (const OpacityPoint& p : points) a.push_back({{"value", num(p.value)}, {"opacity", num(p.opacity)}});
  return a;
}

json tfJson(const TransferFunction& tf) {
  json colors = json::array();
  for (const ColorPoint& c : tf.color) colors.push_back({{"value", num(c.value)}, {"rgb", vec(c.rgb)}});
  return {{"opacity", pointsJson(tf.opacity)}, {"color", colors}, {"gradientOpacity", pointsJson(tf.gradientOpacity)}};
}

json datasetJson(const DatasetSpec& d) {
  json j = {{"source", d.source},
            {"phantom",
             {{"size", d.phantom.size},
              {"seed", d.phantom.seed},
              {"noiseSigma", num(d.phantom.noiseSigma)},
              {"dropouts", d.phantom.dropouts},
              {"branchLevels", d.phantom.branchLevels}}}};
  if (d.raw) {
    const RawSpec& r = *d.raw;
    j["raw"] = {{"dims", {r.dims.x, r.dims.y, r.dims.z}},
                {"type", scalarTypeName(r.type)},
                {"spacingMm", {r.spacingMm.x, r.spacingMm.y, r.spacingMm.z}},
                {"bigEndian", r.bigEndian},
                {"headerBytes", r.headerBytes}};
  }
  return j;
}

// ---------------------------------------------------------------------------------------------
// Reading: the first error wins; every reader is a no-op once one failed.

std::string fmtNumber(double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string shortDump(const json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string escapeToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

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
const Limits kAny{};
Limits greaterThan(double lo) { return {lo, kInf, true, false}; }
Limits atLeast(double lo) { return {lo, kInf, false, false}; }
Limits closed(double lo, double hi) { return {lo, hi, false, false}; }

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
    if (!v->is_number_unsigned()) {
      if (v->is_number_integer()) return fail(p, "must be >= " + std::to_string(min) + ", got " + shortDump(*v));
      return fail(p, "must be a non-negative integer, got " + shortDump(*v));
    }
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

void readCamera(Reader& r, const json& j, const std::string& p, CameraPose& c) {
  if (!r.object(j, p,
                {"azimuthDeg", "elevationDeg", "zoom", "width", "height", "projection", "fovDeg", "distanceScale"}))
    return;
  r.number(j, p, "azimuthDeg", c.azimuthDeg);
  r.number(j, p, "elevationDeg", c.elevationDeg, closed(-89, 89));
  r.number(j, p, "zoom", c.zoom, greaterThan(0));
  r.integer(j, p, "width", c.width, closed(1, kMaxImageSide));
  r.integer(j, p, "height", c.height, closed(1, kMaxImageSide));
  std::string projection = projectionName(c.projection);
  r.string(j, p, "projection", projection);
  if (projection == "orthographic")
    c.projection = Projection::Orthographic;
  else if (projection == "perspective")
    c.projection = Projection::Perspective;
  else
    r.fail(p + "/projection", "must be \"orthographic\" or \"perspective\", got \"" + projection + "\"");
  r.number(j, p, "fovDeg", c.fovDeg, Limits{0, 170, true, true});
  r.number(j, p, "distanceScale", c.distanceScale, greaterThan(0));
}

void readSampling(Reader& r, const json& j, const std::string& p, Sampling& s) {
  if (!r.object(j, p, {"stepVoxels", "earlyTermination", "transparent"})) return;
  r.number(j, p, "stepVoxels", s.stepVoxels, greaterThan(0));
  r.number(j, p, "earlyTermination", s.earlyTermination, Limits{0, 1, true, false});
  if (const json* t = Reader::find(j, "transparent")) {
    const std::string pt = p + "/transparent";
    if (!r.object(*t, pt, {"enabled", "lo", "hi"})) return;
    r.boolean(*t, pt, "enabled", s.transparent.enabled);
    r.number(*t, pt, "lo", s.transparent.lo);
    r.number(*t, pt, "hi", s.transparent.hi);
    if (r.ok() && s.transparent.hi < s.transparent.lo)
      r.fail(pt + "/hi", "must be >= lo (" + fmtNumber(s.transparent.lo) + "), got " + fmtNumber(s.transparent.hi));
  }
}

void readShading(Reader& r, const json& j, const std::string& p, Shading& s) {
  if (!r.object(j, p, {"lights", "material", "background"})) return;
  if (const json* lights = Reader::find(j, "lights")) {
    const std::string pl = p + "/lights";
    if (!r.array(*lights, pl)) return;
    s.lights.clear();
    for (size_t i = 0; i < lights->size() && r.ok(); ++i) {
      const std::string pi = pl + "/" + std::to_string(i);
      const json& lj = (*lights)[i];
      Light light;
      if (!r.object(lj, pi, {"directionView", "color", "intensity"})) return;
      r.numbers(lj, pi, "directionView", light.directionView);
      if (r.ok() && glm::dot(light.directionView, light.directionView) < 1e-12f)
        r.fail(pi + "/directionView", "must be a nonzero vector");
      r.numbers(lj, pi, "color", light.color, atLeast(0));
      r.number(lj, pi, "intensity", light.intensity, atLeast(0));
      s.lights.push_back(light);
    }
  }
  if (const json* m = Reader::find(j, "material")) {
    const std::string pm = p + "/material";
    if (!r.object(*m, pm, {"ambient", "diffuse", "specular", "shininess"})) return;
    r.number(*m, pm, "ambient", s.material.ambient, atLeast(0));
    r.number(*m, pm, "diffuse", s.material.diffuse, atLeast(0));
    r.number(*m, pm, "specular", s.material.specular, atLeast(0));
    r.number(*m, pm, "shininess", s.material.shininess, atLeast(0));
  }
  r.numbers(j, p, "background", s.background, closed(0, 1));
}

void readOpacityPoints(Reader& r, const json& j, const std::string& p, std::vector<OpacityPoint>& out,
                       Limits valueLimits) {
  if (!r.array(j, p)) return;
  out.clear();
  for (size_t i = 0; i < j.size() && r.ok(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    OpacityPoint pt;
    if (!r.object(j[i], pi, {"value", "opacity"})) return;
    r.number(j[i], pi, "value", pt.value, valueLimits);
    r.number(j[i], pi, "opacity", pt.opacity, closed(0, 1));
    if (r.ok() && !out.empty() && pt.value < out.back().value)
      r.fail(pi + "/value",
             "points must be sorted by value: " + fmtNumber(pt.value) + " after " + fmtNumber(out.back().value));
    out.push_back(pt);
  }
}

void readTransferFunction(Reader& r, const json& j, const std::string& p, TransferFunction& tf) {
  if (!r.object(j, p, {"opacity", "color", "gradientOpacity"})) return;
  if (const json* o = Reader::find(j, "opacity")) readOpacityPoints(r, *o, p + "/opacity", tf.opacity, kAny);
  if (const json* c = Reader::find(j, "color")) {
    const std::string pc = p + "/color";
    if (!r.array(*c, pc)) return;
    for (size_t i = 0; i < c->size() && r.ok(); ++i) {
      const std::string pi = pc + "/" + std::to_string(i);
      ColorPoint pt;
      if (!r.object((*c)[i], pi, {"value", "rgb"})) return;
      r.number((*c)[i], pi, "value", pt.value);
      r.numbers((*c)[i], pi, "rgb", pt.rgb, closed(0, 1));
      if (r.ok() && !tf.color.empty() && pt.value < tf.color.back().value)
        r.fail(pi + "/value",
               "points must be sorted by value: " + fmtNumber(pt.value) + " after " + fmtNumber(tf.color.back().value));
      tf.color.push_back(pt);
    }
  }
  if (const json* g = Reader::find(j, "gradientOpacity"))
    readOpacityPoints(r, *g, p + "/gradientOpacity", tf.gradientOpacity, atLeast(0));
}

void readSeeds(Reader& r, const json& j, const std::string& p, std::vector<Seed>& seeds) {
  if (!r.array(j, p)) return;
  for (size_t i = 0; i < j.size() && r.ok(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    const json& sj = j[i];
    Seed s;
    if (!r.object(sj, pi, {"positionVoxel", "mn", "mx", "radiusMm", "enabled", "cut"})) return;
    r.numbers(sj, pi, "positionVoxel", s.positionVoxel);
    r.number(sj, pi, "mn", s.mn, closed(0, 1));
    r.number(sj, pi, "mx", s.mx, closed(0, 1));
    r.number(sj, pi, "radiusMm", s.radiusMm, atLeast(0));
    r.boolean(sj, pi, "enabled", s.enabled);
    std::string cut = cutName(s.cut);
    r.string(sj, pi, "cut", cut);
    if (cut == "none")
      s.cut = CutSide::None;
    else if (cut == "keepBehind")
      s.cut = CutSide::KeepBehind;
    else if (cut == "keepFront")
      s.cut = CutSide::KeepFront;
    else
      r.fail(pi + "/cut", "must be \"none\", \"keepBehind\" or \"keepFront\", got \"" + cut + "\"");
    seeds.push_back(s);
  }
}

const char* materialSourceName(MaterialSource m) {
  switch (m) {
    case MaterialSource::ValueRange:
      return "valueRange";
    case MaterialSource::OpacityMap:
      return "opacityMap";
  }
  return "?";
}

void readSeedling(Reader& r, const json& sj, const std::string& pi, Seedling& s) {
  if (!r.object(sj, pi, {"growth", "matte"})) return;
  if (const json* gj = Reader::find(sj, "growth")) {
    const std::string pg = pi + "/growth";
    GrowthSettings& g = s.growth;
    if (!r.object(*gj, pg,
                  {"seedVoxel", "weights", "material", "positionFalloffMm", "eligibility", "valueRange", "maxVoxels",
                   "priorityFloor"}))
      return;
    r.numbers(*gj, pg, "seedVoxel", g.seedVoxel, atLeast(0));
    if (const json* wj = Reader::find(*gj, "weights")) {
      const std::string pw = pg + "/weights";
      if (!r.object(*wj, pw, {"classification", "gradient", "position", "vesselness"})) return;
      r.number(*wj, pw, "classification", g.weights.classification, atLeast(0));
      r.number(*wj, pw, "gradient", g.weights.gradient, atLeast(0));
      r.number(*wj, pw, "position", g.weights.position, atLeast(0));
      r.number(*wj, pw, "vesselness", g.weights.vesselness, atLeast(0));
      if (r.ok() && !(g.weights.sum() > 0)) r.fail(pw, "at least one weight must be > 0");
    }
    if (const json* mj = Reader::find(*gj, "material")) {
      const std::string pm = pg + "/material";
      TargetMaterial& m = g.material;
      if (!r.object(*mj, pm, {"source", "lo", "hi", "softness", "opacityMap"})) return;
      std::string source = materialSourceName(m.source);
      r.string(*mj, pm, "source", source);
      if (source == "valueRange")
        m.source = MaterialSource::ValueRange;
      else if (source == "opacityMap")
        m.source = MaterialSource::OpacityMap;
      else
        r.fail(pm + "/source", "must be \"valueRange\" or \"opacityMap\", got \"" + source + "\"");
      r.number(*mj, pm, "lo", m.lo);
      r.number(*mj, pm, "hi", m.hi);
      if (r.ok() && m.hi < m.lo) r.fail(pm + "/hi", "must be >= lo (" + fmtNumber(m.lo) + "), got " + fmtNumber(m.hi));
      r.number(*mj, pm, "softness", m.softness, atLeast(0));
      if (const json* oj = Reader::find(*mj, "opacityMap"))
        readTransferFunction(r, *oj, pm + "/opacityMap", m.opacityMap);
      if (r.ok() && m.source == MaterialSource::OpacityMap && m.opacityMap.opacity.empty())
        r.fail(pm + "/opacityMap", "an opacityMap material needs opacity points");
    }
    r.number(*gj, pg, "positionFalloffMm", g.positionFalloffMm, greaterThan(0));
    r.number(*gj, pg, "eligibility", g.eligibility, closed(0, 1));
    if (const json* vj = Reader::find(*gj, "valueRange")) {
      const std::string pv = pg + "/valueRange";
      if (!r.object(*vj, pv, {"enabled", "lo", "hi"})) return;
      r.boolean(*vj, pv, "enabled", g.useValueRange);
      r.number(*vj, pv, "lo", g.rangeLo);
      r.number(*vj, pv, "hi", g.rangeHi);
      if (r.ok() && g.rangeHi < g.rangeLo)
        r.fail(pv + "/hi", "must be >= lo (" + fmtNumber(g.rangeLo) + "), got " + fmtNumber(g.rangeHi));
    }
    uint64_t maxVoxels = uint64_t(g.maxVoxels);
    r.unsignedInt(*gj, pg, "maxVoxels", maxVoxels);
    if (r.ok() && maxVoxels > (uint64_t(1) << 32))
      r.fail(pg + "/maxVoxels", "must be <= 4294967296, got " + std::to_string(maxVoxels));
    g.maxVoxels = int64_t(maxVoxels);
    r.number(*gj, pg, "priorityFloor", g.priorityFloor, closed(0, 1));
  }
  if (const json* mj = Reader::find(sj, "matte")) {
    const std::string pm = pi + "/matte";
    SeedlingMatte& m = s.matte;
    if (!r.object(*mj, pm, {"mn", "mx", "radiusMm", "tint", "tintStrength", "enabled"})) return;
    r.number(*mj, pm, "mn", m.mn, closed(0, 1));
    r.number(*mj, pm, "mx", m.mx, closed(0, 1));
    r.number(*mj, pm, "radiusMm", m.radiusMm, atLeast(0));
    r.numbers(*mj, pm, "tint", m.tint, closed(0, 1));
    r.number(*mj, pm, "tintStrength", m.tintStrength, closed(0, 1));
    r.boolean(*mj, pm, "enabled", m.enabled);
  }
}

void readSeedlings(Reader& r, const json& j, const std::string& p, std::vector<Seedling>& out) {
  if (!r.array(j, p)) return;
  for (size_t i = 0; i < j.size() && r.ok(); ++i) {
    Seedling s;
    readSeedling(r, j[i], p + "/" + std::to_string(i), s);
    out.push_back(s);
  }
}

void readDataset(Reader& r, const json& j, const std::string& p, DatasetSpec& d) {
  if (!r.object(j, p, {"source", "phantom", "raw"})) return;
  r.string(j, p, "source", d.source);
  if (r.ok() && d.source.empty()) r.fail(p + "/source", "must not be empty");
  if (const json* ph = Reader::find(j, "phantom")) {
    const std::string pp = p + "/phantom";
    if (!r.object(*ph, pp, {"size", "seed", "noiseSigma", "dropouts", "branchLevels"})) return;
    r.integer(*ph, pp, "size", d.phantom.size, closed(16, 1024));
    r.unsignedInt(*ph, pp, "seed", d.phantom.seed);
    r.number(*ph, pp, "noiseSigma", d.phantom.noiseSigma, closed(0, 10));
    r.integer(*ph, pp, "dropouts", d.phantom.dropouts, closed(0, 1000));
    r.integer(*ph, pp, "branchLevels", d.phantom.branchLevels, closed(0, 8));
  }
  if (const json* raw = Reader::find(j, "raw")) {
    const std::string pr = p + "/raw";
    if (raw->is_null()) return;
    if (!r.object(*raw, pr, {"dims", "type", "spacingMm", "bigEndian", "headerBytes"})) return;
    RawSpec spec;
    r.numbers(*raw, pr, "dims", spec.dims, atLeast(1));
    if (r.ok() && !Reader::find(*raw, "dims")) r.fail(pr + "/dims", "required for raw volumes");
    std::string type = scalarTypeName(spec.type);
    r.string(*raw, pr, "type", type);
    bool known = false;
    std::string names;
    for (ScalarType t : {ScalarType::U8, ScalarType::I16, ScalarType::U16, ScalarType::F32}) {
      names += (names.empty() ? "" : ", ") + std::string(scalarTypeName(t));
      if (type == scalarTypeName(t)) {
        spec.type = t;
        known = true;
      }
    }
    if (!known) r.fail(pr + "/type", "must be one of " + names + ", got \"" + type + "\"");
    r.numbers(*raw, pr, "spacingMm", spec.spacingMm, greaterThan(0));
    r.boolean(*raw, pr, "bigEndian", spec.bigEndian);
    r.unsignedInt(*raw, pr, "headerBytes", spec.headerBytes);
    d.raw = spec;
  }
}

// requireTf: sessionFromJson insists on at least one TF; openSessionOrVolume may fill them
// from the volume's presets when the file has none.
Result<Session> parseSession(const json& j, const std::string& file, bool requireTf) {
  Reader r(file);
  Session s;
  if (!r.object(j, "",
                {"dataset", "camera", "sampling", "shading", "transferFunctions", "activeTransferFunction", "seeds",
                 "seedlings", "seedlingCache", "memoryBudgetBytes", "threads"}))
    return r.error();
  if (const json* d = Reader::find(j, "dataset")) readDataset(r, *d, "/dataset", s.dataset);
  if (const json* c = Reader::find(j, "camera")) readCamera(r, *c, "/camera", s.camera);
  if (const json* sa = Reader::find(j, "sampling")) readSampling(r, *sa, "/sampling", s.sampling);
  if (const json* sh = Reader::find(j, "shading")) readShading(r, *sh, "/shading", s.shading);
  if (const json* tfs = Reader::find(j, "transferFunctions")) {
    if (r.ok() && !tfs->is_object())
      r.fail("/transferFunctions", "must be an object of named transfer functions, got " + shortDump(*tfs));
    if (r.ok()) {
      for (const auto& [name, tj] : tfs->items()) {
        if (!r.ok()) break;
        readTransferFunction(r, tj, "/transferFunctions/" + escapeToken(name), s.transferFunctions[name]);
      }
    }
  }
  r.string(j, "", "activeTransferFunction", s.activeTransferFunction);
  if (const json* seeds = Reader::find(j, "seeds")) readSeeds(r, *seeds, "/seeds", s.seeds);
  if (const json* sl = Reader::find(j, "seedlings")) readSeedlings(r, *sl, "/seedlings", s.seedlings);
  if (const json* sc = Reader::find(j, "seedlingCache")) {
    if (r.object(*sc, "/seedlingCache", {"maxDistanceMm"}))
      r.number(*sc, "/seedlingCache", "maxDistanceMm", s.seedlingMaxDistanceMm, Limits{0, 1e6, true, false});
  }
  r.unsignedInt(j, "", "memoryBudgetBytes", s.memoryBudgetBytes, 1);
  r.integer(j, "", "threads", s.threads, closed(0, 4096));
  if (!r.ok()) return r.error();
  if (s.transferFunctions.empty()) {
    if (requireTf) return Error{file, "/transferFunctions", "must name at least one transfer function"};
  } else if (!s.transferFunctions.count(s.activeTransferFunction)) {
    std::string names;
    for (const auto& [name, tf] : s.transferFunctions) names += (names.empty() ? "" : ", ") + name;
    return Error{file, "/activeTransferFunction",
                 "no transfer function named \"" + s.activeTransferFunction + "\" (have: " + names + ")"};
  }
  return s;
}

// nlohmann's what() is "[json.exception.type_error.302] message"; users need the message.
std::string jsonReason(const std::exception& e) {
  std::string w = e.what();
  if (!w.empty() && w[0] == '[') {
    auto close = w.find("] ");
    if (close != std::string::npos) w = w.substr(close + 2);
  }
  return w;
}

Result<json> readJsonFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string(), "", std::string("cannot open: ") + std::strerror(errno)};
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(file, ec);
  if (auto e = checkJsonSize(ec ? 0 : bytes, file.string())) return *e;  // before reading it all
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (auto e = checkJsonLimits(text, file.string())) return *e;
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::string w = jsonReason(e);
    static const std::regex kLocated(R"(line (\d+), column (\d+): (.*))");
    std::smatch m;
    if (std::regex_search(w, m, kLocated))
      return Error{file.string(), "", "line " + m[1].str() + ", column " + m[2].str() + ": " + m[3].str()};
    // No location in the message: derive it from the byte offset.
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return Error{file.string(), "", "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + w};
  } catch (const std::exception& e) {
    return Error{file.string(), "", jsonReason(e)};
  }
}

bool isJsonPath(const std::string& arg) {
  std::string ext = std::filesystem::path(arg).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".json";
}

bool isBuiltinSource(const std::string& s) { return s == "phantom" || s == "slab" || s == "sphere"; }

constexpr int kAnalyticSize = 64;

// One-line form: {"a": 1, "b": [1, 2]}.
void writeInline(const json& j, std::string& out) {
  if (j.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [key, value] : j.items()) {
      out += first ? "" : ", ";
      first = false;
      out += json(key).dump() + ": ";
      writeInline(value, out);
    }
    out += '}';
  } else if (j.is_array()) {
    out += '[';
    for (size_t i = 0; i < j.size(); ++i) {
      out += i ? ", " : "";
      writeInline(j[i], out);
    }
    out += ']';
  } else {
    out += j.dump();
  }
}

// Scalars, arrays of scalars, and small objects of those (points, lights) fit on one line.
bool fitsOnOneLine(const json& j) {
  if (j.is_primitive()) return true;
  auto flat = [](const json& x) {
    return x.is_primitive() ||
           (x.is_array() && std::all_of(x.begin(), x.end(), [](const json& e) { return e.is_primitive(); }));
  };
  if (j.is_array()) return flat(j);
  if (!std::all_of(j.begin(), j.end(), flat)) return false;
  std::string s;
  writeInline(j, s);
  return s.size() <= 96;
}

// Two-space indented JSON that keeps points and vectors on one line, so session files stay
// short enough to edit by hand. Same value as dump(2).
void writePretty(const json& j, int indent, std::string& out) {
  if (fitsOnOneLine(j) || j.empty()) return writeInline(j, out);
  const std::string pad(size_t(indent + 2), ' ');
  const bool object = j.is_object();
  out += object ? "{\n" : "[\n";
  size_t i = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++i) {
    out += pad;
    if (object) out += json(it.key()).dump() + ": ";
    writePretty(*it, indent + 2, out);
    out += i + 1 < j.size() ? ",\n" : "\n";
  }
  out += std::string(size_t(indent), ' ') + (object ? "}" : "]");
}

}  // namespace

// ---------------------------------------------------------------------------------------------

nlohmann::json toJson(const Seedling& sl) {
  const GrowthSettings& g = sl.growth;
  const TargetMaterial& m = g.material;
  json material = {
      {"source", materialSourceName(m.source)}, {"lo", num(m.lo)}, {"hi", num(m.hi)}, {"softness", num(m.softness)}};
  if (!(m.opacityMap == TransferFunction{})) material["opacityMap"] = tfJson(m.opacityMap);
  const SeedlingMatte& mt = sl.matte;
  return json({{"growth",
                {{"seedVoxel", {g.seedVoxel.x, g.seedVoxel.y, g.seedVoxel.z}},
                 {"weights",
                  {{"classification", num(g.weights.classification)},
                   {"gradient", num(g.weights.gradient)},
                   {"position", num(g.weights.position)},
                   {"vesselness", num(g.weights.vesselness)}}},
                 {"material", material},
                 {"positionFalloffMm", num(g.positionFalloffMm)},
                 {"eligibility", num(g.eligibility)},
                 {"valueRange", {{"enabled", g.useValueRange}, {"lo", num(g.rangeLo)}, {"hi", num(g.rangeHi)}}},
                 {"maxVoxels", uint64_t(std::max<int64_t>(0, g.maxVoxels))},
                 {"priorityFloor", num(g.priorityFloor)}}},
               {"matte",
                {{"mn", num(mt.mn)},
                 {"mx", num(mt.mx)},
                 {"radiusMm", num(mt.radiusMm)},
                 {"tint", vec(mt.tint)},
                 {"tintStrength", num(mt.tintStrength)},
                 {"enabled", mt.enabled}}}});
}

Result<Seedling> seedlingFromJson(const nlohmann::json& j, const std::string& file, const std::string& pointer) {
  Reader r(file);
  Seedling s;
  readSeedling(r, j, pointer, s);
  if (!r.ok()) return r.error();
  return s;
}

nlohmann::json toJson(const Session& s) {
  json j;
  j["dataset"] = datasetJson(s.dataset);
  const CameraPose& c = s.camera;
  j["camera"] = {{"azimuthDeg", num(c.azimuthDeg)},
                 {"elevationDeg", num(c.elevationDeg)},
                 {"zoom", num(c.zoom)},
                 {"width", c.width},
                 {"height", c.height},
                 {"projection", projectionName(c.projection)},
                 {"fovDeg", num(c.fovDeg)},
                 {"distanceScale", num(c.distanceScale)}};
  const Sampling& sa = s.sampling;
  j["sampling"] = {
      {"stepVoxels", num(sa.stepVoxels)},
      {"earlyTermination", num(sa.earlyTermination)},
      {"transparent",
       {{"enabled", sa.transparent.enabled}, {"lo", num(sa.transparent.lo)}, {"hi", num(sa.transparent.hi)}}}};
  json lights = json::array();
  for (const Light& l : s.shading.lights)
    lights.push_back(
        {{"directionView", vec(l.directionView)}, {"color", vec(l.color)}, {"intensity", num(l.intensity)}});
  const Material& m = s.shading.material;
  j["shading"] = {{"lights", lights},
                  {"material",
                   {{"ambient", num(m.ambient)},
                    {"diffuse", num(m.diffuse)},
                    {"specular", num(m.specular)},
                    {"shininess", num(m.shininess)}}},
                  {"background", vec(s.shading.background)}};
  json tfs = json::object();
  for (const auto& [name, tf] : s.transferFunctions) tfs[name] = tfJson(tf);
  j["transferFunctions"] = tfs;
  j["activeTransferFunction"] = s.activeTransferFunction;
  json seeds = json::array();
  for (const Seed& sd : s.seeds)
    seeds.push_back({{"positionVoxel", vec(sd.positionVoxel)},
                     {"mn", num(sd.mn)},
                     {"mx", num(sd.mx)},
                     {"radiusMm", num(sd.radiusMm)},
                     {"enabled", sd.enabled},
                     {"cut", cutName(sd.cut)}});
  j["seeds"] = seeds;
  json seedlings = json::array();
  for (const Seedling& sl : s.seedlings) seedlings.push_back(toJson(sl));
  // Absent means none / the default, which keeps files of sessions without seedlings unchanged.
  if (!seedlings.empty()) j["seedlings"] = seedlings;
  if (!seedlings.empty() || s.seedlingMaxDistanceMm != Session{}.seedlingMaxDistanceMm)
    j["seedlingCache"] = {{"maxDistanceMm", num(s.seedlingMaxDistanceMm)}};
  j["memoryBudgetBytes"] = s.memoryBudgetBytes;
  j["threads"] = s.threads;
  return j;
}

Result<Session> sessionFromJson(const nlohmann::json& j, const std::string& file) {
  return parseSession(j, file, true);
}

Result<Session> loadSession(const std::filesystem::path& file) {
  Result<json> j = readJsonFile(file);
  if (!j) return j.error();
  return sessionFromJson(*j, file.string());
}

Status saveSession(const Session& session, const std::filesystem::path& file) {
  std::string text;
  writePretty(toJson(session), 0, text);
  text += "\n";
  return writeFileAtomic(file, text);
}

Status applyOverride(nlohmann::json& sessionJson, const std::string& assignment) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos) return Error{"--set", assignment, "expected /json/pointer=VALUE"};
  const std::string pointer = assignment.substr(0, eq);
  const std::string text = assignment.substr(eq + 1);
  if (pointer.empty() || pointer[0] != '/')
    return Error{"--set", pointer, "a JSON pointer starts with '/', e.g. /camera/width=64"};
  if (auto e = checkJsonLimits(text, "--set")) return Error{"--set", pointer, e->reason};
  json value = json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  try {
    sessionJson[json::json_pointer(pointer)] = std::move(value);
  } catch (const json::exception& e) {
    return Error{"--set", pointer, jsonReason(e)};
  }
  return okStatus();
}

Session defaultSessionFor(const Volume& volume, const std::string& source) {
  Session s;
  s.dataset.source = source;
  float lo = float(volume.minValue()), hi = float(volume.maxValue());
  if (!(hi > lo)) hi = lo + 1;
  if (source == "slab" || source == "sphere") {
    // Signed distances in mm: an opaque (or faint) medium inside, nothing beyond 1 mm outside.
    const float edge = std::min(1.0f, hi);
    auto medium = [&](float opacity) {
      TransferFunction tf;
      tf.opacity = {{lo, opacity}, {0.0f, opacity}, {edge, 0.0f}, {hi, 0.0f}};
      if (edge >= hi) tf.opacity.pop_back();
      tf.color = {{lo, glm::vec3(0.9f, 0.8f, 0.7f)}, {hi, glm::vec3(0.9f, 0.8f, 0.7f)}};
      return tf;
    };
    s.transferFunctions["opaque"] = medium(1.0f);
    s.transferFunctions["translucent"] = medium(0.05f);
    s.sampling.transparent = {edge < hi, edge, hi};
  } else {
    const std::string preset = source == "phantom" ? "mra-vessels" : "mri-brain";
    TransferFunction opaque, translucent;
    const bool found = presetTransferFunction(preset, lo, hi, opaque) &&
                       presetTransferFunction(preset + "-translucent", lo, hi, translucent);
    SEED_CHECK(found);
    s.transferFunctions["opaque"] = opaque;
    s.transferFunctions["translucent"] = translucent;
    s.sampling.transparent = {true, lo, lo + 0.15f * (hi - lo)};
  }
  s.activeTransferFunction = "opaque";
  s.camera = CameraPose{};
  s.camera.width = s.camera.height = 512;
  s.camera.projection = Projection::Orthographic;
  // The Pareto choices of docs/accuracy.md for the built-in scenes. A volume opened without a
  // session gets ch2's (a whole-head 1 mm MRI): the 1-voxel step keeps its translucent
  // re-composite within 30 frames/s, and early termination at 0.999 is invisible on every volume
  // measured.
  const bool slab = source == "slab", sphere = source == "sphere", phantom = source == "phantom";
  s.sampling.stepVoxels = slab ? 2.0f : phantom ? 0.25f : 1.0f;
  s.sampling.earlyTermination = slab || sphere || phantom ? 0.99f : 0.999f;
  s.shading = Shading{};  // one headlight
  return s;
}

Result<std::shared_ptr<const Volume>> loadDataset(const DatasetSpec& spec, const std::filesystem::path& baseDir,
                                                  const ReadOptions& options) {
  try {
    if (spec.source == "phantom")
      return std::shared_ptr<const Volume>(std::make_shared<Volume>(makeVesselPhantom(spec.phantom).volume));
    if (spec.source == "slab")
      return std::shared_ptr<const Volume>(
          std::make_shared<Volume>(makeSlabVolume(glm::ivec3(kAnalyticSize), glm::dvec3(1.0), 10.0f)));
    if (spec.source == "sphere")
      return std::shared_ptr<const Volume>(
          std::make_shared<Volume>(makeSphereVolume(glm::ivec3(kAnalyticSize), glm::dvec3(1.0), 20.0f)));
    std::filesystem::path file = resolveAlias(spec.source);
    if (file.empty()) {
      file = spec.source;
      if (file.is_relative()) file = baseDir / file;
    }
    Result<Volume> v = spec.raw ? readRawVolume(file, *spec.raw, options) : readVolume(file, options);
    if (!v) return v.error();
    return std::shared_ptr<const Volume>(std::make_shared<Volume>(std::move(v).value()));
  } catch (const std::bad_alloc&) {
    return Error{spec.source, "", "out of memory while loading the volume"};
  }
}

Result<LoadedSession> openSessionOrVolume(const std::string& arg, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  LoadedSession out;
  if (isJsonPath(arg)) {
    Result<json> j = readJsonFile(arg);
    if (!j) return j.error();
    for (const std::string& o : overrides) {
      Status st = applyOverride(*j, o);
      if (!st) return st.error();
    }
    Result<Session> s = parseSession(*j, arg, false);
    if (!s) return s.error();
    out.session = std::move(s).value();
    out.sessionFile = arg;
    auto volume =
        loadDataset(out.session.dataset, fs::path(arg).parent_path(), ReadOptions{out.session.memoryBudgetBytes});
    if (!volume) return volume.error();
    out.volume = std::move(volume).value();
    if (out.session.transferFunctions.empty()) {
      out.session.transferFunctions = defaultSessionFor(*out.volume, out.session.dataset.source).transferFunctions;
      if (!out.session.transferFunctions.count(out.session.activeTransferFunction))
        return Error{
            arg, "/activeTransferFunction",
            "no transfer function named \"" + out.session.activeTransferFunction + "\" (have: opaque, translucent)"};
    }
    return out;
  }

  DatasetSpec spec;
  if (isBuiltinSource(arg) || !resolveAlias(arg).empty()) {
    spec.source = arg;
  } else {
    std::error_code ec;
    fs::path abs = fs::absolute(arg, ec);
    spec.source = (ec ? fs::path(arg) : abs.lexically_normal()).string();
  }
  auto volume = loadDataset(spec, fs::current_path(), ReadOptions{});
  if (!volume) return volume.error();
  out.volume = std::move(volume).value();
  out.session = defaultSessionFor(*out.volume, spec.source);
  if (!overrides.empty()) {
    json j = toJson(out.session);
    for (const std::string& o : overrides) {
      Status st = applyOverride(j, o);
      if (!st) return st.error();
    }
    Result<Session> s = sessionFromJson(j, arg);
    if (!s) return s.error();
    out.session = std::move(s).value();
    if (!(out.session.dataset == spec) || out.session.memoryBudgetBytes != Session{}.memoryBudgetBytes) {
      auto again = loadDataset(out.session.dataset, fs::current_path(), ReadOptions{out.session.memoryBudgetBytes});
      if (!again) return again.error();
      out.volume = std::move(again).value();
    }
  }
  return out;
}

}  // namespace seed
