// SPDX-License-Identifier: MIT
// Distance updates clipped to each voxel's Voronoi bound (DistanceUpdates::neighbours) give
// exactly the distances of full-ball updates from scratch, for any order and batching, in a
// fraction of the samples visited.
#include <algorithm>
#include <cstdio>
#include <random>
#include <set>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "engine/render/sample_cache.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

struct Key {
  bool operator()(glm::ivec3 a, glm::ivec3 b) const { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); }
};

// The neighbours of v in `in` (bit n: neighbourOffset(n) present).
uint32_t neighbours(glm::ivec3 v, const std::set<glm::ivec3, Key>& in) {
  uint32_t present = 0;
  for (int n = 0; n < 26; ++n)
    if (in.count(v + neighbourOffset(n))) present |= uint32_t(1) << n;
  return present;
}

// A dense ball with a one-voxel thread and a plate sticking out, in random order.
std::vector<glm::ivec3> seedlingVoxels(uint32_t rngSeed) {
  std::vector<glm::ivec3> v;
  const glm::ivec3 c(15, 14, 13);
  for (int k = -6; k <= 6; ++k)
    for (int j = -6; j <= 6; ++j)
      for (int i = -6; i <= 6; ++i)
        if (i * i + j * j + k * k <= 30) v.push_back(c + glm::ivec3(i, j, k));
  for (int i = 7; i < 15; ++i) v.push_back(c + glm::ivec3(i, 0, 0));  // a thread
  for (int j = -3; j <= 3; ++j)
    for (int k = -3; k <= 3; ++k) v.push_back(c + glm::ivec3(-9, j, k));  // a plate, apart
  std::mt19937 rng(rngSeed);
  std::shuffle(v.begin(), v.end(), rng);
  return v;
}

void checkFacesEqualFullBalls(Projection projection, float distanceScale, float azimuthDeg = 30,
                              float elevationDeg = 20) {
  auto vol = testing::blobVolume({32, 30, 28}, {1.0, 0.9, 1.2});
  CameraPose pose = testing::smallPose(48, 44);
  pose.azimuthDeg = azimuthDeg;
  pose.elevationDeg = elevationDeg;
  pose.projection = projection;
  pose.distanceScale = distanceScale;
  pose.fovDeg = 60;
  Sampling sampling;
  sampling.stepVoxels = 0.7f;
  sampling.transparent = {true, -1e9f, 100.0f};
  Sampler sampler(vol, 2);
  const ViewGeometry view(pose, vol->geometry());
  CacheChannels ch;
  ch.seedlings = 1;
  ch.maxDistanceMm = 7.0f;
  auto clipped = SampleCache::build(sampler, view, sampling, Shading{}, ch);
  auto full = SampleCache::build(sampler, view, sampling, Shading{}, ch);
  ASSERT_TRUE(clipped.ok() && full.ok());
  const uint32_t rngSeed = 99;
  const std::vector<glm::ivec3> voxels = seedlingVoxels(rngSeed);
  std::mt19937 rng(rngSeed + 1);
  std::set<glm::ivec3, Key> in;
  int64_t visitedClipped = 0, visitedFull = 0;
  size_t at = 0;
  for (int batch = 0; at < voxels.size(); ++batch) {
    const size_t n = std::min(voxels.size() - at, size_t(1 + rng() % (batch < 4 ? 3 : 400)));
    DistanceUpdates a{0, {}, {}}, b{0, {}, {}};
    for (size_t i = at; i < at + n; ++i) in.insert(voxels[i]);
    for (size_t i = at; i < at + n; ++i) {
      a.voxels.push_back(voxels[i]);
      a.neighbours.push_back(neighbours(voxels[i], in));
    }
    b.voxels = a.voxels;
    at += n;
    const std::vector<uint8_t> before = clipped->distanceChannel(0);
    const DirtyRays da = clipped->applyDistances(a, 2);
    const DirtyRays db = full->applyDistances(b, 1);
    visitedClipped += da.samplesVisited;
    visitedFull += db.samplesVisited;
    // Property: incremental and clipped == from scratch with full balls, byte for byte.
    const std::vector<uint8_t>&ca = clipped->distanceChannel(0), &cb = full->distanceChannel(0);
    for (size_t q = 0; q < ca.size(); ++q)
      if (ca[q] != cb[q]) {
        for (int64_t r = 0; r < clipped->rayCount(); ++r) {
          const auto sp = clipped->ray(r);
          if (q >= sp.firstSample && q < sp.endSample)
            std::printf("DEBUG batch %d sample %zu ray %lld (x %lld y %lld) clipped %d full %d\n", batch, q,
                        (long long)r, (long long)(r % view.width()), (long long)(r / view.width()), ca[q], cb[q]);
        }
        break;
      }
    ASSERT_EQ(clipped->distanceChannel(0), full->distanceChannel(0)) << "batch " << batch << " rng " << rngSeed;
    EXPECT_EQ(da.rays, db.rays) << "batch " << batch;
    (void)before;
  }
  std::printf("%s: %zu voxels, samples visited clipped %lld vs full balls %lld (%.1fx fewer)\n",
              projection == Projection::Orthographic ? "orthographic" : "perspective", voxels.size(),
              (long long)visitedClipped, (long long)visitedFull, double(visitedFull) / double(visitedClipped));
  EXPECT_LT(visitedClipped * 2, visitedFull);  // the point of clipping: a dense seedling costs less
}

