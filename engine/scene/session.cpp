// SPDX-License-Identifier: MIT
// Sessions as JSON: the top level of the schema (each type's reader and writer live in
// session_schema.cpp and seedling_schema.cpp), loading, saving and --set overrides.
#include <cerrno>
#include <cstring>
#include <fstream>

#include "engine/base/atomic_file.h"
#include "engine/base/check.h"
#include "engine/scene/json_limits.h"
#include "engine/scene/json_reader.h"
#include "engine/scene/session.h"

#include "engine/io/world_frame.h"
#include "engine/scene/session_json.h"
#include "engine/scene/session_schema.h"

namespace seed {

using namespace detail;

const TransferFunction& Session::activeTf() const {
  auto it = transferFunctions.find(activeTransferFunction);
  SEED_CHECK(it != transferFunctions.end());
  return it->second;
}

// requireTf: sessionFromJson insists on at least one TF; openSessionOrVolume may fill them
// from the volume's presets when the file has none.
Result<Session> sessionFromJson(const nlohmann::json& j, const std::string& file, bool requireTf) {
  Reader r(file);
  Session s;
  if (!r.object(
          j, "",
          {"dataset", "camera", "sampling", "shading", "transferFunctions", "activeTransferFunction", "seeds",
           "seedlings", "seedlingCache", "renderMode", "sliceWindow", "memoryBudgetBytes", "threads", "schemaVersion"}))
    return r.error();
  int version = 1;
  r.integer(j, "", "schemaVersion", version, closed(1, 1e9));
  if (r.ok() && version > kSessionSchemaVersion)
    r.fail("/schemaVersion", "this build reads versions up to " + std::to_string(kSessionSchemaVersion) + ", got " +
                                 std::to_string(version) + " (a newer Seedlings wrote it)");
  std::string mode = renderModeName(s.renderMode);
  r.string(j, "", "renderMode", mode);
  if (mode == "composite")
    s.renderMode = RenderMode::Composite;
  else if (mode == "mip")
    s.renderMode = RenderMode::Mip;
  else if (mode == "side-by-side")
    s.renderMode = RenderMode::SideBySide;
  else
    r.fail("/renderMode", "must be \"composite\", \"mip\" or \"side-by-side\", got \"" + mode + "\"");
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
  if (const json* w = Reader::find(j, "sliceWindow")) {
    WindowLevel wl;
    if (r.object(*w, "/sliceWindow", {"window", "level"})) {
      for (const char* key : {"window", "level"})
        if (r.ok() && !Reader::find(*w, key))
          r.fail(std::string("/sliceWindow/") + key, "missing: a slice window needs both window and level");
      r.number(*w, "/sliceWindow", "window", wl.window, greaterThan(0));
      r.number(*w, "/sliceWindow", "level", wl.level);
    }
    s.sliceWindow = wl;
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

nlohmann::json toJson(const Session& s) {
  json j;
  j["dataset"] = datasetJson(s.dataset);
  j["camera"] = cameraJson(s.camera);
  j["sampling"] = samplingJson(s.sampling);
  j["shading"] = shadingJson(s.shading);
  json tfs = json::object();
  for (const auto& [name, tf] : s.transferFunctions) tfs[name] = tfJson(tf);
  j["transferFunctions"] = tfs;
  j["activeTransferFunction"] = s.activeTransferFunction;
  j["seeds"] = seedsJson(s.seeds);
  json seedlings = json::array();
  for (const Seedling& sl : s.seedlings) seedlings.push_back(seedlingJson(sl));
  // Absent means none / the default, which keeps files of sessions without seedlings unchanged.
  if (!seedlings.empty()) j["seedlings"] = seedlings;
  if (!seedlings.empty() || s.seedlingMaxDistanceMm != Session{}.seedlingMaxDistanceMm)
    j["seedlingCache"] = {{"maxDistanceMm", num(s.seedlingMaxDistanceMm)}};
  j["renderMode"] = renderModeName(s.renderMode);
  if (s.sliceWindow) j["sliceWindow"] = {{"window", s.sliceWindow->window}, {"level", s.sliceWindow->level}};
  j["memoryBudgetBytes"] = s.memoryBudgetBytes;
  j["threads"] = s.threads;
  j["schemaVersion"] = kSessionSchemaVersion;
  return j;
}

nlohmann::json toJson(const Seedling& seedling) { return seedlingJson(seedling); }

Result<Seedling> seedlingFromJson(const nlohmann::json& j, const std::string& file, const std::string& pointer) {
  Reader r(file);
  Seedling s;
  readSeedling(r, j, pointer, s);
  if (!r.ok()) return r.error();
  return s;
}

std::string sessionText(const Session& session) { return prettyJson(toJson(session)) + "\n"; }

Result<Session> loadSession(const std::filesystem::path& file) {
  Result<json> j = readJsonFile(file);
  if (!j) return j.error();
  return sessionFromJson(*j, file.string());
}

Status saveSession(const Session& session, const std::filesystem::path& file) {
  return writeFileAtomic(file, sessionText(session));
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

Status resolveRasPositions(Session& session, const VolumeGeometry& geometry, const std::string& file) {
  for (Seed& seed : session.seeds) {
    if (seed.positionRas) {
      seed.positionVoxel = glm::vec3(voxelFromRas(geometry, glm::dvec3(*seed.positionRas)));
      seed.positionRas.reset();
    }
    if (seed.cutNormalRas) {
      seed.cutNormalMm = volumeMmFromRasDirection(geometry, *seed.cutNormalRas);
      seed.cutNormalRas.reset();
    }
  }
  auto growthSeed = [&](GrowthSettings& g, const std::string& field) -> Status {
    if (!g.seedRas) return okStatus();
    Result<glm::ivec3> voxel = voxelOfRas(geometry, glm::dvec3(*g.seedRas));
    if (!voxel) return Error{file, field, voxel.error().reason};
    g.seedVoxel = *voxel;
    g.seedRas.reset();
    return okStatus();
  };
  for (size_t i = 0; i < session.seedlings.size(); ++i) {
    Seedling& sl = session.seedlings[i];
    const std::string p = "/seedlings/" + std::to_string(i);
    if (Status st = growthSeed(sl.growth, p + "/growth/seedRas"); !st) return st;
    for (size_t k = 0; k < sl.history.size(); ++k)
      if (Status st =
              growthSeed(sl.history[k].growth, p + "/timeline/history/" + std::to_string(k) + "/growth/seedRas");
          !st)
        return st;
  }
  return okStatus();
}

}  // namespace seed
