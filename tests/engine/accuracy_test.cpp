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

  const auto dir = std::filesystem::temp_directory_path() / "seedlings_accuracy_test";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(writeAccuracyReport(*report, dir).ok());
  for (const char* f : {"accuracy.md", "accuracy.csv", "error_vs_time.png", "error_vs_bits.png"})
    EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
  std::filesystem::remove_all(dir);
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
