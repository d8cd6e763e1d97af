// SPDX-License-Identifier: MIT
#include "engine/studies/tuning.h"

#include "engine/io/mask_io.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

#include "engine/base/atomic_file.h"
#include "engine/base/check.h"
#include "engine/base/number_text.h"
#include "engine/base/parallel.h"
#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/scene/dataset.h"
#include "engine/scene/json_limits.h"
#include "engine/scene/session_json.h"

namespace seed {
namespace {

using json = nlohmann::json;

// A tiny checked reader: the first error wins.
struct SpecReader {
  std::string file;
  std::optional<Error> error;
  bool ok() const { return !error; }
  void fail(const std::string& ptr, const std::string& reason) {
    if (!error) error = Error{file, ptr, reason};
  }
  bool keys(const json& j, const std::string& ptr, std::initializer_list<const char*> known) {
    if (!ok()) return false;
    if (!j.is_object()) {
      fail(ptr, "must be an object");
      return false;
    }
    for (const auto& [key, value] : j.items()) {
      bool found = false;
      for (const char* k : known) found = found || key == k;
      if (!found) {
        fail(ptr + "/" + key, "unknown field");
        return false;
      }
    }
    return true;
  }
  // An array of numbers (each a number) of length in [lo, hi].
  std::vector<double> numbers(const json& j, const std::string& ptr, size_t lo, size_t hi) {
    std::vector<double> out;
    if (!ok()) return out;
    if (!j.is_array() || j.size() < lo || j.size() > hi) {
      fail(ptr,
           "must be an array of " + std::to_string(lo) + (lo == hi ? "" : " to " + std::to_string(hi)) + " numbers");
      return out;
    }
    for (size_t i = 0; i < j.size(); ++i) {
      if (!j[i].is_number() || !std::isfinite(j[i].get<double>())) {
        fail(ptr + "/" + std::to_string(i), "must be a finite number");
        return {};
      }
      out.push_back(j[i].get<double>());
    }
    return out;
  }
};

const char* csvHeader() {
  return "config,dataset,role,w_class,w_grad,w_pos,w_vessel,material_lo,material_hi,softness,eligibility,"
         "dice,precision,recall,voxels,truth_voxels,true_positive,stop";
}

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream in(line);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

Result<TuneSpec> loadTuneSpec(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string(), "", "cannot open"};
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (auto e = checkJsonLimits(text, file.string())) return *e;  // before the recursive parser
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return Error{file.string(), "", e.what()};
  }
  SpecReader r{file.string(), {}};
  TuneSpec spec;
  spec.baseDir = file.parent_path();
  if (!r.keys(j, "", {"base", "grid", "datasets", "checkpointEvery", "vesselness", "session", "comment"}))
    return *r.error;
  if (j.contains("base")) {
    Result<Seedling> base = seedlingFromJson(j["base"], file.string(), "/base");
    if (!base) return base.error();
    spec.base = *base;
  }
  spec.weights = {spec.base.growth.weights};
  spec.materials = {{spec.base.growth.material.lo, spec.base.growth.material.hi}};
  spec.softness = {spec.base.growth.material.softness};
  spec.eligibility = {spec.base.growth.eligibility};
  if (j.contains("grid")) {
    const json& g = j["grid"];
    if (!r.keys(g, "/grid", {"weights", "material", "softness", "eligibility"})) return *r.error;
    if (g.contains("weights")) {
      if (!g["weights"].is_array() || g["weights"].empty())
        return Error{file.string(), "/grid/weights", "must be a non-empty array"};
      spec.weights.clear();
      for (size_t i = 0; i < g["weights"].size(); ++i) {
        const std::string p = "/grid/weights/" + std::to_string(i);
        auto v = r.numbers(g["weights"][i], p, 3, 4);
        if (!r.ok()) return *r.error;
        PriorityWeights w{float(v[0]), float(v[1]), float(v[2]), v.size() > 3 ? float(v[3]) : 0.0f};
        if (w.classification < 0 || w.gradient < 0 || w.position < 0 || w.vesselness < 0 || !(w.sum() > 0))
          return Error{file.string(), p, "weights must be >= 0 with a positive sum"};
        spec.weights.push_back(w);
      }
    }
    if (g.contains("material")) {
      if (!g["material"].is_array() || g["material"].empty())
        return Error{file.string(), "/grid/material", "must be a non-empty array"};
      spec.materials.clear();
      for (size_t i = 0; i < g["material"].size(); ++i) {
        const std::string p = "/grid/material/" + std::to_string(i);
        auto v = r.numbers(g["material"][i], p, 2, 2);
        if (!r.ok()) return *r.error;
        if (v[1] < v[0]) return Error{file.string(), p, "needs lo <= hi"};
        spec.materials.push_back({float(v[0]), float(v[1])});
      }
    }
    for (const char* key : {"softness", "eligibility"}) {
      if (!g.contains(key)) continue;
      const std::string p = std::string("/grid/") + key;
      auto v = r.numbers(g[key], p, 1, 10000);
      if (!r.ok()) return *r.error;
      std::vector<float>& out = std::string(key) == "softness" ? spec.softness : spec.eligibility;
      out.clear();
      for (size_t i = 0; i < v.size(); ++i) {
        const bool bad = std::string(key) == "softness" ? v[i] < 0 : (v[i] < 0 || v[i] > 1);
        if (bad)
          return Error{file.string(), p + "/" + std::to_string(i),
                       key == std::string("softness") ? "must be >= 0" : "must be in [0, 1]"};
        out.push_back(float(v[i]));
      }
    }
  }
  if (j.contains("checkpointEvery")) {
    if (!j["checkpointEvery"].is_number_integer() || j["checkpointEvery"].get<int64_t>() < 1)
      return Error{file.string(), "/checkpointEvery", "must be an integer >= 1"};
    spec.checkpointEvery = j["checkpointEvery"].get<int64_t>();
  }
  if (j.contains("vesselness")) {
    const json& v = j["vesselness"];
    if (!r.keys(v, "/vesselness", {"sigmasVoxels", "alpha", "beta", "cFraction"})) return *r.error;
    if (v.contains("sigmasVoxels")) {
      auto s = r.numbers(v["sigmasVoxels"], "/vesselness/sigmasVoxels", 1, 16);
      if (!r.ok()) return *r.error;
      spec.vesselness.sigmasVoxels.assign(s.begin(), s.end());
      for (float x : spec.vesselness.sigmasVoxels)
        if (!(x > 0)) return Error{file.string(), "/vesselness/sigmasVoxels", "sigmas must be > 0"};
    }
    for (const char* key : {"alpha", "beta", "cFraction"}) {
      if (!v.contains(key)) continue;
      if (!v[key].is_number() || !(v[key].get<double>() > 0))
        return Error{file.string(), std::string("/vesselness/") + key, "must be a number > 0"};
      float& out = std::string(key) == "alpha"  ? spec.vesselness.alpha
                   : std::string(key) == "beta" ? spec.vesselness.beta
                                                : spec.vesselness.cFraction;
      out = v[key].get<float>();
    }
  }
  if (j.contains("session")) {
    if (!j["session"].is_string()) return Error{file.string(), "/session", "must be a path string"};
    spec.session = j["session"].get<std::string>();
  }
  if (!j.contains("datasets") || !j["datasets"].is_array() || j["datasets"].empty())
    return Error{file.string(), "/datasets", "must be a non-empty array"};
  for (size_t i = 0; i < j["datasets"].size(); ++i) {
    const std::string p = "/datasets/" + std::to_string(i);
    const json& d = j["datasets"][i];
    if (!r.keys(d, p, {"name", "role", "phantom", "volume", "mask", "seedVoxel"})) return *r.error;
    TuneDataset ds;
    if (!d.contains("name") || !d["name"].is_string() || d["name"].get<std::string>().empty() ||
        d["name"].get<std::string>().find(',') != std::string::npos)
      return Error{file.string(), p + "/name", "must be a non-empty string without commas"};
    ds.name = d["name"].get<std::string>();
    for (const TuneDataset& other : spec.datasets)
      if (other.name == ds.name) return Error{file.string(), p + "/name", "duplicate name \"" + ds.name + "\""};
    const std::string role = d.value("role", std::string("train"));
    if (role != "train" && role != "test") return Error{file.string(), p + "/role", "must be \"train\" or \"test\""};
    ds.test = role == "test";
    if (d.contains("phantom") == d.contains("volume"))
      return Error{file.string(), p, "needs exactly one of \"phantom\" or \"volume\""};
    if (d.contains("phantom")) {
      // The session reader checks the phantom fields (ranges, types) with the same pointers.
      json session = {{"dataset", {{"source", "phantom"}, {"phantom", d["phantom"]}}},
                      {"transferFunctions", {{"opaque", json::object()}}}};
      Result<Session> s = sessionFromJson(session, file.string());
      if (!s) {
        Error e = s.error();
        const std::string prefix = "/dataset/phantom";
        if (e.field.rfind(prefix, 0) == 0) e.field = p + "/phantom" + e.field.substr(prefix.size());
        return e;
      }
      ds.dataset = s->dataset;
    } else {
      if (!d["volume"].is_string()) return Error{file.string(), p + "/volume", "must be a path string"};
      ds.dataset.source = d["volume"].get<std::string>();
      if (!d.contains("mask") || !d["mask"].is_string())
        return Error{file.string(), p + "/mask", "a volume needs a ground-truth mask path"};
      ds.maskPath = d["mask"].get<std::string>();
      if (!d.contains("seedVoxel")) return Error{file.string(), p + "/seedVoxel", "a volume needs a seed voxel"};
    }
    if (d.contains("seedVoxel")) {
      auto v = r.numbers(d["seedVoxel"], p + "/seedVoxel", 3, 3);
      if (!r.ok()) return *r.error;
      ds.hasSeed = true;
      ds.seedVoxel = glm::ivec3(int(v[0]), int(v[1]), int(v[2]));
    }
    spec.datasets.push_back(ds);
  }
  return spec;
}

