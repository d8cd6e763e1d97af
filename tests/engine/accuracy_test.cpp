// SPDX-License-Identifier: MIT
#include "engine/studies/accuracy.h"
#include "engine/scene/dataset.h"
#include "tests/test_temp_dir.h"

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
  for (const char* knob : {"step (reference)", "step (cache)", "value bits", "illumination bits", "normal bits",
                           "distance bits", "cache vs direct", "RLE", "early termination", "MIP"})
    EXPECT_TRUE(rmse.count(knob)) << knob;
  EXPECT_GE(defaults, 9);
  // Finer steps are closer to the fine reference; more bits are closer to float.
  EXPECT_LT(rmse["step (reference)"]["0.25"], rmse["step (reference)"]["2"]);
  EXPECT_LT(rmse["value bits"]["12"], rmse["value bits"]["4"]);
  EXPECT_LT(rmse["illumination bits"]["12"], rmse["illumination bits"]["4"]);
  EXPECT_LT(rmse["normal bits"]["12"], rmse["normal bits"]["4"]);
  EXPECT_LT(rmse["distance bits"]["12"], rmse["distance bits"]["4"]);
  // Stopping at 0.9 opacity costs accuracy; 1.0 (never) is at least as good as 0.99.
  EXPECT_LE(rmse["early termination"]["1"], rmse["early termination"]["0.9"]);
  EXPECT_GT(report->stepOrderReference, 0.5);
  // The step sweep covers 2 .. 1/8 voxel and the choice is one of its settings.
  for (const char* step : {"2", "1", "0.5", "0.25", "0.125"}) EXPECT_TRUE(rmse["step (cache)"].count(step)) << step;
  EXPECT_TRUE(rmse["step (cache)"].count(report->paretoStep)) << report->paretoStep;
  EXPECT_TRUE(rmse["early termination"].count(report->paretoEarlyTermination));

  const auto dir = seed::testing::testTempDir("seedlings_accuracy_");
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

TEST(Accuracy, ParetoChoiceRefinesWhileItPaysAndFits) {
  std::vector<AccuracyPoint> pts = {point("step", "0.125", 44, 0.0007), point("step", "2", 4, 0.02),
                                    point("step", "1", 7, 0.01),        point("step", "0.5", 13, 0.004),
                                    point("step", "0.25", 20, 0.0017),  point("other", "x", 0.001, 1e-9)};
  auto choice = [&](double budget) {
    const int c = paretoChoice(pts, "step", budget);
    return c < 0 ? std::string("none") : pts[size_t(c)].setting;
  };
  EXPECT_EQ(choice(33), "0.25");  // 0.125 would be invisible but is over budget
  EXPECT_EQ(choice(50), "0.125");
  EXPECT_EQ(choice(10), "1");
  EXPECT_EQ(choice(1), "2");  // nothing fits: the fastest
  EXPECT_EQ(paretoChoice(pts, "absent", 33), -1);
  // Never finer than invisible: once 0.5 is under the display quantum, 0.25 buys nothing visible.
  pts[3].rmse = 0.001;
  pts[4].rmse = 0.0009;
  pts[0].rmse = 0.0008;
  EXPECT_EQ(choice(50), "0.5");
  // A floor: halving 0.5 -> 0.25 cuts the error by less than a third, so 0.5 it is.
  pts[3].rmse = 0.004;
  pts[4].rmse = 0.003;
  pts[0].rmse = 0.0005;
  EXPECT_EQ(choice(50), "0.5");
  pts[4].rmse = 0.0017;
  // The budget is checked against the slowest transfer function when it is known...
  pts[4].worstMs = 34;
  EXPECT_EQ(choice(33), "0.5");
  // ... with 20% slack for the current default, so that noise at the budget does not flip it.
  pts[4].isDefault = true;
  EXPECT_EQ(choice(33), "0.25");
  pts[4].worstMs = 40;
  EXPECT_EQ(choice(33), "0.5");
  // Two invisible settings with times within the slack: the default stays.
  {
    std::vector<AccuracyPoint> flat = {point("step", "2", 0.84, 0.00039), point("step", "1", 0.80, 0.00040)};
    flat[0].isDefault = true;
    EXPECT_EQ(flat[size_t(paretoChoice(flat, "step", 33))].setting, "2");
    flat[0].timeMs = 1.2;  // 50% slower: no longer a tie
    EXPECT_EQ(flat[size_t(paretoChoice(flat, "step", 33))].setting, "1");
  }
  // A dominated point is never chosen, however cheap its worst case.
  pts.push_back(point("step", "slow", 30, 0.005));
  pts.back().worstMs = 1;
  EXPECT_EQ(choice(33), "0.5");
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
