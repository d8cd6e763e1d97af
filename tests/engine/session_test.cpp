// SPDX-License-Identifier: MIT
#include "engine/scene/session.h"
#include "engine/scene/dataset.h"
#include "engine/scene/session_json.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace seed {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

fs::path tempDir(const std::string& name) {
  fs::path dir = fs::temp_directory_path() / ("seedlings_session_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// Every field differs from its default; floats that are not exact in binary on purpose.
Session everyFieldSession() {
  Session s;
  s.dataset.source = "volumes/head.raw";
  s.dataset.phantom = VesselPhantomParams{96, 0xfedcba9876543210ull, 0.1f, 5, 3};
  s.dataset.raw = RawSpec{{7, 8, 9}, ScalarType::I16, {0.3, 1.0 / 3.0, 2.5}, true, 352};
  s.camera = CameraPose{33.3f, -12.7f, 1.7f, 320, 200, Projection::Perspective, 42.1f, 3.3f};
  s.sampling.stepVoxels = 0.3f;
  s.sampling.earlyTermination = 0.95f;
  s.sampling.transparent = {true, 0.1f, 17.25f};
  s.shading.lights = {Light{{0, 0, 1}, {1, 0.9f, 0.8f}, 0.7f}, Light{{0.3f, 0.4f, 0.866f}, {0.2f, 0.3f, 1}, 1.5f}};
  s.shading.material = Material{0.1f, 0.7f, 0.2f, 12.5f};
  s.shading.background = {0.1f, 0.2f, 0.3f};
  TransferFunction a;
  a.opacity = {{0, 0}, {10.5f, 0.3f}, {100, 1}};
  a.color = {{0, {1, 0, 0}}, {50, {0.1f, 0.2f, 0.3f}}};
  a.gradientOpacity = {{0, 0}, {7.7f, 1}};
  TransferFunction b;
  b.opacity = {{-3, 0.01f}};
  s.transferFunctions = {{"bones/skin~x", a}, {"glass", b}};
  s.activeTransferFunction = "glass";
  s.seeds = {Seed{{1.5f, 2.25f, 3.1f}, 0.05f, 0.9f, 12.3f, false, CutSide::KeepBehind},
             Seed{{0, 0, 0}, 0.9f, 0.2f, 0, true, CutSide::KeepFront, {0.6f, 0.0f, -0.8f}}};
  s.sliceWindow = WindowLevel{412.5, -17.25};
  s.memoryBudgetBytes = 123456789;
  s.threads = 3;
  return s;
}

// A valid small session JSON with one seed, for the error cases.
json validJson() {
  Session s;
  TransferFunction tf;
  tf.opacity = {{0, 0}, {100, 1}};
  s.transferFunctions["opaque"] = tf;
  s.seeds = {Seed{}};
  return toJson(s);
}

TEST(Session, RoundTripOfEveryFieldIsExact) {
  const Session s = everyFieldSession();
  const json j = toJson(s);
  // Through text, as files do.
  Result<Session> back = sessionFromJson(json::parse(j.dump(2)), "s.json");
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_TRUE(*back == s);
  EXPECT_EQ(toJson(*back), j);
  // Non-default check of the fixture itself: a default session must differ in every section.
  const Session d;
  EXPECT_NE(s.dataset, d.dataset);
  EXPECT_NE(s.camera, d.camera);
  EXPECT_NE(s.sampling, d.sampling);
  EXPECT_NE(s.shading, d.shading);
  // Files show short decimals, not float noise.
  EXPECT_EQ(j["sampling"]["stepVoxels"].dump(), "0.3");
  EXPECT_EQ(j["seeds"][0]["cut"], "keepBehind");
  EXPECT_EQ(j["dataset"]["raw"]["type"], "int16");
  EXPECT_EQ(j["camera"]["projection"], "perspective");
}

TEST(Session, SaveAndLoadRoundTrip) {
  const fs::path dir = tempDir("save");
  const Session s = everyFieldSession();
  ASSERT_TRUE(saveSession(s, dir / "s.json").ok());
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().filename(), "s.json");  // no temporary left
  Result<Session> back = loadSession(dir / "s.json");
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_TRUE(*back == s);
  std::ifstream in(dir / "s.json");
  std::string first;
  std::getline(in, first);
  std::string second;
  std::getline(in, second);
  EXPECT_EQ(first, "{");
  EXPECT_EQ(second.rfind("  \"", 0), 0u) << "two-space indent: " << second;
}

TEST(Session, MissingFieldsTakeDefaults) {
  json j = {{"transferFunctions", {{"opaque", json::object()}}}};
  Result<Session> s = sessionFromJson(j, "s.json");
  ASSERT_TRUE(s.ok()) << s.error().message();
  Session expected;
  expected.transferFunctions["opaque"] = TransferFunction{};
  EXPECT_TRUE(*s == expected);
  // Without any transfer function the session is unusable.
  Result<Session> none = sessionFromJson(json::object(), "s.json");
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().field, "/transferFunctions");
}

