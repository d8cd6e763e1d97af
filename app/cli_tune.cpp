// SPDX-License-Identifier: MIT
// seedlings-cli tune: run a sweep, or one shard of it (--shard or a Slurm array task) into its own
// folder, or merge shard folders; a whole sweep then picks the best configuration on the train
// datasets and reports it, with held-out test Dice.
#include <algorithm>
#include <cstdio>
#include <map>
#include <optional>

#include <nlohmann/json.hpp>

#include "app/cli_commands.h"
#include "app/cli_print.h"
#include "engine/base/atomic_file.h"
#include "engine/base/number_text.h"
#include "engine/base/progress_bar.h"
#include "engine/scene/dataset.h"
#include "engine/scene/session.h"
#include "engine/studies/plot.h"
#include "engine/studies/shard.h"
#include "engine/studies/tuning.h"

namespace seed::cli {
namespace {

using json = nlohmann::json;

int fail(const Error& e) { return failWith(e); }

// The folders --merge names: a folder with results.csv is one part; any other folder holds shard
// folders (shard-III-of-NNN, as sharded runs write them), which must be complete.
Result<std::vector<std::filesystem::path>> mergeParts(const std::vector<std::string>& args) {
  std::vector<std::filesystem::path> parts;
  for (const std::string& arg : args) {
    if (std::filesystem::exists(std::filesystem::path(arg) / "results.csv")) {
      parts.push_back(arg);
      continue;
    }
    const std::vector<ShardFolder> shards = listShardFolders(arg);
    if (Status st = checkShardsComplete(shards, arg); !st) return st.error();
    for (const ShardFolder& f : shards) parts.push_back(f.path);
  }
  return parts;
}

std::string describe(const Seedling& s) {
  const GrowthSettings& g = s.growth;
  auto n = [](float v) { return numberText(v); };
  return "w=(" + n(g.weights.classification) + "," + n(g.weights.gradient) + "," + n(g.weights.position) + "," +
         n(g.weights.vesselness) + ") m=[" + n(g.material.lo) + "," + n(g.material.hi) + "]~" + n(g.material.softness) +
         " e=" + n(g.eligibility);
}

const TuneRow* findRow(const std::vector<TuneRow>& rows, int config, const std::string& dataset) {
  for (const TuneRow& r : rows)
    if (r.config == config && r.dataset == dataset) return &r;
  return nullptr;
}

}  // namespace

int runTune(const TuneOptions& o) {
  Result<TuneSpec> specResult = loadTuneSpec(o.spec);
  if (!specResult) return fail(specResult.error());
  const TuneSpec& spec = *specResult;
  const std::vector<Seedling> configs = tuneConfigurations(spec);
  std::optional<Shard> shard;
  if (o.merge.empty()) {
    auto resolved = resolveShard(o.shard, processEnvironment());
    if (!resolved) return fail(resolved.error());
    shard = *resolved;
  } else if (!o.shard.empty()) {
    return fail(Error{"--shard", o.shard, "cannot be combined with --merge"});
  }

  std::vector<TuneRow> rows;
  if (!o.merge.empty()) {
    auto parts = mergeParts(o.merge);
    if (!parts) return fail(parts.error());
    for (const std::filesystem::path& dir : *parts) {
      auto part = readTuneResults(dir, configs);
      if (!part) return fail(part.error());
      rows.insert(rows.end(), part->begin(), part->end());
    }
    std::map<std::string, size_t> order;
    for (size_t i = 0; i < spec.datasets.size(); ++i) order[spec.datasets[i].name] = i;
    std::stable_sort(rows.begin(), rows.end(), [&](const TuneRow& a, const TuneRow& b) {
      return a.config != b.config ? a.config < b.config : order[a.dataset] < order[b.dataset];
    });
    std::string where;
    for (const std::string& m : o.merge) where += (where.empty() ? "" : " ") + m;
    if (Status st = checkTuneCoverage(rows, spec, where); !st) return fail(st.error());
  } else {
    const bool needVesselness = std::any_of(spec.weights.begin(), spec.weights.end(),
                                            [](const PriorityWeights& w) { return w.vesselness > 0; });
    std::vector<TuneData> data;
    for (size_t i = 0; i < spec.datasets.size(); ++i) {
      std::optional<Result<TuneData>> d;
      runWithProgressBar("load " + spec.datasets[i].name,
                         [&](Progress* p) { d.emplace(loadTuneData(spec, i, needVesselness, o.jobs, p)); });
      if (!*d) return fail(d->error());
      data.push_back(std::move(*d).value());
    }
    const Shard part = shard.value_or(Shard{});
    runWithProgressBar("tune", [&](Progress* p) { rows = runTuning(spec, data, part.index, part.count, o.jobs, p); });
  }
  if (shard) {
    // A shard's rows only (the report needs them all: --merge), published as one folder.
    const std::filesystem::path target = std::filesystem::path(o.output) / shardFolderName(*shard);
    auto tmp = makeTemporaryFolder(target);
    if (!tmp) return fail(tmp.error());
    if (Status st = writeTuneResults(rows, *tmp); !st) return fail(st.error());
    if (Status st = publishFolder(*tmp, target); !st) return fail(st.error());
    std::printf("shard %d of %d%s: %zu rows (%zu of %zu configurations x %zu datasets) -> %s\n", shard->index,
                shard->count, o.shard.empty() ? " (from SLURM_ARRAY_TASK_ID)" : "", rows.size(),
                rows.size() / std::max<size_t>(1, spec.datasets.size()), configs.size(), spec.datasets.size(),
                target.string().c_str());
    return kExitOk;
  }
  if (Status st = writeTuneResults(rows, o.output); !st) return fail(st.error());
  const std::filesystem::path dir = o.output;

  const TuneChoice best = chooseBest(rows);
  if (best.config < 0) return fail(Error{o.spec, "", "no results"});
  const std::vector<int> ranked = rankConfigurations(rows);

  // The report dataset: the first test dataset, else the first one.
  size_t reportIndex = 0;
  for (size_t i = 0; i < spec.datasets.size(); ++i)
    if (spec.datasets[i].test) {
      reportIndex = i;
      break;
    }
  const TuneDataset& report = spec.datasets[reportIndex];

  // best_session.json: the template session (or the dataset's defaults) growing the best seedling.
  Result<TuneData> reportData = loadTuneData(spec, reportIndex, false, o.jobs);
  if (!reportData) return fail(reportData.error());
  Session session;
  if (!spec.session.empty()) {
    std::filesystem::path tpl = spec.session;
    if (tpl.is_relative()) tpl = spec.baseDir / tpl;
    auto s = loadSession(tpl);
    if (!s) return fail(s.error());
    session = *s;
  } else {
    session = defaultSessionFor(*reportData->volume, report.dataset.source);
  }
  session.dataset = report.dataset;
  if (session.dataset.source != "phantom") {
    std::filesystem::path p = session.dataset.source;
    if (p.is_relative())
      session.dataset.source = std::filesystem::absolute(spec.baseDir / p).lexically_normal().string();
  }
  Seedling chosen = configs[size_t(best.config)];
  chosen.growth.seedVoxel = reportData->seedVoxel;
  session.seedlings = {chosen};
  if (Status st = saveSession(session, dir / "best_session.json"); !st) return fail(st.error());

  // Dice against voxels grown on the report dataset for the best few.
  LinePlot plot;
  plot.title = "Dice vs voxels grown on " + report.name + " (best by mean train Dice)";
  plot.xLabel = "voxels grown";
  plot.yLabel = "Dice";
  plot.yLo = 0;
  plot.yHi = 1;
  for (size_t k = 0; k < ranked.size() && k < 5; ++k)
    if (const TuneRow* r = findRow(rows, ranked[k], report.name)) {
      PlotSeries series{"#" + std::to_string(r->config) + " " + describe(configs[size_t(r->config)]), {{0, 0}}};
      series.points.insert(series.points.end(), r->curve.begin(), r->curve.end());
      plot.series.push_back(series);
    }
  if (Status st = writeLinePlot(plot, dir / "dice_vs_voxels.png"); !st) return fail(st.error());

  // Summary: the best overall, and the best with and without the vesselness term.
  auto summarize = [&](int config) {
    json j = {{"config", config}, {"settings", describe(configs[size_t(config)])}};
    double sum = 0;
    int n = 0;
    for (const TuneRow& r : rows)
      if (r.config == config) {
        j[r.test ? "test_dice" : "train_dice"][r.dataset] = r.scores.dice;
        if (!r.test) sum += r.scores.dice, ++n;
      }
    j["mean_train_dice"] = n ? sum / n : 0.0;
    return j;
  };
  json summary = {{"configurations", configs.size()}, {"rows", rows.size()}, {"best", summarize(best.config)}};
  for (bool withVesselness : {false, true})
    for (int c : ranked)
      if ((configs[size_t(c)].growth.weights.vesselness > 0) == withVesselness) {
        summary[withVesselness ? "best_with_vesselness" : "best_without_vesselness"] = summarize(c);
        break;
      }
  if (Status st = writeFileAtomic(dir / "summary.json", jsonText(summary) + "\n"); !st) return fail(st.error());
  // With --json stdout is one JSON document (json.load works on it); the text line goes to stderr.
  std::fprintf(o.json ? stderr : stdout, "%zu rows (%zu configurations x %zu datasets%s) -> %s\n", rows.size(),
               configs.size(), spec.datasets.size(), o.shard.empty() ? "" : (", shard " + o.shard).c_str(),
               dir.string().c_str());
  if (o.json) {
    printJson(summary);
    return kExitOk;
  }
  for (const char* key : {"best", "best_without_vesselness", "best_with_vesselness"}) {
    if (!summary.contains(key)) continue;
    const json& b = summary[key];
    std::string test;
    if (b.contains("test_dice"))
      for (const auto& [name, dice] : b["test_dice"].items())
        test += (test.empty() ? ", held-out Dice " : ", ") + name + "=" + fixedText(dice.get<double>(), 4);
    std::printf("%-24s #%d %s: mean train Dice %s%s\n", key, b["config"].get<int>(),
                b["settings"].get<std::string>().c_str(), fixedText(b["mean_train_dice"].get<double>(), 4).c_str(),
                test.c_str());
  }
  std::printf("summary: %s\n", (dir / "summary.json").string().c_str());
  return kExitOk;
}

}  // namespace seed::cli
