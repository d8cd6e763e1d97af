// SPDX-License-Identifier: MIT
// ParaView presets: export then import gives the same TransferFunction exactly; midpoint and
// sharpness follow VTK's piecewise function (an oracle written from its documented formula);
// hostile files are refused with the JSON pointer of the first bad value.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/scene/tf_preset.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path tempDir() {
  const fs::path dir = fs::temp_directory_path() / ("seed_tf_preset_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

fs::path writeText(const std::string& name, const std::string& text) {
  const fs::path file = tempDir() / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

TEST(TfPreset, ExportThenImportGivesTheSameTransferFunction) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  int checked = 0;
  for (const std::string& name : presetNames())
    for (auto [lo, hi] : {std::pair{0.0f, 255.0f}, std::pair{-1024.0f, 3071.0f}, std::pair{0.1f, 0.30000001f}}) {
      TransferFunction tf;
      ASSERT_TRUE(presetTransferFunction(name, lo, hi, tf));
      for (OpacityPoint& p : tf.opacity) p.opacity = std::min(1.0f, p.opacity * (0.5f + unit(rng)));  // odd floats
      Result<std::string> text = paraViewPresetText(name, tf);
      ASSERT_TRUE(text.ok()) << text.error().message();
      Result<std::vector<NamedTransferFunction>> back = paraViewPresetsFromText(*text, "p.json");
      ASSERT_TRUE(back.ok()) << back.error().message();
      ASSERT_EQ(back->size(), 1u);
      EXPECT_EQ((*back)[0].name, name);
      EXPECT_EQ((*back)[0].tf, tf) << *text;
      ++checked;
    }
  EXPECT_EQ(checked, 24);
}

TEST(TfPreset, TheFileIsParaViewsFormat) {
  TransferFunction tf;
  tf.opacity = {{10, 0}, {20, 0.25f}};
  tf.color = {{10, {1, 0, 0}}, {20, {0, 0.5f, 1}}};
  const fs::path file = tempDir() / "format.json";
  ASSERT_TRUE(writeParaViewPreset("mine", tf, file).ok());
  std::ifstream in(file);
  const json j = json::parse(in);
  ASSERT_TRUE(j.is_array());
  ASSERT_EQ(j.size(), 1u);
  EXPECT_EQ(j[0]["Name"], "mine");
  EXPECT_EQ(j[0]["ColorSpace"], "RGB");
  EXPECT_EQ(j[0]["RGBPoints"], json::parse("[10, 1, 0, 0, 20, 0, 0.5, 1]"));
  EXPECT_EQ(j[0]["Points"], json::parse("[10, 0, 0.5, 0, 20, 0.25, 0.5, 0]"));
  for (const auto& e : fs::directory_iterator(tempDir()))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
}

// Empty lists mean white and transparent here; exported as such, they evaluate the same.
TEST(TfPreset, EmptyColourAndOpacityExportAsWhiteAndTransparent) {
  TransferFunction tf;
  tf.opacity = {{0, 0.1f}, {1, 0.9f}};
  Result<std::vector<NamedTransferFunction>> back = paraViewPresetsFromText(*paraViewPresetText("w", tf), "w.json");
  ASSERT_TRUE(back.ok());
  TransferFunction none;
  Result<std::vector<NamedTransferFunction>> clear = paraViewPresetsFromText(*paraViewPresetText("c", none), "c");
  ASSERT_TRUE(clear.ok());
  for (float x = -1; x <= 2; x += 0.01f) {
    EXPECT_EQ(evalColor((*back)[0].tf, x), glm::vec3(1.0f));
    EXPECT_EQ(evalOpacity((*back)[0].tf, x), evalOpacity(tf, x));
    EXPECT_EQ(evalOpacity((*clear)[0].tf, x), 0.0f);
  }
}

TEST(TfPreset, GradientOpacityHasNoPresetFieldAndIsRefused) {
  TransferFunction tf;
  tf.opacity = {{0, 0}, {1, 1}};
  tf.gradientOpacity = {{0, 0}, {10, 1}};
  Result<std::string> text = paraViewPresetText("g", tf);
  ASSERT_FALSE(text.ok());
  EXPECT_NE(text.error().reason.find("gradient opacity"), std::string::npos);
  EXPECT_FALSE(writeParaViewPreset("g", tf, tempDir() / "g.json").ok());
  EXPECT_FALSE(fs::exists(tempDir() / "g.json"));
}

// VTK's vtkPiecewiseFunction between nodes (x0, v0, m, s) and (x1, v1), as its documentation and
// source describe it, for s < 0.01 (linear) and s > 0.99 (constant).
double vtkSegment(double x, double x0, double v0, double m, double s, double x1, double v1) {
  double t = (x - x0) / (x1 - x0);
  t = t < m ? 0.5 * t / m : 0.5 + 0.5 * (t - m) / (1.0 - m);
  if (s > 0.99) return t < 0.5 ? v0 : v1;
  return (1 - t) * v0 + t * v1;
}

TEST(TfPreset, MidpointAndSharpnessFollowParaViewsPiecewiseFunction) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 200; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial) + " (rng seed 11)");
    const int n = 2 + int(rng() % 4);
    json points = json::array();
    std::vector<std::array<double, 4>> nodes;
    double x = -50 + 100 * unit(rng);
    for (int i = 0; i < n; ++i) {
      const double sharpChoices[] = {0.0, 0.005, 1.0, 0.995};
      const std::array<double, 4> node = {x, double(float(unit(rng))), 0.02 + 0.96 * unit(rng),
                                          sharpChoices[rng() % 4]};
      nodes.push_back(node);
      for (double v : node) points.push_back(v);
      x += 1 + 20 * unit(rng);
    }
    const json preset = json::array({{{"Name", "m"}, {"RGBPoints", {0, 1, 1, 1}}, {"Points", points}}});
    Result<std::vector<NamedTransferFunction>> tf = paraViewPresetsFromText(preset.dump(), "m.json");
    ASSERT_TRUE(tf.ok()) << tf.error().message();
    for (size_t k = 0; k + 1 < nodes.size(); ++k) {
      const auto& a = nodes[k];
      const auto& b = nodes[k + 1];
      for (int i = 0; i <= 200; ++i) {
        const double xi = a[0] + (b[0] - a[0]) * i / 200.0;
        const double want = vtkSegment(xi, a[0], a[1], a[2], a[3], b[0], b[1]);
        const double at = a[0] + a[2] * (b[0] - a[0]);
        if (a[3] > 0.99 && std::abs(xi - at) < 1e-4 * (b[0] - a[0])) continue;  // the step itself: float rounding
        // Node x values are stored as floats: ~4e-6 at |x| < 60, times slopes up to 25 per unit.
        EXPECT_NEAR(evalOpacity((*tf)[0].tf, float(xi)), want, 2e-4) << "x " << xi << " segment " << k;
      }
    }
  }
}