TEST(DistanceFaces, ClippedEqualsFullBallsOrthographic) { checkFacesEqualFullBalls(Projection::Orthographic, 2.5f); }
TEST(DistanceFaces, ClippedEqualsFullBallsPerspective) { checkFacesEqualFullBalls(Projection::Perspective, 2.0f); }
TEST(DistanceFaces, ClippedEqualsFullBallsEyeInside) { checkFacesEqualFullBalls(Projection::Perspective, 0.3f); }
// Rays along a volume axis: faces and planes parallel to the rays bound the row's pixels only
// (the flat constraints of the orthographic row clip), in both views straight along x and y.
TEST(DistanceFaces, ClippedEqualsFullBallsAxisAligned) {
  checkFacesEqualFullBalls(Projection::Orthographic, 2.5f, 0, 0);
  checkFacesEqualFullBalls(Projection::Orthographic, 2.5f, 90, 0);
  checkFacesEqualFullBalls(Projection::Orthographic, 2.5f, 45, 0);
}

// Neighbours really clip: a voxel with all 26 neighbours present changes only samples within
// half a voxel diagonal; the same voxel alone changes samples out to maxDistanceMm.
TEST(DistanceFaces, ClosedFacesBoundTheUpdate) {
  auto vol = testing::blobVolume({32, 30, 28});
  Sampling sampling;
  sampling.stepVoxels = 0.5f;
  sampling.transparent = {true, -1e9f, -1e8f};  // store every sample
  Sampler sampler(vol, 1);
  const ViewGeometry view(testing::smallPose(64, 60), vol->geometry());
  CacheChannels ch;
  ch.seedlings = 1;
  ch.maxDistanceMm = 6.0f;
  auto a = SampleCache::build(sampler, view, sampling, Shading{}, ch);
  auto b = SampleCache::build(sampler, view, sampling, Shading{}, ch);
  ASSERT_TRUE(a.ok() && b.ok());
  const DirtyRays closed = a->applyDistances({0, {{16, 15, 14}}, {(uint32_t(1) << 26) - 1}});
  const DirtyRays open = b->applyDistances({0, {{16, 15, 14}}, {0u}});
  EXPECT_GT(closed.samplesChanged, 0);
  EXPECT_GT(open.samplesChanged, 20 * closed.samplesChanged);
  const uint8_t halfDiagonalCode = uint8_t(std::ceil(0.5f * std::sqrt(3.0f) / a->distanceScale()) + 1);
  for (uint8_t c : a->distanceChannel(0)) ASSERT_TRUE(c == 255 || c <= halfDiagonalCode) << int(c);
}

}  // namespace
}  // namespace seed