struct BadCase {
  std::string set;     // applied to validJson()
  std::string field;   // expected JSON pointer
  std::string reason;  // expected reason (substring)
};

TEST(Session, BadFieldsNameTheirJsonPointer) {
  const std::vector<BadCase> cases = {
      {"/sampling/stepVoxels=0", "/sampling/stepVoxels", "must be > 0, got 0"},
      {"/sampling/stepVoxels=-0.5", "/sampling/stepVoxels", "must be > 0, got -0.5"},
      {"/camera/zoom=0", "/camera/zoom", "must be > 0, got 0"},
      {"/camera/width=0", "/camera/width", "must be in [1, 16384], got 0"},
      {"/camera/height=16385", "/camera/height", "must be in [1, 16384], got 16385"},
      {"/camera/width=64.5", "/camera/width", "must be an integer, got 64.5"},
      {"/camera/width=wide", "/camera/width", "must be an integer, got \"wide\""},
      {"/camera/projection=fisheye", "/camera/projection", "must be \"orthographic\" or \"perspective\""},
      {"/camera/zom=2", "/camera/zom", "unknown field"},
      {"/transferFunctions/opaque/opacity/1/opacity=1.5", "/transferFunctions/opaque/opacity/1/opacity",
       "must be in [0, 1], got 1.5"},
      {"/transferFunctions/opaque/opacity/0/opacity=-0.1", "/transferFunctions/opaque/opacity/0/opacity",
       "must be in [0, 1], got -0.1"},
      {"/transferFunctions/opaque/opacity/0/value=1000", "/transferFunctions/opaque/opacity/1/value",
       "sorted by value: 100 after 1000"},
      {"/transferFunctions/opaque/color=[{\"value\":5},{\"value\":1}]", "/transferFunctions/opaque/color/1/value",
       "sorted"},
      {"/seeds/0/radiusMm=-1", "/seeds/0/radiusMm", "must be >= 0, got -1"},
      {"/seeds/0/mn=2", "/seeds/0/mn", "must be in [0, 1], got 2"},
      {"/seeds/0/cut=sideways", "/seeds/0/cut", "must be \"none\", \"keepBehind\" or \"keepFront\""},
      {"/seeds/0/cutNormalMm=[0,0,0]", "/seeds/0/cutNormalMm", "non-zero length"},
      {"/sliceWindow={\"window\":0,\"level\":5}", "/sliceWindow/window", "must be > 0"},
      {"/sliceWindow={\"window\":10}", "/sliceWindow/level", ""},
      {"/sliceWindow={\"window\":10,\"level\":1,\"gamma\":2}", "/sliceWindow/gamma", "unknown field"},
      {"/seeds/0/cutNormalRas=[1,0]", "/seeds/0/cutNormalRas", "array of 3 numbers"},
      {"/seeds/0/cutNormalRas=[1e39,0,0]", "/seeds/0/cutNormalRas/0", "finite"},
      {"/activeTransferFunction=nope", "/activeTransferFunction", "no transfer function named \"nope\""},
      {"/shading/lights/0/directionView=[0,0,0]", "/shading/lights/0/directionView", "nonzero"},
      {"/shading/lights/0/color=[1,1]", "/shading/lights/0/color", "array of 3 numbers"},
      {"/shading/background/2=1.5", "/shading/background/2", "must be in [0, 1], got 1.5"},
      {"/sampling/transparent={\"enabled\":true,\"lo\":5,\"hi\":4}", "/sampling/transparent/hi", "must be >= lo"},
      {"/dataset/raw={\"dims\":[2,2,2],\"type\":\"int64\"}", "/dataset/raw/type", "must be one of uint8"},
      {"/dataset/raw={\"dims\":[2,0,2]}", "/dataset/raw/dims/1", "must be >= 1, got 0"},
      {"/dataset/phantom/size=8", "/dataset/phantom/size", "must be in [16, 1024], got 8"},
      {"/memoryBudgetBytes=-5", "/memoryBudgetBytes", "must be >= 1"},
      {"/threads=true", "/threads", "must be an integer"},
      {"/transferFunctions/opaque=[]", "/transferFunctions/opaque", "must be an object"},
      {"/transferFunctions/a~1b={\"opacity\":3}", "/transferFunctions/a~1b/opacity", "must be an array"},
  };
  for (const BadCase& c : cases) {
    json j = validJson();
    ASSERT_TRUE(sessionFromJson(j, "s.json").ok());
    ASSERT_TRUE(applyOverride(j, c.set).ok()) << c.set;
    Result<Session> s = sessionFromJson(j, "s.json");
    ASSERT_FALSE(s.ok()) << c.set;
    EXPECT_EQ(s.error().file, "s.json") << c.set;
    EXPECT_EQ(s.error().field, c.field) << c.set << " -> " << s.error().message();
    EXPECT_NE(s.error().reason.find(c.reason), std::string::npos) << c.set << " -> " << s.error().message();
  }
}