std::vector<Seedling> tuneConfigurations(const TuneSpec& spec) {
  std::vector<Seedling> out;
  for (const PriorityWeights& w : spec.weights)
    for (glm::vec2 m : spec.materials)
      for (float soft : spec.softness)
        for (float e : spec.eligibility) {
          Seedling s = spec.base;
          s.growth.weights = w;
          s.growth.material.source = MaterialSource::ValueRange;
          s.growth.material.lo = m.x;
          s.growth.material.hi = m.y;
          s.growth.material.softness = soft;
          s.growth.eligibility = e;
          out.push_back(s);
        }
  return out;
}

Result<TuneData> loadTuneData(const TuneSpec& spec, size_t datasetIndex, bool needVesselness, int threads,
                              Progress* progress) {
  SEED_CHECK_LT(datasetIndex, spec.datasets.size());
  TuneData d;
  d.spec = spec.datasets[datasetIndex];
  try {
    if (d.spec.dataset.source == "phantom") {
      VesselPhantom ph = makeVesselPhantom(d.spec.dataset.phantom);
      d.truth = std::move(ph.mask);
      d.seedVoxel = d.spec.hasSeed ? d.spec.seedVoxel : glm::ivec3(glm::round(ph.rootVoxel));
      d.volume = std::make_shared<Volume>(std::move(ph.volume));
    } else {
      auto v = loadDataset(d.spec.dataset, spec.baseDir);
      if (!v) return v.error();
      d.volume = *v;
      std::filesystem::path mask = d.spec.maskPath;
      if (mask.is_relative()) mask = spec.baseDir / mask;
      auto m = readMaskInGrid(mask, d.volume->geometry());
      if (!m) return m.error();
      d.truth = std::move(m).value();
      d.seedVoxel = d.spec.seedVoxel;
    }
    // Rough shares of the time (seen on a 96^3 phantom): volume 25%, sampler 5%, vesselness 70%.
    const double volumeDone = needVesselness ? 0.25 : 0.8, samplerDone = needVesselness ? 0.3 : 1.0;
    reportProgress(progress, volumeDone);
    d.sampler = std::make_unique<Sampler>(d.volume, threads);
    reportProgress(progress, samplerDone);
    if (needVesselness) {
      VesselnessParams params = spec.vesselness;
      params.threads = threads;
      Progress vesselnessProgress(progress, samplerDone, 1.0);
      d.vesselness = std::make_unique<PriorityField>(computeVesselness(*d.sampler, params, &vesselnessProgress));
    }
    reportProgress(progress, 1.0);
  } catch (const std::bad_alloc&) {
    return Error{d.spec.name, "", "out of memory while loading"};
  }
  return d;
}

