// SPDX-License-Identifier: MIT
// The seedling part of the session schema: growth settings, matte and timeline.
#include "engine/scene/session_schema.h"

namespace seed::detail {
namespace {

const char* materialSourceName(MaterialSource m) {
  switch (m) {
    case MaterialSource::ValueRange:
      return "valueRange";
    case MaterialSource::OpacityMap:
      return "opacityMap";
  }
  return "?";
}

}  // namespace

json growthJson(const GrowthSettings& g) {
  const TargetMaterial& m = g.material;
  json material = {
      {"source", materialSourceName(m.source)}, {"lo", num(m.lo)}, {"hi", num(m.hi)}, {"softness", num(m.softness)}};
  if (!(m.opacityMap == TransferFunction{})) material["opacityMap"] = tfJson(m.opacityMap);
  if (m.halfMaximum) material["halfMaximum"] = true;
  json j({{"weights",
           {{"classification", num(g.weights.classification)},
            {"gradient", num(g.weights.gradient)},
            {"position", num(g.weights.position)},
            {"vesselness", num(g.weights.vesselness)}}},
          {"material", material},
          {"positionFalloffMm", num(g.positionFalloffMm)},
          {"eligibility", num(g.eligibility)},
          {"valueRange", {{"enabled", g.useValueRange}, {"lo", num(g.rangeLo)}, {"hi", num(g.rangeHi)}}},
          {"maxVoxels", uint64_t(std::max<int64_t>(0, g.maxVoxels))},
          {"priorityFloor", num(g.priorityFloor)}});
  // Written only when on, so sessions without leak control stay as they were.
  if (g.leakAfterVoxels > 0)
    j["leakControl"] = {{"afterVoxels", uint64_t(g.leakAfterVoxels)},
                        {"window", uint64_t(g.leakWindow)},
                        {"collapse", num(g.leakCollapse)},
                        {"patience", uint64_t(g.leakPatience)}};
  if (g.gapVoxels > 0) j["bridge"] = {{"gapVoxels", g.gapVoxels}, {"fillLines", g.gapFillLines}};
  if (g.seedRas)
    j["seedRas"] = vec(*g.seedRas);
  else
    j["seedVoxel"] = {g.seedVoxel.x, g.seedVoxel.y, g.seedVoxel.z};
  return j;
}

void readGrowth(Reader& r, const json& gjRef, const std::string& pg, GrowthSettings& g) {
  {
    const json* gj = &gjRef;
    if (!r.object(*gj, pg,
                  {"seedVoxel", "seedRas", "weights", "material", "positionFalloffMm", "eligibility", "valueRange",
                   "maxVoxels", "priorityFloor", "leakControl", "bridge"}))
      return;
    r.numbers(*gj, pg, "seedVoxel", g.seedVoxel, atLeast(0));
    if (Reader::find(*gj, "seedRas")) {
      if (Reader::find(*gj, "seedVoxel"))
        return r.fail(pg + "/seedRas",
                      "give the seed once: seedVoxel (0-based voxel index) or seedRas (RAS mm), not both");
      glm::vec3 ras(0.0f);
      r.numbers(*gj, pg, "seedRas", ras);
      g.seedRas = ras;
    }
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
      if (!r.object(*mj, pm, {"source", "lo", "hi", "softness", "opacityMap", "halfMaximum"})) return;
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
      r.boolean(*mj, pm, "halfMaximum", m.halfMaximum);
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
    if (const json* lj = Reader::find(*gj, "leakControl")) {
      const std::string pl = pg + "/leakControl";
      if (!r.object(*lj, pl, {"afterVoxels", "window", "collapse", "patience"})) return;
      uint64_t after = uint64_t(g.leakAfterVoxels), window = uint64_t(g.leakWindow),
               patience = uint64_t(g.leakPatience);
      r.unsignedInt(*lj, pl, "afterVoxels", after);
      r.unsignedInt(*lj, pl, "window", window);
      r.number(*lj, pl, "collapse", g.leakCollapse, closed(0, 1));
      r.unsignedInt(*lj, pl, "patience", patience);
      if (r.ok() && (window < 1 || patience < 1 || window > (uint64_t(1) << 32) || patience > (uint64_t(1) << 32)))
        r.fail(pl, "window and patience must be in [1, 2^32]");
      if (r.ok() && !(g.leakCollapse > 0 && g.leakCollapse < 1)) r.fail(pl + "/collapse", "must be in (0, 1)");
      g.leakAfterVoxels = int64_t(std::min<uint64_t>(after, uint64_t(1) << 32));
      g.leakWindow = int64_t(window);
      g.leakPatience = int64_t(patience);
    }
    if (const json* bj = Reader::find(*gj, "bridge")) {
      const std::string pb = pg + "/bridge";
      if (!r.object(*bj, pb, {"gapVoxels", "fillLines"})) return;
      uint64_t gap = uint64_t(g.gapVoxels), lines = uint64_t(g.gapFillLines);
      r.unsignedInt(*bj, pb, "gapVoxels", gap);
      r.unsignedInt(*bj, pb, "fillLines", lines);
      if (r.ok() && gap > 4) r.fail(pb + "/gapVoxels", "must be in [0, 4] (0 = off), got " + std::to_string(gap));
      if (r.ok() && (lines < 1 || lines > 13))
        r.fail(pb + "/fillLines", "must be in [1, 13], got " + std::to_string(lines));
      g.gapVoxels = int(std::min<uint64_t>(gap, 4));
      g.gapFillLines = int(std::clamp<uint64_t>(lines, 1, 13));
    }
  }
}

json seedlingJson(const Seedling& sl) {
  const SeedlingMatte& mt = sl.matte;
  json j({{"growth", growthJson(sl.growth)},
          {"matte",
           {{"mn", num(mt.mn)},
            {"mx", num(mt.mx)},
            {"radiusMm", num(mt.radiusMm)},
            {"tint", vec(mt.tint)},
            {"tintStrength", num(mt.tintStrength)},
            {"enabled", mt.enabled}}}});
  if (mt.coreMm > 0) j["matte"]["coreMm"] = num(mt.coreMm);  // absent: 0, files stay as they were
  if (sl.fromMask) {
    j["fromMask"] = {{"file", sl.fromMask->file}};
    if (sl.fromMask->label >= 0) j["fromMask"]["label"] = sl.fromMask->label;
  }
  // Absent means an ungrown seedling, which keeps version-1 files of such sessions unchanged.
  if (sl.shownVoxels > 0 || !sl.history.empty()) {
    json history = json::array();
    for (const GrowthSegment& seg : sl.history)
      history.push_back({{"untilVoxels", uint64_t(seg.untilVoxels)}, {"growth", growthJson(seg.growth)}});
    j["timeline"] = {{"shownVoxels", uint64_t(sl.shownVoxels)}, {"history", history}};
  }
  return j;
}

void readSeedling(Reader& r, const json& sj, const std::string& pi, Seedling& s) {
  if (!r.object(sj, pi, {"growth", "matte", "timeline", "fromMask"})) return;
  if (const json* fj = Reader::find(sj, "fromMask")) {
    const std::string pf = pi + "/fromMask";
    if (!r.object(*fj, pf, {"file", "label"})) return;
    SeedlingImport in;
    r.string(*fj, pf, "file", in.file);
    if (r.ok() && in.file.empty()) return r.fail(pf + "/file", "names the label map (NIfTI or NRRD)");
    r.integer(*fj, pf, "label", in.label, closed(0, 1 << 30));
    s.fromMask = in;
  }
  if (const json* gj = Reader::find(sj, "growth")) readGrowth(r, *gj, pi + "/growth", s.growth);
  if (const json* mj = Reader::find(sj, "matte")) {
    const std::string pm = pi + "/matte";
    SeedlingMatte& m = s.matte;
    if (!r.object(*mj, pm, {"mn", "mx", "radiusMm", "tint", "tintStrength", "enabled", "coreMm"})) return;
    r.number(*mj, pm, "coreMm", m.coreMm, atLeast(0));
    r.number(*mj, pm, "mn", m.mn, closed(0, 1));
    r.number(*mj, pm, "mx", m.mx, closed(0, 1));
    r.number(*mj, pm, "radiusMm", m.radiusMm, atLeast(0));
    r.numbers(*mj, pm, "tint", m.tint, closed(0, 1));
    r.number(*mj, pm, "tintStrength", m.tintStrength, closed(0, 1));
    r.boolean(*mj, pm, "enabled", m.enabled);
  }
  if (const json* tj = Reader::find(sj, "timeline")) {
    const std::string pt = pi + "/timeline";
    if (!r.object(*tj, pt, {"shownVoxels", "history"})) return;
    uint64_t shown = 0;
    r.unsignedInt(*tj, pt, "shownVoxels", shown);
    if (r.ok() && shown > (uint64_t(1) << 32)) r.fail(pt + "/shownVoxels", "must be <= 4294967296");
    s.shownVoxels = int64_t(shown);
    if (const json* hj = Reader::find(*tj, "history")) {
      const std::string ph = pt + "/history";
      if (!r.array(*hj, ph)) return;
      int64_t last = 0;
      for (size_t k = 0; k < hj->size() && r.ok(); ++k) {
        const std::string pk = ph + "/" + std::to_string(k);
        const json& e = (*hj)[k];
        if (!r.object(e, pk, {"untilVoxels", "growth"})) return;
        GrowthSegment seg;
        uint64_t until = 0;
        r.unsignedInt(e, pk, "untilVoxels", until);
        if (r.ok() && (int64_t(until) < last || until > (uint64_t(1) << 32)))
          r.fail(pk + "/untilVoxels", "must be ascending and <= 4294967296, got " + std::to_string(until));
        seg.untilVoxels = int64_t(until);
        last = seg.untilVoxels;
        if (const json* gj = Reader::find(e, "growth")) readGrowth(r, *gj, pk + "/growth", seg.growth);
        s.history.push_back(seg);
      }
      if (r.ok() && last > s.shownVoxels)
        r.fail(ph, "the last untilVoxels (" + std::to_string(last) + ") is past shownVoxels (" +
                       std::to_string(s.shownVoxels) + ")");
    }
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

}  // namespace seed::detail
