// SPDX-License-Identifier: MIT
#include "engine/studies/tuning.h"
#include "tests/test_temp_dir.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace seed {
namespace {

namespace fs = std::filesystem;

TuneRow row(int config, const char* dataset, bool test, int64_t grown, int64_t truth, int64_t tp) {
  TuneRow r;
  r.config = config;
  r.dataset = dataset;
  r.test = test;
  r.scores = overlapScores(grown, truth, tp);
  return r;
}

TEST(Tuning, ChooseBestIgnoresTestRows) {
  // Config 1 is best on test, config 0 on the mean of the train rows.
  const std::vector<TuneRow> rows = {row(0, "a", false, 10, 10, 9), row(0, "b", false, 10, 10, 8),
                                     row(0, "t", true, 10, 10, 1),  row(1, "a", false, 10, 10, 9),
                                     row(1, "b", false, 10, 10, 6), row(1, "t", true, 10, 10, 10)};
  const TuneChoice c = chooseBest(rows);
  EXPECT_EQ(c.config, 0);
  EXPECT_DOUBLE_EQ(c.meanTrainDice, 0.85);
  EXPECT_EQ(rankConfigurations(rows), (std::vector<int>{0, 1}));
  // Ties go to the lower index; no train rows at all: every row counts.
  EXPECT_EQ(chooseBest({row(3, "a", false, 4, 4, 2), row(2, "a", false, 4, 4, 2)}).config, 2);
  EXPECT_EQ(chooseBest({row(0, "t", true, 4, 4, 1), row(1, "t", true, 4, 4, 3)}).config, 1);
  EXPECT_EQ(chooseBest({}).config, -1);
}

TEST(Tuning, GridOrderAndResultsRoundTrip) {
  TuneSpec spec;
  spec.weights = {PriorityWeights{1, 0, 0, 0}, PriorityWeights{0.5f, 0, 0, 0.5f}};
  spec.materials = {{600, 2000}, {500, 1500}};
  spec.softness = {0};
  spec.eligibility = {0.2f, 0.3f, 0.4f};
  const std::vector<Seedling> configs = tuneConfigurations(spec);
  ASSERT_EQ(configs.size(), 12u);
  EXPECT_EQ(configs[1].growth.eligibility, 0.3f) << "eligibility varies fastest";
  EXPECT_EQ(configs[3].growth.material.lo, 500.0f);
  EXPECT_EQ(configs[6].growth.weights.vesselness, 0.5f) << "weights slowest";

  std::vector<TuneRow> rows = {row(7, "a", false, 100, 80, 70), row(11, "t", true, 5, 6, 4)};
  rows[0].seedling = configs[7];
  rows[0].curve = {{50, 0.5}, {100, 0.777778}};
  rows[0].stop = GrowthStop::Budget;
  rows[1].seedling = configs[11];
  const fs::path dir = seed::testing::testTempDir("seedlings_tuning_");
  ASSERT_TRUE(writeTuneResults(rows, dir).ok());
  auto back = readTuneResults(dir, configs);
  ASSERT_TRUE(back.ok()) << back.error().message();
  ASSERT_EQ(back->size(), 2u);
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ((*back)[i].config, rows[i].config);
    EXPECT_EQ((*back)[i].dataset, rows[i].dataset);
    EXPECT_EQ((*back)[i].test, rows[i].test);
    EXPECT_EQ((*back)[i].scores, rows[i].scores);
    EXPECT_EQ((*back)[i].stop, rows[i].stop);
    EXPECT_EQ((*back)[i].seedling, rows[i].seedling);
    EXPECT_EQ((*back)[i].curve, rows[i].curve);
  }
  // A configuration the spec does not have is an error.
  EXPECT_FALSE(readTuneResults(dir, std::vector<Seedling>(configs.begin(), configs.begin() + 8)).ok());
}

TEST(Tuning, EvaluationMatchesAFloodFillOracle) {
  // Classification only with a hard step and eligibility 1: the grown set is the 26-connected
  // component of in-range voxels around the seed; on the phantom's truth-sized budget the row's
  // scores must equal scoring that set directly.
  TuneSpec spec;
  TuneDataset ds;
  ds.name = "p";
  ds.dataset.phantom.size = 32;
  spec.datasets = {ds};
  Result<TuneData> data = loadTuneData(spec, 0, false, 1);
  ASSERT_TRUE(data.ok());
  Seedling s;
  s.growth.weights = PriorityWeights{1, 0, 0, 0};
  s.growth.material = TargetMaterial{MaterialSource::ValueRange, 600, 1e6f, 0, {}};
  s.growth.eligibility = 1.0f;
  const TuneRow r = evaluateConfiguration(*data, s, 0, 50);
  // Oracle: BFS over 26 neighbours.
  const Volume& v = *data->volume;
  const glm::ivec3 d = v.dims();
  std::vector<uint8_t> grown(size_t(v.geometry().voxelCount()), 0);
  std::vector<glm::ivec3> stack = {data->seedVoxel};
  grown[size_t(v.index(data->seedVoxel.x, data->seedVoxel.y, data->seedVoxel.z))] = 1;
  while (!stack.empty()) {
    const glm::ivec3 p = stack.back();
    stack.pop_back();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const glm::ivec3 q = p + glm::ivec3(dx, dy, dz);
          if (glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, d))) continue;
          const size_t i = size_t(v.index(q.x, q.y, q.z));
          if (grown[i] || v.at(int64_t(i)) < 600) continue;
          grown[i] = 1;
          stack.push_back(q);
        }
  }
  EXPECT_EQ(r.scores, scoreMasks(grown, data->truth));
  EXPECT_GT(r.scores.grown, 50);
  ASSERT_FALSE(r.curve.empty());
  EXPECT_EQ(r.curve.back(), glm::dvec2(double(r.scores.grown), r.scores.dice));
}

TEST(Tuning, SpecErrorsNameTheirPointer) {
  const fs::path dir = seed::testing::testTempDir("seedlings_tuning_");
  struct Case {
    const char* text;
    const char* field;
  };
  for (const Case& c : std::vector<Case>{
           {R"({"datasets": []})", "/datasets"},
           {R"({"datasets": [{"name": "a", "phantom": {}}], "grid": {"eligibility": [2]}})", "/grid/eligibility/0"},
           {R"({"datasets": [{"name": "a", "phantom": {}}], "grid": {"weights": [[0, 0, 0]]}})", "/grid/weights/0"},
           {R"({"datasets": [{"name": "a", "phantom": {}}], "base": {"growth": {"eligibility": -1}}})",
            "/base/growth/eligibility"},
           {R"({"datasets": [{"name": "a", "volume": "x.nii"}]})", "/datasets/0/mask"},
           {R"({"datasets": [{"name": "a", "phantom": {}}, {"name": "a", "phantom": {}}]})", "/datasets/1/name"},
           {R"({"datasets": [{"name": "a", "phantom": {}, "role": "dev"}]})", "/datasets/0/role"},
           {R"({"datasets": [{"name": "a", "phantom": {}}], "typo": 1})", "/typo"}}) {
    SCOPED_TRACE(c.text);
    std::ofstream(dir / "s.json") << c.text;
    Result<TuneSpec> s = loadTuneSpec(dir / "s.json");
    ASSERT_FALSE(s.ok());
    EXPECT_EQ(s.error().field, c.field) << s.error().message();
  }
}

}  // namespace
}  // namespace seed