TuneRow evaluateConfiguration(const TuneData& data, const Seedling& config, int configIndex, int64_t checkpointEvery) {
  TuneRow row;
  row.config = configIndex;
  row.dataset = data.spec.name;
  row.test = data.spec.test;
  row.seedling = config;
  row.seedling.growth.seedVoxel = data.seedVoxel;
  const auto start = std::chrono::steady_clock::now();
  IncrementalOverlap overlap(data.truth);
  Result<Growth> g = Growth::create(*data.sampler, data.vesselness.get(), row.seedling.growth);
  if (g) {
    while (!g->finished()) {
      for (const GrownVoxel& v : g->advance(checkpointEvery)) overlap.add(v.index);
      const OverlapScores s = overlap.scores();
      row.curve.push_back({double(s.grown), s.dice});
    }
    row.stop = g->stop();
  } else {
    row.stop = GrowthStop::Exhausted;  // e.g. a seed outside the volume: nothing grows
  }
  row.scores = overlap.scores();
  row.timeMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return row;
}

std::vector<TuneRow> runTuning(const TuneSpec& spec, const std::vector<TuneData>& data, int shard, int shardCount,
                               int jobs, Progress* progress) {
  SEED_CHECK(shardCount >= 1 && shard >= 0 && shard < shardCount);
  const std::vector<Seedling> configs = tuneConfigurations(spec);
  std::vector<std::pair<int, size_t>> work;
  for (int c = shard; c < int(configs.size()); c += shardCount)
    for (size_t d = 0; d < data.size(); ++d) work.push_back({c, d});
  std::vector<TuneRow> rows(work.size());
  const int threads = std::max(1, std::min<int>(jobs > 0 ? jobs : defaultThreadCount(), int(work.size())));
  std::atomic<size_t> next{0}, done{0};
  auto worker = [&] {
    for (size_t i; (i = next.fetch_add(1)) < work.size();) {
      if (cancelled(progress)) return;
      const auto [c, d] = work[i];
      rows[i] = evaluateConfiguration(data[d], configs[size_t(c)], c, spec.checkpointEvery);
      reportProgress(progress, double(done.fetch_add(1) + 1) / double(work.size()));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return rows;
}

std::vector<int> rankConfigurations(const std::vector<TuneRow>& rows) {
  const bool anyTrain = std::any_of(rows.begin(), rows.end(), [](const TuneRow& r) { return !r.test; });
  std::map<int, std::pair<double, int>> sums;
  for (const TuneRow& r : rows) {
    if (anyTrain && r.test) continue;
    auto& s = sums[r.config];
    s.first += r.scores.dice;
    s.second += 1;
  }
  std::vector<std::pair<double, int>> order;
  for (const auto& [c, s] : sums) order.push_back({s.first / s.second, c});
  std::sort(order.begin(), order.end(),
            [](const auto& a, const auto& b) { return a.first != b.first ? a.first > b.first : a.second < b.second; });
  std::vector<int> out;
  for (const auto& o : order) out.push_back(o.second);
  return out;
}

TuneChoice chooseBest(const std::vector<TuneRow>& rows) {
  const std::vector<int> ranked = rankConfigurations(rows);
  if (ranked.empty()) return {};
  const bool anyTrain = std::any_of(rows.begin(), rows.end(), [](const TuneRow& r) { return !r.test; });
  double sum = 0;
  int n = 0;
  for (const TuneRow& r : rows)
    if (r.config == ranked[0] && !(anyTrain && r.test)) sum += r.scores.dice, ++n;
  return {ranked[0], sum / n};
}

Status writeTuneResults(const std::vector<TuneRow>& rows, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir.string(), "", "cannot create folder: " + ec.message()};
  for (const char* name : {"results.csv", "curves.csv", "timings.csv"}) {
    const std::filesystem::path file = dir / name;
    {
      std::ostringstream out;
      char buf[512];
      if (std::string(name) == "results.csv") {
        out << csvHeader() << "\n";
        for (const TuneRow& r : rows) {
          const GrowthSettings& g = r.seedling.growth;
          // Settings as their shortest round-trip text (0.04, not 0.0399999991): merge reads them back exactly.
          out << r.config << ',' << r.dataset << ',' << (r.test ? "test" : "train");
          for (float v : {g.weights.classification, g.weights.gradient, g.weights.position, g.weights.vesselness,
                          g.material.lo, g.material.hi, g.material.softness, g.eligibility})
            out << ',' << numberText(v);
          std::snprintf(buf, sizeof buf, ",%.6f,%.6f,%.6f,%lld,%lld,%lld,%s\n", r.scores.dice, r.scores.precision,
                        r.scores.recall, static_cast<long long>(r.scores.grown), static_cast<long long>(r.scores.truth),
                        static_cast<long long>(r.scores.truePositive), growthStopName(r.stop));
          out << buf;
        }
      } else if (std::string(name) == "timings.csv") {
        out << "config,dataset,time_ms\n";
        for (const TuneRow& r : rows) {
          std::snprintf(buf, sizeof buf, "%d,%s,%.3f\n", r.config, r.dataset.c_str(), r.timeMs);
          out << buf;
        }
      } else {
        out << "config,dataset,voxels,dice\n";
        for (const TuneRow& r : rows)
          for (glm::dvec2 p : r.curve) {
            std::snprintf(buf, sizeof buf, "%d,%s,%lld,%.6f\n", r.config, r.dataset.c_str(),
                          static_cast<long long>(p.x), p.y);
            out << buf;
          }
      }
      if (Status st = writeFileAtomic(file, out.str()); !st) return st;
    }
  }
  return okStatus();
}

Result<std::vector<TuneRow>> readTuneResults(const std::filesystem::path& dir, const std::vector<Seedling>& configs) {
  std::vector<TuneRow> rows;
  const std::filesystem::path file = dir / "results.csv";
  std::ifstream in(file);
  if (!in) return Error{file.string(), "", "cannot open"};
  std::string line;
  std::getline(in, line);
  if (line != csvHeader()) return Error{file.string(), "header", "not a tune results.csv"};
  std::map<std::pair<int, std::string>, size_t> byKey;
  for (int lineNo = 2; std::getline(in, line); ++lineNo) {
    const std::vector<std::string> f = splitCsv(line);
    if (f.size() != 18) return Error{file.string(), "line " + std::to_string(lineNo), "expected 18 columns"};
    TuneRow r;
    r.config = std::atoi(f[0].c_str());
    if (r.config < 0 || r.config >= int(configs.size()))
      return Error{file.string(), "line " + std::to_string(lineNo), "configuration " + f[0] + " is not in the spec"};
    r.dataset = f[1];
    r.test = f[2] == "test";
    r.seedling = configs[size_t(r.config)];
    r.scores = overlapScores(std::atoll(f[14].c_str()), std::atoll(f[15].c_str()), std::atoll(f[16].c_str()));
    for (GrowthStop s :
         {GrowthStop::None, GrowthStop::Exhausted, GrowthStop::Budget, GrowthStop::BelowFloor, GrowthStop::Leak})
      if (f[17] == growthStopName(s)) r.stop = s;
    byKey[{r.config, r.dataset}] = rows.size();
    rows.push_back(r);
  }
  std::ifstream cin(dir / "curves.csv");
  if (cin) {
    std::getline(cin, line);
    while (std::getline(cin, line)) {
      const std::vector<std::string> f = splitCsv(line);
      if (f.size() != 4) continue;
      auto it = byKey.find({std::atoi(f[0].c_str()), f[1]});
      if (it != byKey.end()) rows[it->second].curve.push_back({std::atof(f[2].c_str()), std::atof(f[3].c_str())});
    }
  }
  std::ifstream tin(dir / "timings.csv");  // optional: rows are complete without it
  if (tin) {
    std::getline(tin, line);
    while (std::getline(tin, line)) {
      const std::vector<std::string> f = splitCsv(line);
      if (f.size() != 3) continue;
      auto it = byKey.find({std::atoi(f[0].c_str()), f[1]});
      if (it != byKey.end()) rows[it->second].timeMs = std::atof(f[2].c_str());
    }
  }
  return rows;
}

Status checkTuneCoverage(const std::vector<TuneRow>& rows, const TuneSpec& spec, const std::string& where) {
  const int configCount = int(tuneConfigurations(spec).size());
  std::map<std::pair<int, std::string>, int> seen;
  for (const TuneRow& r : rows)
    if (++seen[{r.config, r.dataset}] > 1)
      return Error{where, "config " + std::to_string(r.config) + ", " + r.dataset,
                   "appears twice (overlapping shards?)"};
  std::vector<int> missing;
  for (int c = 0; c < configCount; ++c)
    for (const TuneDataset& d : spec.datasets)
      if (!seen.count({c, d.name})) {
        missing.push_back(c);
        break;
      }
  if (rows.size() != size_t(configCount) * spec.datasets.size() && missing.empty())
    return Error{where, "dataset", "rows name datasets that are not in the spec"};
  if (missing.empty()) return okStatus();
  std::string list;
  for (size_t i = 0; i < missing.size() && i < 8; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
  if (missing.size() > 8) list += ", ...";
  return Error{
      where, "configurations",
      std::to_string(missing.size()) + " of " + std::to_string(configCount) + " have no results (" + list + ")"};
}

}  // namespace seed