TEST(Session, CutPlaneNormalGivenOnceAndResolvedFromRas) {
  json j = validJson();
  j["seeds"][0]["cut"] = "keepBehind";
  j["seeds"][0]["cutNormalMm"] = {1, 0, 0};
  j["seeds"][0]["cutNormalRas"] = {0, 0, 1};
  Result<Session> both = sessionFromJson(j, "s.json");
  ASSERT_FALSE(both.ok());
  EXPECT_EQ(both.error().field, "/seeds/0/cutNormalRas");
  EXPECT_NE(both.error().reason.find("not both"), std::string::npos) << both.error().message();
  j["seeds"][0].erase("cutNormalMm");
  j["seeds"][0]["cutNormalRas"] = {0, 0, 2};
  Result<Session> s = sessionFromJson(j, "s.json");
  ASSERT_TRUE(s.ok()) << s.error().message();
  EXPECT_EQ(s->seeds[0].cutNormalRas, glm::vec3(0, 0, 1));             // unit
  EXPECT_EQ(toJson(*s)["seeds"][0]["cutNormalRas"], json({0, 0, 1}));  // written back as given until resolved
  // A volume stored L-P-I (every axis flipped): RAS S is -k in the volume frame.
  VolumeGeometry g;
  g.dims = {4, 4, 4};
  g.direction = glm::dmat3(-1.0);
  ASSERT_TRUE(resolveRasPositions(*s, g, "s.json").ok());
  EXPECT_FALSE(s->seeds[0].cutNormalRas);
  EXPECT_EQ(s->seeds[0].cutNormalMm, glm::vec3(0, 0, -1));
  EXPECT_EQ(toJson(*s)["seeds"][0]["cutNormalMm"], json({0, 0, -1}));
  // A plane facing the viewer writes no normal: older files stay byte-identical.
  EXPECT_FALSE(toJson(*sessionFromJson(validJson(), "s.json"))["seeds"][0].contains("cutNormalMm"));
}

