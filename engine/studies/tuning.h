// SPDX-License-Identifier: MIT
#pragma once
// Tuning seedling priorities on datasets with ground truth: a grid of configurations (weights x
// material range x softness x eligibility over a base seedling), each grown to its stop on every
// dataset and scored against the truth (engine/grow/metrics.h). The best configuration is chosen by
// its mean Dice over the "train" datasets only, so "test" rows report held-out accuracy.
// Deterministic: rows depend only on the spec, whatever the shard or job count.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/grow/growth.h"
#include "engine/grow/metrics.h"
#include "engine/grow/priority.h"
#include "engine/scene/session.h"

namespace seed {

struct TuneDataset {
  std::string name;
  bool test = false;     // "role": "train" (default) or "test"
  DatasetSpec dataset;   // "phantom" (its truth is its mask) or a volume path
  std::string maskPath;  // required unless phantom; voxels > 0.5 are inside
  bool hasSeed = false;  // else: the phantom's root voxel (required for other volumes)
  glm::ivec3 seedVoxel{0};
};

struct TuneSpec {
  Seedling base;  // what the grid does not sweep (falloff, budget, floor, value range, matte)
  std::vector<PriorityWeights> weights;
  std::vector<glm::vec2> materials;  // (lo, hi), data units
  std::vector<float> softness;
  std::vector<float> eligibility;
  std::vector<TuneDataset> datasets;
  int64_t checkpointEvery = 1000;  // voxels between Dice checkpoints of the curves
  VesselnessParams vesselness;
  std::string session;            // template for best_session.json (camera, maps); may be empty
  std::filesystem::path baseDir;  // the spec's folder: relative paths resolve against it
};
// Errors carry the spec file and a JSON pointer.
Result<TuneSpec> loadTuneSpec(const std::filesystem::path& file);

// The grid in a fixed order (weights slowest, eligibility fastest); seed voxels are per dataset.
std::vector<Seedling> tuneConfigurations(const TuneSpec& spec);

// A dataset loaded for tuning: volume, sampler, truth, vesselness (only if some config uses it).
struct TuneData {
  TuneDataset spec;
  std::shared_ptr<const Volume> volume;
  std::unique_ptr<Sampler> sampler;
  std::unique_ptr<PriorityField> vesselness;
  std::vector<uint8_t> truth;
  glm::ivec3 seedVoxel{0};
};
// `progress` (may be null) moves through reading or making the volume, the sampler and the vesselness.
Result<TuneData> loadTuneData(const TuneSpec& spec, size_t datasetIndex, bool needVesselness, int threads,
                              Progress* progress = nullptr);

struct TuneRow {
  int config = 0;
  std::string dataset;
  bool test = false;
  Seedling seedling;  // the configuration, with this dataset's seed voxel
  OverlapScores scores;
  GrowthStop stop = GrowthStop::None;
  double timeMs = 0;
  std::vector<glm::dvec2> curve;  // (voxels grown, Dice) at checkpoints and at the end
};

// Grows one configuration to its stop on one dataset. Thread-safe for distinct calls.
TuneRow evaluateConfiguration(const TuneData& data, const Seedling& config, int configIndex, int64_t checkpointEvery);

// Configurations c with c % shardCount == shard, on every dataset, `jobs` at a time (<= 0: all
// cores). Rows ordered by (config, dataset).
std::vector<TuneRow> runTuning(const TuneSpec& spec, const std::vector<TuneData>& data, int shard, int shardCount,
                               int jobs, Progress* progress = nullptr);

// The configuration with the best mean Dice over train rows (all rows if none are train); ties
// go to the lower index. -1 for no rows.
struct TuneChoice {
  int config = -1;
  double meanTrainDice = 0;
};
TuneChoice chooseBest(const std::vector<TuneRow>& rows);
// Configurations by mean train Dice, best first.
std::vector<int> rankConfigurations(const std::vector<TuneRow>& rows);

// results.csv (one row per configuration and dataset; deterministic, so byte-identical whatever
// the shard or job count), curves.csv (config, dataset, voxels, dice) and timings.csv (config,
// dataset, time_ms: the only column that varies run to run); readTuneResults reads them back
// (seedlings rebuilt from `configs`; timings.csv is optional).
Status writeTuneResults(const std::vector<TuneRow>& rows, const std::filesystem::path& dir);
Result<std::vector<TuneRow>> readTuneResults(const std::filesystem::path& dir, const std::vector<Seedling>& configs);

// Every (configuration, dataset) of the spec exactly once: else an Error at `where` listing the
// configurations without rows, so a merge never passes a partial sweep off as whole.
Status checkTuneCoverage(const std::vector<TuneRow>& rows, const TuneSpec& spec, const std::string& where);

}  // namespace seed