TEST(TfPreset, SharpnessBetweenLinearAndStepIsRefusedNotIgnored) {
  const std::string text =
      R"([{"Name": "s", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0, 1, 1, 0.5, 0.3, 2, 0, 0.5, 0]}])";
  Result<std::vector<NamedTransferFunction>> r = paraViewPresetsFromText(text, "s.json");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "s.json");
  EXPECT_EQ(r.error().field, "/0/Points/7");
  EXPECT_NE(r.error().reason.find("sharpness 0.3"), std::string::npos) << r.error().reason;
  // The last point's midpoint and sharpness shape no segment (as in VTK), so they pass.
  const std::string last = R"([{"Name": "s", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0, 1, 1, 0.2, 0.3]}])";
  EXPECT_TRUE(paraViewPresetsFromText(last, "s.json").ok());
}

struct Hostile {
  const char* text;
  const char* field;
  const char* reason;  // a substring of the reason
};

TEST(TfPreset, HostileFilesGetTheirPointerAndReason) {
  const std::vector<Hostile> cases = {
      {R"({"Name": "x"})", "", "must be a list of presets"},
      {"[]", "", "empty list"},
      {"[3]", "/0", "must be an object"},
      {R"([{"Name": 3, "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0]}])", "/0/Name", "must be a string"},
      {R"([{"RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0]}])", "/0/Name", "is required"},
      {R"([{"Name": "a", "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints", "is required"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1]}])", "/0/Points", "is required"},
      {R"([{"Name": "a", "RGBPoints": [], "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints", "empty list"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": []}])", "/0/Points", "empty list"},
      {R"([{"Name": "a", "RGBPoints": "red", "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints", "must be an array"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1], "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints", "not a multiple of 4"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0, 1]}])", "/0/Points",
       "not a multiple of 4"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, "1", 1], "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints/2",
       "must be a number"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [1e300, 0, 0.5, 0]}])", "/0/Points/0", "finite"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [1e999, 0, 0.5, 0]}])", "", "number overflow"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0, -1, 1, 0.5, 0]}])", "/0/Points/4",
       "sorted: -1 after 0"},
      {R"([{"Name": "a", "RGBPoints": [5, 1, 1, 1, 4, 0, 0, 0], "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints/4",
       "sorted"},
      {R"([{"Name": "a", "RGBPoints": [0, 1.5, 1, 1], "Points": [0, 0, 0.5, 0]}])", "/0/RGBPoints/1", "in [0, 1]"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, -0.1, 0.5, 0]}])", "/0/Points/1", "opacity"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 2, 0, 1, 1, 0.5, 0]}])", "/0/Points/2",
       "midpoint"},
      {R"([{"Name": "a", "ColorSpace": "Diverging", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0]}])",
       "/0/ColorSpace", "\"Diverging\" is not supported"},
      {R"([{"Name": "a", "IndexedColors": [1, 0, 0], "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0]}])",
       "/0/IndexedColors", "unknown field"},
      {R"([{"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0]},
          {"Name": "a", "RGBPoints": [0, 1, 1, 1], "Points": [0, 0, 0.5, 0]}])",
       "/1/Name", "preset 0's name"},
  };
  int i = 0;
  for (const Hostile& c : cases) {
    SCOPED_TRACE(c.text);
    const fs::path file = writeText("hostile_" + std::to_string(i++) + ".json", c.text);
    Result<std::vector<NamedTransferFunction>> r = readParaViewPresets(file);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, file.string());
    EXPECT_EQ(r.error().field, c.field);
    EXPECT_NE(r.error().reason.find(c.reason), std::string::npos) << r.error().message();
  }
}