TEST(Session, ErrorMessageHasFileFieldReason) {
  json j = validJson();
  j["sampling"]["stepVoxels"] = 0;
  Result<Session> s = sessionFromJson(j, "s.json");
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error(), (Error{"s.json", "/sampling/stepVoxels", "must be > 0, got 0"}));
  EXPECT_EQ(s.error().message(), "s.json: /sampling/stepVoxels: must be > 0, got 0");
}

TEST(Session, OverrideParsesJsonAndFallsBackToString) {
  json j = validJson();
  ASSERT_TRUE(applyOverride(j, "/camera/width=64").ok());
  EXPECT_TRUE(j["camera"]["width"].is_number_integer());
  EXPECT_EQ(j["camera"]["width"], 64);
  ASSERT_TRUE(applyOverride(j, "/camera/projection=perspective").ok());
  EXPECT_EQ(j["camera"]["projection"], "perspective");
  ASSERT_TRUE(applyOverride(j, "/dataset/source=a=b.nii").ok());  // first '=' splits
  EXPECT_EQ(j["dataset"]["source"], "a=b.nii");
  ASSERT_TRUE(applyOverride(j, "/shading/background=[0.5,0.25,0]").ok());
  EXPECT_EQ(j["shading"]["background"], json::array({0.5, 0.25, 0}));
  ASSERT_TRUE(applyOverride(j, "/dataset/source=\"true\"").ok());  // quoted: a string
  EXPECT_EQ(j["dataset"]["source"], "true");
  Result<Session> s = sessionFromJson(j, "");
  ASSERT_TRUE(s.ok()) << s.error().message();
  EXPECT_EQ(s->camera.width, 64);
  EXPECT_EQ(s->camera.projection, Projection::Perspective);
  EXPECT_EQ(s->shading.background, glm::vec3(0.5f, 0.25f, 0.0f));
}

TEST(Session, OverrideCreatesMissingKeys) {
  json j = {{"transferFunctions", {{"opaque", json::object()}}}};
  ASSERT_TRUE(applyOverride(j, "/seeds/0/mn=0.3").ok());
  ASSERT_TRUE(applyOverride(j, "/seeds/0/cut=keepFront").ok());
  ASSERT_TRUE(applyOverride(j, "/sampling/transparent/enabled=true").ok());
  ASSERT_TRUE(applyOverride(j, "/transferFunctions/new/opacity=[{\"value\":1,\"opacity\":0.5}]").ok());
  ASSERT_TRUE(applyOverride(j, "/activeTransferFunction=new").ok());
  Result<Session> s = sessionFromJson(j, "");
  ASSERT_TRUE(s.ok()) << s.error().message();
  ASSERT_EQ(s->seeds.size(), 1u);
  EXPECT_FLOAT_EQ(s->seeds[0].mn, 0.3f);
  EXPECT_EQ(s->seeds[0].cut, CutSide::KeepFront);
  EXPECT_TRUE(s->sampling.transparent.enabled);
  EXPECT_EQ(s->activeTf().opacity, (std::vector<OpacityPoint>{{1, 0.5f}}));
}

TEST(Session, BadOverridePointerIsAnError) {
  json j = validJson();
  const json before = j;
  for (const std::string& bad :
       {std::string("camera/width=3"), std::string("/camera/width/x=1"), std::string("/camera/~2=1")}) {
    Status st = applyOverride(j, bad);
    ASSERT_FALSE(st.ok()) << bad;
    EXPECT_EQ(st.error().field, bad.substr(0, bad.find('='))) << st.error().message();
  }
  Status noEq = applyOverride(j, "/camera/width");
  ASSERT_FALSE(noEq.ok());
  EXPECT_NE(noEq.error().reason.find("/json/pointer=VALUE"), std::string::npos);
  EXPECT_EQ(j, before);
}

