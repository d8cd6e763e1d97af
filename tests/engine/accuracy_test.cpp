// SPDX-License-Identifier: MIT
#include "engine/accuracy.h"

#include <filesystem>
#include <map>

#include <gtest/gtest.h>

namespace seed {
namespace {

TEST(Accuracy, ReportsEveryKnobWithSaneErrors) {
  auto loaded = openSessionOrVolume("sphere");
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  AccuracyOptions o;
  o.width = o.height = 48;
  o.repeats = 1;
  auto report = measureAccuracy(*loaded, "sphere", o);
  ASSERT_TRUE(report.ok()) << report.error().message();
  std::map<std::string, std::map<std::string, double>> rmse;
  int defaults = 0;
  for (const AccuracyPoint& p : report->points) {
    EXPECT_TRUE(std::isfinite(p.rmse) && std::isfinite(p.timeMs)) << p.knob << " " << p.setting;
    rmse[p.knob][p.setting] = p.rmse;
    defaults += p.isDefault;
  }
  for (const char* knob : {"step (reference)", "step (cache)", "value bits", "illumination bits",
                           "distance bits", "cache vs direct", "RLE", "early termination", "MIP"})
    EXPECT_TRUE(rmse.count(knob)) << knob;
  EXPECT_GE(defaults, 9);
  // Finer steps are closer to the fine reference; more bits are closer to float.
  EXPECT_LT(rmse["step (reference)"]["0.25"], rmse["step (reference)"]["2"]);
  EXPECT_LT(rmse["value bits"]["12"], rmse["value bits"]["4"]);
  EXPECT_LT(rmse["illumination bits"]["12"], rmse["illumination bits"]["4"]);
  EXPECT_LT(rmse["distance bits"]["12"], rmse["distance bits"]["4"]);
  // Stopping at 0.9 opacity costs accuracy; 1.0 (never) is at least as good as 0.99.
  EXPECT_LE(rmse["early termination"]["1"], rmse["early termination"]["0.9"]);
  EXPECT_GT(report->stepOrderReference, 0.5);
  // The step sweep covers 2 .. 1/8 voxel and the choice is one of its settings.
  for (const char* step : {"2", "1", "0.5", "0.25", "0.125"}) EXPECT_TRUE(rmse["step (cache)"].count(step)) << step;
  EXPECT_TRUE(rmse["step (cache)"].count(report->paretoStep)) << report->paretoStep;
  EXPECT_TRUE(rmse["early termination"].count(report->paretoEarlyTermination));

  const auto dir = std::filesystem::temp_directory_path() / "seedlings_accuracy_test";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(writeAccuracyReport(*report, dir).ok());
  for (const char* f : {"accuracy.md", "accuracy.csv", "error_vs_time.png", "error_vs_bits.png"})
    EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
  std::filesystem::remove_all(dir);
}

AccuracyPoint point(const std::string& knob, const std::string& setting, double ms, double rmse) {
  AccuracyPoint p;
  p.knob = knob;
  p.setting = setting;
  p.timeMs = ms;
  p.rmse = rmse;
  return p;
}

TEST(Accuracy, ParetoChoiceMinimisesErrorTimesTimeOnTheFront) {
  // Products 0.1, 0.045, 0.03, 0.048: halving 1 -> 0.5 doubles time but cuts error 3x; halving
  // again doubles time for 1.25x. The other knob's points are ignored.
  std::vector<AccuracyPoint> pts = {point("step", "2", 1, 0.1), point("step", "1", 1.5, 0.03),
                                    point("step", "0.5", 3, 0.01), point("step", "0.25", 6, 0.008),
                                    point("other", "x", 0.001, 1e-9)};
  EXPECT_EQ(pts[size_t(paretoChoice(pts, "step"))].setting, "0.5");
  EXPECT_EQ(paretoChoice(pts, "absent"), -1);
  // Within 10% of the best product the faster setting wins.
  pts[3].rmse = 0.0048;  // product 0.0288, 4% better than 0.5's
  EXPECT_EQ(pts[size_t(paretoChoice(pts, "step"))].setting, "0.5");
  pts[3].rmse = 0.004;  // 0.024: 20% better, chosen
  EXPECT_EQ(pts[size_t(paretoChoice(pts, "step"))].setting, "0.25");
  // A dominated point never wins, even with a small product from a zero time.
  pts.push_back(point("step", "slow", 7, 0.01));
  pts.push_back(point("step", "free", 0, 0.5));
  const int c = paretoChoice(pts, "step");
  EXPECT_NE(pts[size_t(c)].setting, "slow");
}

TEST(Accuracy, IncrementalSeedlingDistancesMatchFromScratch) {
  const auto session = std::filesystem::path(SEEDLINGS_SOURCE_DIR) / "assets/sessions/phantom.json";
  auto loaded = openSessionOrVolume(session.string());
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  ASSERT_FALSE(loaded->session.seedlings.empty());
  AccuracyOptions o;
  o.width = o.height = 48;
  o.repeats = 1;
  auto report = measureAccuracy(*loaded, "phantom", o);
  ASSERT_TRUE(report.ok()) << report.error().message();
  int found = 0;
  for (const AccuracyPoint& p : report->points) {
    if (p.knob != "seedling distance") continue;
    ++found;
    EXPECT_EQ(p.rmse, 0.0) << p.setting;  // the same bytes either way
    EXPECT_GT(p.timeMs, 0.0);
  }
  EXPECT_EQ(found, 2);
}

}  // namespace
}  // namespace seed