TEST(TfPreset, NaNAndDeepNestingAreSyntaxErrorsWithALocation) {
  const fs::path nan = writeText("nan.json", "[{\"Name\": \"a\",\n \"Points\": [0, NaN, 0.5, 0]}]");
  Result<std::vector<NamedTransferFunction>> r = readParaViewPresets(nan);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("line 2"), std::string::npos) << r.error().message();
  const fs::path deep = writeText("deep.json", std::string(10000, '[') + std::string(10000, ']'));
  r = readParaViewPresets(deep);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("nest"), std::string::npos) << r.error().message();
  r = readParaViewPresets(tempDir() / "missing.json");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().reason.find("cannot open"), std::string::npos) << r.error().message();
}

TEST(TfPreset, UsePresetsAddsEachAndActivatesTheFirst) {
  Session s;
  s.transferFunctions["opaque"] = TransferFunction{{{0, 1}}, {}, {}};
  const TransferFunction a{{{0, 0.5f}}, {}, {}}, b{{{1, 0.25f}}, {}, {}};
  usePresets(s, {{"opaque", a}, {"second", b}});
  EXPECT_EQ(s.activeTransferFunction, "opaque");
  EXPECT_EQ(s.transferFunctions.at("opaque"), a) << "replaced by the preset of the same name";
  EXPECT_EQ(s.transferFunctions.at("second"), b);
  usePresets(s, {{"second", a}});
  EXPECT_EQ(s.activeTransferFunction, "second");
  EXPECT_EQ(s.activeTf(), a);
}

}  // namespace
}  // namespace seed