TEST(Session, SyntaxErrorReportsLineAndColumn) {
  const fs::path dir = tempDir("syntax");
  const fs::path file = dir / "broken.json";
  std::ofstream(file) << "{\n  \"camera\": {\n    \"width\": 64,,\n  }\n}\n";
  Result<Session> s = loadSession(file);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().file, file.string());
  EXPECT_EQ(s.error().field, "");
  EXPECT_EQ(s.error().reason.rfind("line 3, column 17: ", 0), 0u) << s.error().reason;

  Result<Session> missing = loadSession(dir / "nope.json");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().reason.find("cannot open"), std::string::npos);
}

TEST(Session, AssetSessionsParse) {
  const fs::path dir = fs::path(SEEDLINGS_SOURCE_DIR) / "assets" / "sessions";
  for (const char* name : {"phantom.json", "ch2.json", "brainsmall.json"}) {
    SCOPED_TRACE(name);
    std::ifstream in(dir / name);
    ASSERT_TRUE(in.good());
    const json j = json::parse(in);
    Result<Session> s = loadSession(dir / name);
    ASSERT_TRUE(s.ok()) << s.error().message();
    EXPECT_EQ(toJson(*s), j) << "asset files spell out every field";
    EXPECT_EQ(s->camera.width, 512);
    EXPECT_EQ(s->camera.height, 512);
    // Each asset's step is the accuracy study's Pareto choice for it (docs/accuracy.md): never
    // coarser than a voxel on these scenes.
    EXPECT_GT(s->sampling.stepVoxels, 0.0f);
    EXPECT_LE(s->sampling.stepVoxels, 1.0f);
    EXPECT_TRUE(s->sampling.transparent.enabled);
    EXPECT_EQ(s->activeTransferFunction, "opaque");
    ASSERT_EQ(s->transferFunctions.count("opaque"), 1u);
    ASSERT_EQ(s->transferFunctions.count("translucent"), 1u);
    EXPECT_GE(s->transferFunctions.at("opaque").opacity.size(), 2u);
    EXPECT_GE(s->transferFunctions.at("translucent").opacity.size(), 2u);
    ASSERT_EQ(s->shading.lights.size(), 2u);
    EXPECT_EQ(s->shading.lights[0].directionView, glm::vec3(0, 0, 1)) << "first light is a headlight";
  }
}

TEST(Session, DefaultSessionForScalesToTheVolume) {
  VolumeGeometry g;
  g.dims = {4, 4, 4};
  std::vector<float> values(64);
  for (size_t i = 0; i < values.size(); ++i) values[i] = 100.0f + 300.0f * float(i) / 63.0f;
  const Volume v = Volume::fromFloats(g, values, "ramp");
  const Session s = defaultSessionFor(v, "ramp.nii");
  EXPECT_EQ(s.dataset.source, "ramp.nii");
  EXPECT_EQ(s.camera.width, 512);
  EXPECT_EQ(s.camera.height, 512);
  EXPECT_EQ(s.camera.projection, Projection::Orthographic);
  EXPECT_EQ(s.sampling.stepVoxels, 1.0f);  // the Pareto choice on ch2 (docs/accuracy.md)
  EXPECT_EQ(s.sampling.earlyTermination, 0.999f);
  EXPECT_EQ(defaultSessionFor(v, "slab").sampling.stepVoxels, 2.0f);
  EXPECT_EQ(defaultSessionFor(v, "sphere").sampling.stepVoxels, 1.0f);
  EXPECT_EQ(defaultSessionFor(v, "phantom").sampling.stepVoxels, 0.25f);
  EXPECT_TRUE(s.sampling.transparent.enabled);
  EXPECT_FLOAT_EQ(s.sampling.transparent.lo, 100.0f);
  EXPECT_FLOAT_EQ(s.sampling.transparent.hi, 145.0f);
  ASSERT_EQ(s.shading.lights.size(), 1u);
  EXPECT_EQ(s.shading.lights[0].directionView, glm::vec3(0, 0, 1));
  TransferFunction brain;
  ASSERT_TRUE(presetTransferFunction("mri-brain", 100, 400, brain));
  EXPECT_EQ(s.transferFunctions.at("opaque"), brain);
  TransferFunction translucent;
  ASSERT_TRUE(presetTransferFunction("mri-brain-translucent", 100, 400, translucent));
  EXPECT_EQ(s.transferFunctions.at("translucent"), translucent);
  EXPECT_EQ(s.activeTransferFunction, "opaque");
  // The default session is itself a valid session.
  Result<Session> back = sessionFromJson(toJson(s));
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_TRUE(*back == s);
}

