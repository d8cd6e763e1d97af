// SPDX-License-Identifier: MIT
#include "engine/scene/seedling_mask.h"

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/io/world_frame.h"
#include "engine/scene/dataset.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

// The shipped phantom session on a 40^3 phantom with a second seedling, both grown a little.
std::unique_ptr<Scene> grownScene() {
  const std::vector<std::string> sets = {"/dataset/phantom/size=40", "/camera/width=32", "/camera/height=32"};
  Result<LoadedSession> ls = openSessionOrVolume("phantom", sets);
  SEED_CHECK(ls.ok());
  const glm::ivec3 root = glm::ivec3(glm::round(makeVesselPhantom(ls->session.dataset.phantom).rootVoxel));
  Seedling& first = ls->session.seedlings[0];
  first.growth.seedVoxel = root;
  first.growth.weights = PriorityWeights{1, 0, 0, 0};
  first.growth.eligibility = 0;
  Seedling second = first;
  second.growth.seedVoxel = glm::ivec3(2, 2, 2);  // the background corner: grows apart from the vessel
  ls->session.seedlings.push_back(second);
  Result<std::unique_ptr<Scene>> s = Scene::create(std::move(*ls));
  SEED_CHECK(s.ok());
  SEED_CHECK((*s)->update().ok());
  SEED_CHECK((*s)->grow(0, 200).ok());
  SEED_CHECK((*s)->grow(1, 150).ok());
  SEED_CHECK((*s)->show(0, 120).ok());  // shown < recorded: the mask follows what is shown
  SEED_CHECK((*s)->update().ok());
  return std::move(*s);
}

TEST(SeedlingMask, OneLabelPerSeedlingOnTheShownVoxels) {
  const std::unique_ptr<Scene> s = grownScene();
  SeedlingMaskSummary sum;
  const Volume mask = seedlingLabelVolume(*s, &sum);
  EXPECT_EQ(mask.type(), ScalarType::U8);
  EXPECT_TRUE(sameGrid(mask.geometry(), s->loaded().volume->geometry()));
  // The oracle: each seedling's shown timeline, lowest index first.
  std::vector<int> expect(size_t(mask.geometry().voxelCount()), 0);
  for (int i = 1; i >= 0; --i)
    for (int64_t k = 0; k < s->session().seedlings[size_t(i)].shownVoxels; ++k)
      expect[s->growth(i)->voxelAt(k).index] = i + 1;
  int64_t labelled = 0;
  std::set<int> seen;
  for (int64_t v = 0; v < mask.geometry().voxelCount(); ++v) {
    ASSERT_EQ(int(mask.at(v)), expect[size_t(v)]) << "voxel " << v;
    labelled += expect[size_t(v)] > 0;
    seen.insert(expect[size_t(v)]);
  }
  EXPECT_EQ(sum.labelledVoxels, labelled);
  EXPECT_EQ(sum.labels, 2);
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2}));
  EXPECT_LE(labelled, 120 + 150);
}

TEST(SeedlingMask, WrittenMaskReadsBackOnTheVolumesGrid) {
  const std::unique_ptr<Scene> s = grownScene();
  const fs::path dir = fs::temp_directory_path() / ("seedlings_mask_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const char* name : {"m.nii.gz", "m.nrrd"}) {
    Result<SeedlingMaskSummary> w = writeSeedlingMask(*s, dir / name);
    ASSERT_TRUE(w.ok()) << w.error().message();
    Result<Volume> back = readVolume(dir / name);
    ASSERT_TRUE(back.ok()) << back.error().message();
    const Volume mine = seedlingLabelVolume(*s);
    EXPECT_TRUE(sameGrid(back->geometry(), s->loaded().volume->geometry())) << name;
    for (int64_t v = 0; v < mine.geometry().voxelCount(); ++v) ASSERT_EQ(back->at(v), mine.at(v)) << name;
  }
  Result<SeedlingMaskSummary> png = writeSeedlingMask(*s, dir / "m.png");
  ASSERT_FALSE(png.ok());
  EXPECT_NE(png.error().reason.find(".nii"), std::string::npos);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace seed
