// SPDX-License-Identifier: MIT
// Masks matched in world space: same grid as is, another grid nearest-neighbour, labels picked,
// no overlap refused; an imported label map as a seedling's first timeline steps.
#include "engine/io/mask_io.h"

#include <unistd.h>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/volume_io.h"
#include "engine/io/world_frame.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"

namespace seed {
namespace {

// A label map on `g`: label 1 in the box [lo, hi) of voxels, label 3 at voxel (0, 0, 0).
Volume labelMap(VolumeGeometry g, glm::ivec3 lo, glm::ivec3 hi) {
  std::vector<uint8_t> v(size_t(g.voxelCount()), 0);
  for (int k = lo.z; k < hi.z; ++k)
    for (int j = lo.y; j < hi.y; ++j)
      for (int i = lo.x; i < hi.x; ++i) v[(size_t(k) * g.dims.y + j) * g.dims.x + i] = 1;
  v[0] = 3;
  return Volume(g, ScalarType::U8, std::move(v), "labels");
}

VolumeGeometry grid(glm::ivec3 dims, glm::dvec3 spacing = glm::dvec3(1.0)) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  return g;
}

int64_t count(const std::vector<uint8_t>& m) {
  int64_t n = 0;
  for (uint8_t x : m) n += x;
  return n;
}

TEST(MaskIo, SameGridIsUsedAsItIsAndLabelsArePicked) {
  const VolumeGeometry g = grid({10, 8, 6});
  const Volume m = labelMap(g, {2, 2, 2}, {5, 4, 3});
  auto any = maskInGrid(m, g, {}, "m.nii");
  ASSERT_TRUE(any.ok());
  EXPECT_EQ(count(*any), 3 * 2 * 1 + 1);
  auto one = maskInGrid(m, g, MaskSelect{1}, "m.nii");
  ASSERT_TRUE(one.ok());
  EXPECT_EQ(count(*one), 6);
  EXPECT_EQ((*one)[0], 0);
  auto three = maskInGrid(m, g, MaskSelect{3}, "m.nii");
  ASSERT_TRUE(three.ok());
  EXPECT_EQ(count(*three), 1);
  auto missing = maskInGrid(m, g, MaskSelect{2}, "m.nii");
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.error().file, "m.nii");
  EXPECT_NE(missing.error().reason.find("labels present: 1, 3"), std::string::npos) << missing.error().reason;
}

TEST(MaskIo, AnotherGridIsResampledNearestNeighbourInWorldSpace) {
  const VolumeGeometry volume = grid({20, 20, 20});
  // The mask: half the resolution, shifted 4 mm toward R and stored L-to-R flipped.
  VolumeGeometry mg = grid({10, 10, 10}, glm::dvec3(2.0));
  mg.direction[0] = {-1, 0, 0};
  mg.originMm = {4.0 + 18.0 + 0.5, 0.5, 0.5};  // voxel (0,0,0) at R = 22.5: mask voxel i covers R 22.5 - 2i +-1
  const Volume m = labelMap(mg, {0, 0, 0}, {10, 10, 10});
  auto r = maskInGrid(m, volume, MaskSelect{1}, "m.nii");
  ASSERT_TRUE(r.ok()) << r.error().message();
  // Every volume voxel whose centre lies in a labelled mask cell, by brute force through RAS.
  int64_t expected = 0;
  for (int k = 0; k < 20; ++k)
    for (int j = 0; j < 20; ++j)
      for (int i = 0; i < 20; ++i) {
        const glm::dvec3 mv = glm::floor(voxelFromRas(mg, rasFromVoxel(volume, glm::dvec3(i, j, k))) + 0.5);
        const bool in = mv.x >= 0 && mv.y >= 0 && mv.z >= 0 && mv.x < 10 && mv.y < 10 && mv.z < 10 &&
                        m.at(int(mv.x), int(mv.y), int(mv.z)) == 1;
        ASSERT_EQ((*r)[(size_t(k) * 20 + j) * 20 + i], in ? 1 : 0) << i << "," << j << "," << k;
        expected += in;
      }
  EXPECT_GT(expected, 1000);
  // R below 3.5 mm lies outside the mask: voxel i = 0..3 stays empty.
  EXPECT_EQ((*r)[0], 0);
  EXPECT_EQ((*r)[4], 1);
}