TEST(Session, OpenVolumeAppliesOverridesAndReloads) {
  Result<LoadedSession> ls = openSessionOrVolume("slab", {"/camera/width=32", "/camera/height=24"});
  ASSERT_TRUE(ls.ok()) << ls.error().message();
  EXPECT_EQ(ls->session.camera.width, 32);
  EXPECT_EQ(ls->session.camera.height, 24);
  EXPECT_EQ(ls->volume->dims(), glm::ivec3(64));
  EXPECT_TRUE(ls->sessionFile.empty());
  // Changing the data set through --set loads the other one.
  Result<LoadedSession> sphere = openSessionOrVolume("slab", {"/dataset/source=sphere"});
  ASSERT_TRUE(sphere.ok()) << sphere.error().message();
  EXPECT_EQ(sphere->session.dataset.source, "sphere");
  EXPECT_LT(sphere->volume->minValue(), -15.0);  // the sphere's centre is ~20 mm inside
  Result<LoadedSession> bad = openSessionOrVolume("slab", {"/camera/zoom=0"});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().file, "slab");
  EXPECT_EQ(bad.error().field, "/camera/zoom");
}

TEST(Session, OpenJsonFillsMissingTransferFunctionsFromPresets) {
  const fs::path dir = tempDir("open");
  const fs::path file = dir / "minimal.json";
  std::ofstream(file) << R"({"dataset": {"source": "sphere"}, "camera": {"width": 16}})";
  Result<LoadedSession> ls = openSessionOrVolume(file.string(), {"/camera/height=8"});
  ASSERT_TRUE(ls.ok()) << ls.error().message();
  EXPECT_EQ(ls->sessionFile, file);
  EXPECT_EQ(ls->session.camera.width, 16);
  EXPECT_EQ(ls->session.camera.height, 8);
  EXPECT_EQ(ls->session.transferFunctions.count("opaque"), 1u);
  EXPECT_EQ(ls->session.transferFunctions.count("translucent"), 1u);
  Result<LoadedSession> missing = openSessionOrVolume((dir / "nope.json").string());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, (dir / "nope.json").string());
}

// Every seedling field away from its default, as a session file would hold it.
Seedling everyFieldSeedling() {
  Seedling sl;
  GrowthSettings& g = sl.growth;
  g.seedVoxel = {3, 4, 5};
  g.weights = PriorityWeights{0.25f, 0.5f, 0.125f, 0.7f};
  g.material.source = MaterialSource::OpacityMap;
  g.material.lo = 100.5f;
  g.material.hi = 900.25f;
  g.material.softness = 0.1f;
  g.material.opacityMap.opacity = {{0, 0}, {500, 0.3f}};
  g.positionFalloffMm = 33.3f;
  g.eligibility = 0.17f;
  g.useValueRange = true;
  g.rangeLo = 10;
  g.rangeHi = 2000.5f;
  g.maxVoxels = 123456;
  g.priorityFloor = 0.05f;
  sl.matte = SeedlingMatte{0.2f, 0.9f, 6.5f, glm::vec3(0.1f, 0.2f, 0.3f), 0.4f, false};
  return sl;
}

