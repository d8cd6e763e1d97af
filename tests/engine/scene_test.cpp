// SPDX-License-Identifier: MIT
#include "engine/scene/scene.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"
#include "engine/scene/dataset.h"

namespace seed {
namespace {

// The shipped phantom session on a 48^3 phantom at 40x32, its seedling seeded at that phantom's root.
LoadedSession smallPhantom() {
  const std::vector<std::string> sets = {"/dataset/phantom/size=48", "/camera/width=40", "/camera/height=32"};
  Result<LoadedSession> ls = openSessionOrVolume("phantom", sets);
  SEED_CHECK(ls.ok());
  VesselPhantomParams p = ls->session.dataset.phantom;
  ls->session.seedlings[0].growth.seedVoxel = glm::ivec3(glm::round(makeVesselPhantom(p).rootVoxel));
  ls->session.seedlings[0].growth.weights = PriorityWeights{1, 0, 0, 0};  // no vesselness: fast
  return *ls;
}

std::unique_ptr<Scene> scene(LoadedSession ls, SceneOptions o = {}) {
  Result<std::unique_ptr<Scene>> s = Scene::create(std::move(ls), o);
  SEED_CHECK(s.ok());
  Result<SceneWork> w = (*s)->update();
  SEED_CHECK(w.ok());
  return std::move(*s);
}

// The saved session of a scene, opened afresh.
std::unique_ptr<Scene> reopened(const Scene& live) {
  LoadedSession ls = live.loaded();
  ls.session = live.session();
  return scene(ls, SceneOptions{.growable = false});
}

void expectSameImage(const Image& a, const Image& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  EXPECT_EQ(compareImages(a, b).maxAbs, 0.0) << "bit-identical images expected";
}

// Incremental (grow, scrub back, change settings, grow on) equals the saved session rebuilt from
// scratch, bit for bit, at each step.
TEST(Scene, SavedSessionReopensToTheSameImage) {
  std::unique_ptr<Scene> live = scene(smallPhantom());
  const Image before = live->image();
  ASSERT_TRUE(live->grow(0, 300).ok());
  ASSERT_TRUE(live->update().ok());
  EXPECT_EQ(live->session().seedlings[0].shownVoxels, 300);
  EXPECT_GT(compareImages(before, live->image()).maxAbs, 0.0) << "growing shows";
  expectSameImage(live->image(), reopened(*live)->image());

  ASSERT_TRUE(live->show(0, 120).ok());
  ASSERT_TRUE(live->update().ok());
  expectSameImage(live->image(), reopened(*live)->image());

  Session next = live->session();
  next.seedlings[0].growth.eligibility = 0.05f;
  next.seedlings[0].growth.weights = PriorityWeights{0.5f, 0, 0.5f, 0};
  EXPECT_EQ(live->edit(next), SceneWork::None) << "settings act on the next growth only";
  ASSERT_TRUE(live->grow(0, 500).ok());
  ASSERT_TRUE(live->update().ok());
  ASSERT_EQ(live->session().seedlings[0].history.size(), 1u);
  EXPECT_EQ(live->session().seedlings[0].history[0].untilVoxels, 120);
  const std::unique_ptr<Scene> back = reopened(*live);
  expectSameImage(live->image(), back->image());
  ASSERT_NE(back->growth(0), nullptr);
  EXPECT_EQ(back->growth(0)->timeline(),
            std::vector<GrownVoxel>(live->growth(0)->timeline().begin(), live->growth(0)->timeline().begin() + 500));
}

TEST(Scene, EditsSayTheLeastWorkTheyNeed) {
  std::unique_ptr<Scene> s = scene(smallPhantom());
  Session next = s->session();
  EXPECT_EQ(s->classify(next), SceneWork::None);
  next.transferFunctions.at(next.activeTransferFunction).opacity.back().opacity = 0.5f;
  EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
  next = s->session();
  next.renderMode = RenderMode::Mip;
  EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
  next = s->session();
  next.seedlings[0].matte.radiusMm = 2.0f;
  EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
  next = s->session();
  next.camera.azimuthDeg += 10.0f;
  EXPECT_EQ(s->classify(next), SceneWork::Rebuild);
  next = s->session();
  next.sampling.stepVoxels *= 2.0f;
  EXPECT_EQ(s->classify(next), SceneWork::Rebuild);
  next = s->session();
  next.seedlingMaxDistanceMm = 30.0f;
  EXPECT_EQ(s->classify(next), SceneWork::Redistance);
  next = s->session();
  next.seedlings[0].shownVoxels = 50;
  EXPECT_EQ(s->classify(next), SceneWork::DirtyRays);
  // A rebuild waits when it is not allowed, and the image stays.
  next = s->session();
  next.camera.azimuthDeg += 10.0f;
  const Image old = s->image();
  s->edit(next);
  Result<SceneWork> held = s->update(nullptr, false);
  ASSERT_TRUE(held.ok());
  EXPECT_EQ(*held, SceneWork::Rebuild);
  expectSameImage(s->image(), old);
  Result<SceneWork> done = s->update();
  ASSERT_TRUE(done.ok());
  EXPECT_EQ(*done, SceneWork::Rebuild);
  EXPECT_GT(compareImages(s->image(), old).maxAbs, 0.0);
}

// A seed moved, resized or brightened inside its spheres re-composites only the rays that meet
// them, and the image equals a scene built afresh for the edited session, bit for bit. A change
// that reaches everywhere (its mn, a cut-away, a toggle, a new seed) re-composites every ray.
TEST(Scene, SeedEditsRecompositeOnlyTheRaysTheirSpheresMeet) {
  for (Projection projection : {Projection::Orthographic, Projection::Perspective})
    for (RenderMode mode : {RenderMode::Composite, RenderMode::SideBySide}) {
      SCOPED_TRACE(std::string(projection == Projection::Perspective ? "perspective " : "orthographic ") +
                   renderModeName(mode));
      LoadedSession ls = smallPhantom();
      ls.session.camera.projection = projection;
      ls.session.renderMode = mode;
      Seed a, b;
      a.positionVoxel = {20, 21, 8};
      a.radiusMm = 6;
      a.mn = 0.2f;
      b.positionVoxel = {30, 28, 30};
      b.radiusMm = 5;
      b.mn = 0.2f;
      ls.session.seeds = {a, b};
      std::unique_ptr<Scene> s = scene(ls);
      const int64_t all = int64_t(ls.session.camera.width) * ls.session.camera.height;
      uint32_t rng = 7;
      auto uniform = [&](float lo, float hi) {
        rng = rng * 1664525u + 1013904223u;
        return lo + (hi - lo) * float(rng >> 8) / float(1 << 24);
      };
      for (int step = 0; step < 12; ++step) {
        SCOPED_TRACE("edit " + std::to_string(step));
        Session next = s->session();
        Seed& seed = next.seeds[size_t(step % 2)];
        seed.positionVoxel += glm::vec3(uniform(-3, 3), uniform(-3, 3), uniform(-3, 3));
        if (step % 3 == 1) seed.radiusMm = uniform(2, 8);
        if (step % 3 == 2) seed.mx = uniform(0.5f, 1.0f);
        ASSERT_EQ(s->edit(next), SceneWork::DirtyRays);
        Result<SceneWork> done = s->update();
        ASSERT_TRUE(done.ok());
        EXPECT_EQ(*done, SceneWork::DirtyRays);
        EXPECT_GT(s->timings().raysTouched, 0);
        EXPECT_LT(s->timings().raysTouched, all);
        expectSameImage(s->image(), reopened(*s)->image());
      }
      Session next = s->session();
      next.seeds[0].mn = 0.5f;
      EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
      next = s->session();
      next.seeds[1].cut = CutSide::KeepBehind;
      EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
      next = s->session();
      next.seeds[1].enabled = false;
      EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
      next = s->session();
      next.seeds.push_back(a);
      EXPECT_EQ(s->classify(next), SceneWork::Recomposite);
      s->edit(next);
      ASSERT_TRUE(s->update().ok());
      expectSameImage(s->image(), reopened(*s)->image());
    }
}

// An ungrown seedling shows nothing (it does not dim the volume to its mn), and side-by-side is
// the composite with the MIP to its right.
TEST(Scene, UngrownSeedlingsAndSideBySide) {
  LoadedSession with = smallPhantom(), without = smallPhantom();
  without.session.seedlings.clear();
  expectSameImage(scene(with)->image(), scene(without)->image());

  LoadedSession mip = smallPhantom(), both = smallPhantom();
  mip.session.renderMode = RenderMode::Mip;
  both.session.renderMode = RenderMode::SideBySide;
  const Image composite = scene(smallPhantom())->image(), mipImage = scene(mip)->image();
  const Image side = scene(both)->image();
  expectSameImage(side, hconcat(composite, mipImage));
  EXPECT_GT(compareImages(composite, mipImage).maxAbs, 0.0);
}

// Growing keeps both halves of a side-by-side image current through dirty rays only.
TEST(Scene, SideBySideFollowsGrowth) {
  LoadedSession both = smallPhantom();
  both.session.renderMode = RenderMode::SideBySide;
  std::unique_ptr<Scene> live = scene(both);
  ASSERT_TRUE(live->grow(0, 200).ok());
  ASSERT_TRUE(live->update().ok());
  ASSERT_TRUE(live->grow(0, 400).ok());
  Result<SceneWork> w = live->update();
  ASSERT_TRUE(w.ok());
  EXPECT_EQ(*w, SceneWork::DirtyRays);
  expectSameImage(live->image(), reopened(*live)->image());
}

TEST(Scene, MemoryRowsAddUpToWhatEachStageHolds) {
  std::unique_ptr<Scene> live = scene(smallPhantom());
  auto bytesOf = [](const std::vector<NamedBytes>& rows, const std::string& name) -> int64_t {
    for (const NamedBytes& r : rows)
      if (r.name == name) return int64_t(r.bytes);
    return -1;  // no such row
  };
  std::vector<NamedBytes> rows = live->memory();
  EXPECT_EQ(bytesOf(rows, "volume"), int64_t(live->loaded().volume->bytes().size()));
  EXPECT_EQ(bytesOf(rows, "sampler"), int64_t(live->sampler().bytes()));
  EXPECT_EQ(bytesOf(rows, "vesselness"), -1) << "not computed for a classification-only seedling";
  EXPECT_EQ(bytesOf(rows, "growth, seedling 0"), -1) << "nothing grown yet";
  // The cache's parts are its encoded bytes, split: value 1 B, normal 2 B, one distance byte per
  // seedling, per kept sample.
  const CacheStats st = live->cache()->stats();
  uint64_t cache = 0;
  for (const NamedBytes& r : rows)
    if (r.name.rfind("cache ", 0) == 0) cache += r.bytes;
  EXPECT_EQ(cache, st.encodedBytes);
  EXPECT_EQ(bytesOf(rows, "cache normal"), 2 * st.samplesKept);
  EXPECT_EQ(bytesOf(rows, "cache distance, seedling 0"), st.samplesKept);
  EXPECT_EQ(bytesOf(rows, "images"), int64_t(live->image().pixels.size() * sizeof(glm::vec4)));
  ASSERT_TRUE(live->grow(0, 600).ok());
  rows = live->memory();
  EXPECT_GE(bytesOf(rows, "growth, seedling 0"), int64_t(600 * sizeof(GrownVoxel) + live->growth(0)->size()))
      << "at least the timeline";
  EXPECT_GE(bytesOf(rows, "checkpoints, seedling 0"), 0);
}

// The slice views' overlay: exactly the shown voxels, as the timeline orders them, after a scrub back too.
TEST(Scene, ShownVoxelIndicesAreTheShownPartOfTheTimeline) {
  std::unique_ptr<Scene> live = scene(smallPhantom());
  EXPECT_TRUE(live->shownVoxelIndices(0).empty());
  ASSERT_TRUE(live->grow(0, 150).ok());
  const auto first = [&](int64_t n) {
    std::vector<uint32_t> out;
    for (int64_t s = 0; s < n; ++s) out.push_back(live->growth(0)->voxelAt(s).index);
    return out;
  };
  EXPECT_EQ(live->shownVoxelIndices(0), first(150));
  ASSERT_TRUE(live->show(0, 40).ok());
  EXPECT_EQ(live->shownVoxelIndices(0), first(40));
  EXPECT_EQ(live->growth(0)->size(), 150) << "a scrub back keeps the timeline";
  EXPECT_TRUE(live->shownVoxelIndices(5).empty()) << "no such seedling";
}

// Distance updates reach only as far as the matte reads (r + core + a code step): the image is
// bit-identical to channels updated over the whole range, at a fraction of the samples; a matte
// reaching farther re-encodes the channel first, and then matches again.
TEST(Scene, DistanceReachFollowsTheMatteAndLeavesTheImageAsItWas) {
  LoadedSession tight = smallPhantom();
  tight.session.seedlings[0].matte.radiusMm = 2.0f;
  tight.session.seedlings[0].matte.tintStrength = 0.6f;
  LoadedSession full = tight;
  full.session.seedlings[0].matte.radiusMm = 12.0f;  // the whole default range
  std::unique_ptr<Scene> a = scene(tight), b = scene(full);
  ASSERT_LT(a->cache()->distanceReach(0), 0.25f * b->cache()->distanceReach(0));
  Result<GrowReport> ga = a->grow(0, 500), gb = b->grow(0, 500);
  ASSERT_TRUE(ga.ok() && gb.ok());
  EXPECT_LT(ga->samplesVisited * 3, gb->samplesVisited * 2) << "the tight reach visits fewer samples (268 vs 520 seen)";
  ASSERT_TRUE(a->update().ok());
  Session narrowed = b->session();
  narrowed.seedlings[0].matte.radiusMm = 2.0f;
  EXPECT_EQ(b->edit(narrowed), SceneWork::Recomposite) << "a smaller r needs no re-encoding";
  ASSERT_TRUE(b->update().ok());
  expectSameImage(a->image(), b->image());
  // r 2 -> 6 mm in the tight scene: re-encoded at the full reach, then the same image again.
  Session wider = a->session();
  wider.seedlings[0].matte.radiusMm = 6.0f;
  EXPECT_EQ(a->edit(wider), SceneWork::Redistance);
  ASSERT_TRUE(a->update().ok());
  EXPECT_EQ(a->cache()->distanceReach(0), a->cache()->channels().maxDistanceMm);
  Session bWider = b->session();
  bWider.seedlings[0].matte.radiusMm = 6.0f;
  EXPECT_EQ(b->edit(bWider), SceneWork::Recomposite);
  ASSERT_TRUE(b->update().ok());
  expectSameImage(a->image(), b->image());
  // Growing on after the re-encoding: still the same.
  ASSERT_TRUE(a->grow(0, 900).ok() && b->grow(0, 900).ok());
  ASSERT_TRUE(a->update().ok() && b->update().ok());
  expectSameImage(a->image(), b->image());
}

TEST(Scene, ShowOnlyScenesRefuseToGrow) {
  std::unique_ptr<Scene> s = scene(smallPhantom(), SceneOptions{.growable = false});
  EXPECT_EQ(s->cache()->channels().seedlings, 0) << "no channel for an ungrown seedling";
  EXPECT_FALSE(s->grow(0, 10).ok());
}

}  // namespace
}  // namespace seed
