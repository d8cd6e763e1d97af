// SPDX-License-Identifier: MIT
#include "engine/scene/session_schema.h"

namespace seed::detail {
namespace {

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

}  // namespace

json cameraJson(const CameraPose& c) {
  return {{"azimuthDeg", num(c.azimuthDeg)},
          {"elevationDeg", num(c.elevationDeg)},
          {"zoom", num(c.zoom)},
          {"width", c.width},
          {"height", c.height},
          {"projection", projectionName(c.projection)},
          {"fovDeg", num(c.fovDeg)},
          {"distanceScale", num(c.distanceScale)}};
}

void readCamera(Reader& r, const json& j, const std::string& p, CameraPose& c) {
  if (!r.object(j, p,
                {"azimuthDeg", "elevationDeg", "zoom", "width", "height", "projection", "fovDeg", "distanceScale"}))
    return;
  r.number(j, p, "azimuthDeg", c.azimuthDeg);
  r.number(j, p, "elevationDeg", c.elevationDeg, closed(-90, 90));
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

json samplingJson(const Sampling& s) {
  const Sampling& sa = s;
  return {{"stepVoxels", num(sa.stepVoxels)},
          {"earlyTermination", num(sa.earlyTermination)},
          {"transparent",
           {{"enabled", sa.transparent.enabled}, {"lo", num(sa.transparent.lo)}, {"hi", num(sa.transparent.hi)}}}};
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

json shadingJson(const Shading& s) {
  json lights = json::array();
  for (const Light& l : s.lights)
    lights.push_back(
        {{"directionView", vec(l.directionView)}, {"color", vec(l.color)}, {"intensity", num(l.intensity)}});
  const Material& m = s.material;
  return {{"lights", lights},
          {"material",
           {{"ambient", num(m.ambient)},
            {"diffuse", num(m.diffuse)},
            {"specular", num(m.specular)},
            {"shininess", num(m.shininess)}}},
          {"background", vec(s.background)}};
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

json tfJson(const TransferFunction& tf) {
  json colors = json::array();
  for (const ColorPoint& c : tf.color) colors.push_back({{"value", num(c.value)}, {"rgb", vec(c.rgb)}});
  return {{"opacity", pointsJson(tf.opacity)}, {"color", colors}, {"gradientOpacity", pointsJson(tf.gradientOpacity)}};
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

json seedsJson(const std::vector<Seed>& seeds) {
  json out = json::array();
  for (const Seed& sd : seeds) {
    json j = {{sd.positionRas ? "positionRas" : "positionVoxel", vec(sd.positionRas.value_or(sd.positionVoxel))},
              {"mn", num(sd.mn)},
              {"mx", num(sd.mx)},
              {"radiusMm", num(sd.radiusMm)},
              {"enabled", sd.enabled},
              {"cut", cutName(sd.cut)}};
    // A plane facing the viewer (zero normal) writes no normal: files stay as they were.
    if (sd.cutNormalRas)
      j["cutNormalRas"] = vec(*sd.cutNormalRas);
    else if (sd.cutNormalMm != glm::vec3(0.0f))
      j["cutNormalMm"] = vec(sd.cutNormalMm);
    out.push_back(std::move(j));
  }
  return out;
}

void readSeeds(Reader& r, const json& j, const std::string& p, std::vector<Seed>& seeds) {
  if (!r.array(j, p)) return;
  for (size_t i = 0; i < j.size() && r.ok(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    const json& sj = j[i];
    Seed s;
    if (!r.object(
            sj, pi,
            {"positionVoxel", "positionRas", "mn", "mx", "radiusMm", "enabled", "cut", "cutNormalMm", "cutNormalRas"}))
      return;
    r.numbers(sj, pi, "positionVoxel", s.positionVoxel);
    if (Reader::find(sj, "positionRas")) {
      if (Reader::find(sj, "positionVoxel"))
        return r.fail(pi + "/positionRas",
                      "give the position once: positionVoxel (0-based voxel index) or positionRas (RAS mm), not both");
      glm::vec3 ras(0.0f);
      r.numbers(sj, pi, "positionRas", ras);
      s.positionRas = ras;
    }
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
    if (Reader::find(sj, "cutNormalRas") && Reader::find(sj, "cutNormalMm"))
      return r.fail(pi + "/cutNormalRas",
                    "give the cut plane's normal once: cutNormalMm (volume axes, mm) or cutNormalRas (RAS), not both");
    for (const char* field : {"cutNormalMm", "cutNormalRas"}) {
      if (!Reader::find(sj, field) || !r.ok()) continue;
      glm::vec3 n(0.0f);
      r.numbers(sj, pi, field, n);
      if (!r.ok()) return;
      const float len = glm::length(n);
      if (!(len > 1e-6f) || !std::isfinite(len))
        return r.fail(
            pi + "/" + field,
            "a plane normal needs a finite, non-zero length (leave the field out for a plane facing the viewer)");
      if (std::string(field) == "cutNormalRas")
        s.cutNormalRas = n / len;
      else
        s.cutNormalMm = n / len;
    }
    seeds.push_back(s);
  }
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
  if (!d.series.empty()) j["series"] = d.series;
  if (d.frame == kFrameMip) j["frame"] = "mip";
  if (d.frame > 0) j["frame"] = d.frame;
  return j;
}

void readDataset(Reader& r, const json& j, const std::string& p, DatasetSpec& d) {
  if (!r.object(j, p, {"source", "phantom", "raw", "series", "frame"})) return;
  r.string(j, p, "source", d.source);
  if (r.ok() && d.source.empty()) r.fail(p + "/source", "must not be empty");
  r.string(j, p, "series", d.series);
  if (const json* f = Reader::find(j, "frame"); f && r.ok()) {
    if (f->is_string() && f->get<std::string>() == "mip")
      d.frame = kFrameMip;
    else if (f->is_number_integer() && f->get<int64_t>() >= 0 && f->get<int64_t>() <= (int64_t(1) << 30))
      d.frame = int(f->get<int64_t>());
    else
      r.fail(p + "/frame", "must be a frame index >= 0 (0-based) or \"mip\", got " + f->dump().substr(0, 40));
  }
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

}  // namespace seed::detail