TEST(Session, SeedlingsRoundTripExactly) {
  Session s;
  s.transferFunctions["opaque"].opacity = {{0, 0}, {1, 1}};
  s.seedlings = {everyFieldSeedling(), Seedling{}};
  s.seedlingMaxDistanceMm = 7.5f;
  const json j = toJson(s);
  Result<Session> back = sessionFromJson(json::parse(j.dump(2)), "s.json");
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_TRUE(*back == s);
  EXPECT_EQ(back->seedlings[0], s.seedlings[0]);
  EXPECT_EQ(back->seedlingMaxDistanceMm, 7.5f);
  EXPECT_EQ(toJson(*back), j);
  // The fixture differs from the defaults in every section.
  const Seedling d;
  const Seedling& e = s.seedlings[0];
  EXPECT_NE(e.growth.seedVoxel, d.growth.seedVoxel);
  EXPECT_NE(e.growth.weights, d.growth.weights);
  EXPECT_NE(e.growth.material, d.growth.material);
  EXPECT_NE(e.matte, d.matte);
  EXPECT_EQ(j["seedlings"][0]["growth"]["material"]["source"], "opacityMap");
  EXPECT_EQ(j["seedlings"][0]["growth"]["eligibility"].dump(), "0.17");
  EXPECT_EQ(j["seedlingCache"]["maxDistanceMm"], 7.5);
  // One seedling alone round-trips too.
  Result<Seedling> one = seedlingFromJson(toJson(e));
  ASSERT_TRUE(one.ok()) << one.error().message();
  EXPECT_EQ(*one, e);
}

TEST(Session, SessionsWithoutSeedlingsOmitThem) {
  Session s;
  s.transferFunctions["opaque"].opacity = {{0, 0}, {1, 1}};
  const json j = toJson(s);
  EXPECT_FALSE(j.contains("seedlings"));
  EXPECT_FALSE(j.contains("seedlingCache"));
  Result<Session> back = sessionFromJson(j);
  ASSERT_TRUE(back.ok());
  EXPECT_TRUE(back->seedlings.empty());
  EXPECT_EQ(back->seedlingMaxDistanceMm, Session{}.seedlingMaxDistanceMm);
}

TEST(Session, BadSeedlingFieldsNameTheirJsonPointer) {
  Session s;
  s.transferFunctions["opaque"].opacity = {{0, 0}, {1, 1}};
  s.seedlings = {Seedling{}, Seedling{}};
  const json good = toJson(s);
  struct Case {
    const char* pointer;
    json value;
    const char* field;
  };
  const std::vector<Case> cases = {
      {"/seedlings/1/growth/eligibility", 1.5, "/seedlings/1/growth/eligibility"},
      {"/seedlings/0/growth/weights/gradient", -1, "/seedlings/0/growth/weights/gradient"},
      {"/seedlings/0/growth/weights", json{{"classification", 0}}, "/seedlings/0/growth/weights"},
      {"/seedlings/0/growth/seedVoxel", json::array({1, 2}), "/seedlings/0/growth/seedVoxel"},
      {"/seedlings/0/growth/seedVoxel/1", -3, "/seedlings/0/growth/seedVoxel/1"},
      {"/seedlings/0/growth/material/source", "blob", "/seedlings/0/growth/material/source"},
      {"/seedlings/0/growth/material/hi", -5, "/seedlings/0/growth/material/hi"},
      {"/seedlings/0/growth/material/source", "opacityMap", "/seedlings/0/growth/material/opacityMap"},
      {"/seedlings/0/growth/valueRange/hi", -1, "/seedlings/0/growth/valueRange/hi"},
      {"/seedlings/0/growth/maxVoxels", -1, "/seedlings/0/growth/maxVoxels"},
      {"/seedlings/0/growth/positionFalloffMm", 0, "/seedlings/0/growth/positionFalloffMm"},
      {"/seedlings/0/growth/colour", 1, "/seedlings/0/growth/colour"},
      {"/seedlings/1/matte/tint/2", 2, "/seedlings/1/matte/tint/2"},
      {"/seedlings/1/matte/mn", "a", "/seedlings/1/matte/mn"},
      {"/seedlings/1", 3, "/seedlings/1"},
      {"/seedlings", json::object(), "/seedlings"},
      {"/seedlingCache/maxDistanceMm", 0, "/seedlingCache/maxDistanceMm"},
      {"/seedlingCache/radius", 1, "/seedlingCache/radius"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.pointer);
    json j = good;
    j[json::json_pointer(c.pointer)] = c.value;
    Result<Session> r = sessionFromJson(j, "s.json");
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().file, "s.json");
    EXPECT_EQ(r.error().field, c.field) << r.error().message();
  }
}

