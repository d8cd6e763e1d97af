// SPDX-License-Identifier: MIT
#include "engine/scene/tf_preset.h"

#include <cmath>
#include <limits>

#include "engine/base/atomic_file.h"
#include "engine/scene/json_limits.h"
#include "engine/scene/json_reader.h"

namespace seed {
namespace {

using detail::json;
using detail::Reader;

// Fields ParaView writes that do not change a volume rendering here: NaN voxels are never
// composited (NanColor, NanOpacity), the rest is provenance.
constexpr const char* kKeys[] = {"Name",       "ColorSpace", "RGBPoints",  "Points",  "NanColor",
                                 "NanOpacity", "Creator",    "DefaultMap", "License", "Source"};

// A flat list of numbers in groups of `stride`, each finite, groups sorted by their first number.
bool readFlat(Reader& r, const json& j, const std::string& p, size_t stride, const char* group,
              std::vector<double>& out) {
  if (!r.array(j, p)) return false;
  if (j.empty()) {
    r.fail(p, std::string("is an empty list; needs at least one point (") + group + ")");
    return false;
  }
  if (j.size() % stride != 0) {
    r.fail(p, "holds " + std::to_string(j.size()) + " numbers, not a multiple of " + std::to_string(stride) + " (" +
                  group + ")");
    return false;
  }
  out.assign(j.size(), 0.0);
  for (size_t i = 0; i < j.size(); ++i) {
    const std::string pi = p + "/" + std::to_string(i);
    if (!j[i].is_number()) {
      r.fail(pi, "must be a number, got " + detail::shortDump(j[i]));
      return false;
    }
    const double v = j[i].get<double>();
    if (!std::isfinite(v) || std::abs(v) > double(std::numeric_limits<float>::max())) {
      r.fail(pi, "must be a finite number within float range, got " + detail::shortDump(j[i]));
      return false;
    }
    out[i] = v;
    if (i % stride == 0 && i >= stride && v < out[i - stride]) {
      r.fail(pi, "x values must be sorted: " + detail::fmtNumber(v) + " after " + detail::fmtNumber(out[i - stride]));
      return false;
    }
  }
  return true;
}

bool inUnit(Reader& r, const std::string& p, size_t i, double v, const char* what) {
  if (v >= 0 && v <= 1) return true;
  r.fail(p + "/" + std::to_string(i), std::string(what) + " must be in [0, 1], got " + detail::fmtNumber(v));
  return false;
}

void readColors(Reader& r, const json& j, const std::string& p, TransferFunction& tf) {
  std::vector<double> v;
  if (!readFlat(r, j, p, 4, "x, r, g, b", v)) return;
  for (size_t i = 0; i < v.size(); i += 4) {
    for (size_t c = 1; c < 4; ++c)
      if (!inUnit(r, p, i + c, v[i + c], "a colour component")) return;
    tf.color.push_back({float(v[i]), glm::vec3(float(v[i + 1]), float(v[i + 2]), float(v[i + 3]))});
  }
}

// ParaView's (VTK's vtkPiecewiseFunction) segment from node k to k+1, with t in [0, 1] across it:
// t' = t < m ? t / 2m : 1/2 + (t - m) / 2(1 - m); sharpness s < 0.01 gives v0 + t' (v1 - v0),
// s > 0.99 gives v0 for t' < 1/2 else v1. Both are piecewise linear in x with a knot at m.
void readOpacities(Reader& r, const json& j, const std::string& p, TransferFunction& tf) {
  std::vector<double> v;
  if (!readFlat(r, j, p, 4, "x, opacity, midpoint, sharpness", v)) return;
  for (size_t i = 0; i < v.size(); i += 4) {
    if (!inUnit(r, p, i + 1, v[i + 1], "opacity") || !inUnit(r, p, i + 2, v[i + 2], "midpoint") ||
        !inUnit(r, p, i + 3, v[i + 3], "sharpness"))
      return;
    const double sharpness = v[i + 3];
    const bool last = i + 4 >= v.size();  // its midpoint and sharpness shape no segment
    if (!last && sharpness >= 0.01 && sharpness <= 0.99) {
      r.fail(p + "/" + std::to_string(i + 3),
             "sharpness " + detail::fmtNumber(sharpness) +
                 " is not supported: only < 0.01 (linear) and > 0.99 (a step) are piecewise linear; set it to 0 or 1");
      return;
    }
  }
  for (size_t i = 0; i < v.size(); i += 4) {
    const float x0 = float(v[i]), a0 = float(v[i + 1]);
    tf.opacity.push_back({x0, a0});
    if (i + 4 >= v.size()) break;
    const double m = v[i + 2], s = v[i + 3];
    const float x1 = float(v[i + 4]), a1 = float(v[i + 5]);
    const float xm = float(double(x0) + m * (double(x1) - double(x0)));
    if (s > 0.99) {
      tf.opacity.push_back({xm, a0});
      tf.opacity.push_back({xm, a1});
    } else if (m != 0.5) {
      tf.opacity.push_back({xm, float(0.5 * (double(a0) + double(a1)))});
    }
  }
}

NamedTransferFunction readPreset(Reader& r, const json& j, const std::string& p) {
  NamedTransferFunction out;
  if (!r.object(j, p,
                {kKeys[0], kKeys[1], kKeys[2], kKeys[3], kKeys[4], kKeys[5], kKeys[6], kKeys[7], kKeys[8], kKeys[9]}))
    return out;
  r.string(j, p, "Name", out.name);
  if (r.ok() && out.name.empty()) r.fail(p + "/Name", "is required (a non-empty string)");
  std::string space = "RGB";
  r.string(j, p, "ColorSpace", space);
  if (r.ok() && space != "RGB")
    r.fail(p + "/ColorSpace", "\"" + space +
                                  "\" is not supported: Seedlings interpolates colours in RGB; choose Color Space "
                                  "RGB in ParaView before exporting");
  const json* colors = Reader::find(j, "RGBPoints");
  const json* points = Reader::find(j, "Points");
  if (r.ok() && !colors) r.fail(p + "/RGBPoints", "is required (x, r, g, b, ...)");
  if (r.ok() && !points)
    r.fail(p + "/Points", "is required (x, opacity, midpoint, sharpness, ...): a colour map alone renders nothing");
  if (r.ok()) readColors(r, *colors, p + "/RGBPoints", out.tf);
  if (r.ok()) readOpacities(r, *points, p + "/Points", out.tf);
  return out;
}

Result<std::vector<NamedTransferFunction>> presetsFromJson(const json& j, const std::string& file) {
  if (!j.is_array())
    return Error{file, "", "must be a list of presets ([{\"Name\": ...}]), got " + detail::shortDump(j)};
  if (j.empty()) return Error{file, "", "is an empty list: no presets"};
  Reader r(file);
  std::vector<NamedTransferFunction> out;
  for (size_t i = 0; i < j.size() && r.ok(); ++i) {
    out.push_back(readPreset(r, j[i], "/" + std::to_string(i)));
    for (size_t k = 0; k < i && r.ok(); ++k)
      if (out[k].name == out[i].name)
        r.fail("/" + std::to_string(i) + "/Name",
               "\"" + out[i].name + "\" is preset " + std::to_string(k) + "'s name too");
  }
  if (!r.ok()) return r.error();
  return out;
}

}  // namespace

Result<std::vector<NamedTransferFunction>> paraViewPresetsFromText(const std::string& text, const std::string& file) {
  if (auto e = checkJsonLimits(text, file)) return *e;
  json j;
  try {
    j = json::parse(text);
  } catch (const std::exception& e) {
    return Error{file, "", detail::jsonReason(e)};
  }
  return presetsFromJson(j, file);
}

Result<std::vector<NamedTransferFunction>> readParaViewPresets(const std::filesystem::path& file) {
  Result<json> j = detail::readJsonFile(file);  // size and depth limits, syntax errors located
  if (!j) return j.error();
  return presetsFromJson(*j, file.string());
}

Result<std::string> paraViewPresetText(const std::string& name, const TransferFunction& tf) {
  if (tf.usesGradient())
    return Error{name, "gradientOpacity",
                 "a ParaView preset has no gradient opacity; remove it from the transfer function to export"};
  if (name.empty()) return Error{"", "Name", "a preset needs a name"};
  float lo = 0, hi = 1;
  if (!tf.opacity.empty()) {
    lo = tf.opacity.front().value;
    hi = tf.opacity.back().value;
  } else if (!tf.color.empty()) {
    lo = tf.color.front().value;
    hi = tf.color.back().value;
  }
  json rgb = json::array(), points = json::array();
  if (tf.color.empty()) {
    for (float x : {lo, hi}) rgb.insert(rgb.end(), {detail::num(x), 1.0, 1.0, 1.0});  // white, as evalColor
  } else {
    for (const ColorPoint& c : tf.color)
      rgb.insert(rgb.end(), {detail::num(c.value), detail::num(c.rgb.r), detail::num(c.rgb.g), detail::num(c.rgb.b)});
  }
  if (tf.opacity.empty()) {
    for (float x : {lo, hi}) points.insert(points.end(), {detail::num(x), 0.0, 0.5, 0.0});  // transparent
  } else {
    for (const OpacityPoint& o : tf.opacity)
      points.insert(points.end(), {detail::num(o.value), detail::num(o.opacity), 0.5, 0.0});
  }
  const json preset =
      json::array({json{{"Name", name}, {"ColorSpace", "RGB"}, {"RGBPoints", rgb}, {"Points", points}}});
  return detail::prettyJson(preset) + "\n";
}

Status writeParaViewPreset(const std::string& name, const TransferFunction& tf, const std::filesystem::path& file) {
  Result<std::string> text = paraViewPresetText(name, tf);
  if (!text) return Error{file.string(), text.error().field, text.error().reason};
  return writeFileAtomic(file, *text);
}

void usePresets(Session& session, const std::vector<NamedTransferFunction>& presets) {
  for (const NamedTransferFunction& p : presets) session.transferFunctions[p.name] = p.tf;
  if (!presets.empty()) session.activeTransferFunction = presets.front().name;
}

}  // namespace seed