TEST(MaskIo, NoOverlapNamesTheFile) {
  const VolumeGeometry volume = grid({8, 8, 8});
  VolumeGeometry mg = volume;
  mg.originMm.x += 100;
  auto r = maskInGrid(labelMap(mg, {1, 1, 1}, {4, 4, 4}), volume, {}, "far.nii.gz");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().file, "far.nii.gz");
  EXPECT_NE(r.error().reason.find("does not overlap"), std::string::npos);
  // Overlapping grids whose labelled voxels all fall outside the volume.
  mg.originMm.x = 6;
  auto outside = maskInGrid(labelMap(mg, {4, 1, 1}, {8, 4, 4}), volume, MaskSelect{1}, "edge.nii.gz");
  ASSERT_FALSE(outside.ok());
  EXPECT_NE(outside.error().reason.find("falls inside"), std::string::npos) << outside.error().reason;
}

// A seedling whose fromMask names a label map starts with exactly its voxels, shown, and a
// timeline that grows on from them.
TEST(MaskIo, LabelMapBecomesASeedlingsGrownSet) {
  auto loaded = openSessionOrVolume("phantom", {"/dataset/phantom/size=40", "/camera/width=48", "/camera/height=48"});
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const VolumeGeometry g = loaded->volume->geometry();
  const std::filesystem::path file =
      std::filesystem::temp_directory_path() / ("seed_labels_" + std::to_string(::getpid()) + ".nii.gz");
  ASSERT_TRUE(writeVolume(labelMap(g, {10, 12, 14}, {16, 15, 20}), file).ok());
  LoadedSession ls = *loaded;
  ls.session.seedlings.resize(1);
  ls.session.seedlings[0].fromMask = SeedlingImport{file.string(), 1};
  ls.session.seedlings[0].shownVoxels = 0;
  ls.session.seedlings[0].history.clear();
  ls.session.seedlings[0].growth.seedVoxel = {12, 13, 16};  // inside the map
  ls.session.seedlings[0].growth.eligibility = 0;           // every neighbour may grow
  ls.session.seedlings[0].growth.useValueRange = false;
  auto scene = Scene::create(ls);
  ASSERT_TRUE(scene.ok()) << scene.error().message();
  Scene& sc = **scene;
  EXPECT_EQ(sc.session().seedlings[0].shownVoxels, 6 * 3 * 6);
  ASSERT_TRUE(sc.update().ok());
  ASSERT_NE(sc.growth(0), nullptr);
  EXPECT_EQ(sc.recordedVoxels(0), 6 * 3 * 6);
  for (int64_t s = 0; s < sc.growth(0)->size(); ++s) {
    const glm::ivec3 v = sc.growth(0)->voxelOf(sc.growth(0)->voxelAt(s).index);
    EXPECT_TRUE(v.x >= 10 && v.x < 16 && v.y >= 12 && v.y < 15 && v.z >= 14 && v.z < 20);
  }
  auto more = sc.grow(0, 6 * 3 * 6 + 50);
  ASSERT_TRUE(more.ok()) << more.error().message();
  EXPECT_GT(sc.recordedVoxels(0), 6 * 3 * 6);  // grows on from the imported set
  // A label that is not in the map: Scene::create names the map and the field.
  ls.session.seedlings[0].fromMask->label = 7;
  auto bad = Scene::create(ls);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().file, file.string());
  EXPECT_NE(bad.error().field.find("/seedlings/0/fromMask"), std::string::npos);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace seed