TEST(Session, PhantomAssetHasARootSeedling) {
  const fs::path file = fs::path(SEEDLINGS_SOURCE_DIR) / "assets" / "sessions" / "phantom.json";
  Result<Session> s = loadSession(file);
  ASSERT_TRUE(s.ok()) << s.error().message();
  ASSERT_EQ(s->seedlings.size(), 1u);
  const VesselPhantom p = makeVesselPhantom(s->dataset.phantom);
  EXPECT_EQ(glm::vec3(s->seedlings[0].growth.seedVoxel), p.rootVoxel);
  EXPECT_GT(s->seedlings[0].growth.weights.vesselness, 0.0f);
}

// Sessions of schema version 1 (before render modes and timelines: the shipped sessions as they
// were) still load, as composite with ungrown seedlings; a newer version is refused by name.
TEST(Session, SchemaVersionOneStillLoadsAndNewerIsRefused) {
  const fs::path v1 = fs::path(SEEDLINGS_SOURCE_DIR) / "tests" / "data" / "session_v1_phantom.json";
  Result<Session> s = loadSession(v1);
  ASSERT_TRUE(s.ok()) << s.error().message();
  EXPECT_EQ(s->renderMode, RenderMode::Composite);
  ASSERT_EQ(s->seedlings.size(), 1u);
  EXPECT_EQ(s->seedlings[0].shownVoxels, 0);
  Result<Session> shipped = loadSession(fs::path(SEEDLINGS_SOURCE_DIR) / "assets" / "sessions" / "phantom.json");
  ASSERT_TRUE(shipped.ok());
  EXPECT_EQ(*s, *shipped) << "version 2 only adds fields with the old meaning as defaults";
  json j = toJson(*s);
  EXPECT_EQ(j["schemaVersion"], kSessionSchemaVersion);
  j["schemaVersion"] = kSessionSchemaVersion + 1;
  Result<Session> newer = sessionFromJson(j, "new.json");
  ASSERT_FALSE(newer.ok());
  EXPECT_EQ(newer.error().field, "/schemaVersion");
  j["schemaVersion"] = kSessionSchemaVersion;
  j["renderMode"] = "sideways";
  Result<Session> bad = sessionFromJson(j, "x.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "/renderMode");
}

// A seedling's timeline (shown voxels and the settings it grew with before its current ones)
// round-trips; a history past the shown step is refused.
TEST(Session, SeedlingTimelineRoundTrips) {
  Session s;
  s.transferFunctions["opaque"] = TransferFunction{};
  Seedling sl;
  sl.shownVoxels = 1234;
  GrowthSegment seg;
  seg.untilVoxels = 1000;
  seg.growth.eligibility = 0.7f;
  sl.history.push_back(seg);
  s.seedlings.push_back(sl);
  s.renderMode = RenderMode::SideBySide;
  Result<Session> back = sessionFromJson(toJson(s), "t.json");
  ASSERT_TRUE(back.ok()) << back.error().message();
  EXPECT_EQ(*back, s);
  json j = toJson(s);
  j["seedlings"][0]["timeline"]["history"][0]["untilVoxels"] = 2000;
  Result<Session> bad = sessionFromJson(j, "t.json");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().field, "/seedlings/0/timeline/history");
}

}  // namespace
}  // namespace seed
