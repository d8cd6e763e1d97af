// SPDX-License-Identifier: MIT
// The matte radius is honoured (issue 12): a radius beyond the session's distance range widens
// the cache's range, re-encoding only the distance channels, and renders as a cache built with
// that range from the start; r = 30 mm no longer renders as r = 12 mm.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"

namespace seed {
namespace {

LoadedSession smallPhantom(float radiusMm, float rangeMm) {
  const std::vector<std::string> sets = {"/dataset/phantom/size=48", "/camera/width=40", "/camera/height=32"};
  Result<LoadedSession> ls = openSessionOrVolume("phantom", sets);
  SEED_CHECK(ls.ok());
  Seedling& s = ls->session.seedlings[0];
  s.growth.seedVoxel = glm::ivec3(glm::round(makeVesselPhantom(ls->session.dataset.phantom).rootVoxel));
  s.growth.weights = PriorityWeights{1, 0, 0, 0};
  s.matte.radiusMm = radiusMm;
  s.matte.mn = 0.0f;  // far from the seedling nothing shows: the radius decides what does
  ls->session.seedlingMaxDistanceMm = rangeMm;
  return *ls;
}

std::unique_ptr<Scene> grown(LoadedSession ls, int64_t voxels) {
  Result<std::unique_ptr<Scene>> s = Scene::create(std::move(ls));
  SEED_CHECK(s.ok());
  SEED_CHECK((*s)->update().ok());
  SEED_CHECK((*s)->grow(0, voxels).ok());
  SEED_CHECK((*s)->update().ok());
  return std::move(*s);
}

TEST(SceneDistanceRange, FollowsTheLargestRadius) {
  Session s;
  s.seedlingMaxDistanceMm = 12;
  EXPECT_EQ(distanceRangeMm(s), 12.0f);
  s.seedlings.resize(2);
  s.seedlings[0].matte.radiusMm = 4;
  s.seedlings[1].matte.radiusMm = 30;
  EXPECT_EQ(distanceRangeMm(s), 30.0f);
}

TEST(SceneDistanceRange, RadiusBeyondTheRangeIsHonoured) {
  // r = 30 mm with the range at 12 mm renders as a scene built with a 30 mm range.
  std::unique_ptr<Scene> wide = grown(smallPhantom(30, 12), 400);
  ASSERT_NE(wide->cache(), nullptr);
  EXPECT_EQ(wide->cache()->channels().maxDistanceMm, 30.0f);
  std::unique_ptr<Scene> direct = grown(smallPhantom(30, 30), 400);
  EXPECT_EQ(compareImages(wide->image(), direct->image()).maxAbs, 0.0);
  // ... and not as r = 12 mm (the old silent clamp).
  std::unique_ptr<Scene> clamped = grown(smallPhantom(12, 12), 400);
  EXPECT_GT(compareImages(wide->image(), clamped->image()).maxAbs, 0.05);

  // Editing r from 12 to 30 mm re-encodes the distance channels only (no re-cast) and gives the
  // same image; the distances equal the direct scene's byte for byte.
  Session next = clamped->session();
  next.seedlings[0].matte.radiusMm = 30;
  const double castBefore = clamped->timings().castMs;
  EXPECT_EQ(clamped->edit(next), SceneWork::Redistance);
  Result<SceneWork> done = clamped->update();
  ASSERT_TRUE(done.ok());
  EXPECT_EQ(*done, SceneWork::Redistance);
  EXPECT_EQ(clamped->timings().castMs, castBefore);
  EXPECT_EQ(clamped->cache()->channels().maxDistanceMm, 30.0f);
  EXPECT_EQ(clamped->cache()->distanceChannel(0), direct->cache()->distanceChannel(0));
  EXPECT_EQ(compareImages(clamped->image(), direct->image()).maxAbs, 0.0);
  // Back below the session's range: the range returns to it.
  next.seedlings[0].matte.radiusMm = 5;
  EXPECT_EQ(clamped->edit(next), SceneWork::Redistance);
  ASSERT_TRUE(clamped->update().ok());
  EXPECT_EQ(clamped->cache()->channels().maxDistanceMm, 12.0f);
  // A radius inside the range is only a re-composite.
  next.seedlings[0].matte.radiusMm = 8;
  EXPECT_EQ(clamped->edit(next), SceneWork::Recomposite);
}

}  // namespace
}  // namespace seed
