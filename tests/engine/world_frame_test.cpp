// SPDX-License-Identifier: MIT
// The world frame: RAS from voxel and back, axis codes, reordered copies of one anatomy, and
// rendering in patient space (flipped, permuted and rotated grids give the same image).
#include "engine/io/world_frame.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "engine/io/volume_io.h"
#include "engine/render/orientation_labels.h"
#include "engine/render/reference_renderer.h"
#include "tests/engine/test_scenes.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

glm::dmat3 rotationAbout(int axis, double deg) {
  const double a = deg * M_PI / 180.0, c = std::cos(a), s = std::sin(a);
  glm::dmat3 r(1.0);
  const int u = (axis + 1) % 3, v = (axis + 2) % 3;
  r[u][u] = c, r[u][v] = s, r[v][u] = -s, r[v][v] = c;  // counter-clockwise about `axis`
  return r;
}

TEST(WorldFrame, RasFromVoxelRoundTripsOnAShearedObliqueGrid) {
  VolumeGeometry g;
  g.dims = {10, 20, 30};
  g.spacingMm = {0.7, 1.1, 2.5};
  g.originMm = {-12.5, 40.0, 3.25};
  g.direction = rotationAbout(2, 25) * rotationAbout(0, -40);
  g.direction[2] = glm::normalize(g.direction[2] + 0.2 * g.direction[0]);  // a shear
  const glm::dvec3 v(3.5, -1.25, 17.0);
  const glm::dvec3 ras = rasFromVoxel(g, v);
  EXPECT_LT(glm::length(voxelFromRas(g, ras) - v), 1e-9);
  const glm::dvec4 viaAffine = rasFromVoxelAffine(g) * glm::dvec4(v, 1.0);
  EXPECT_LT(glm::length(glm::dvec3(viaAffine) - ras), 1e-9);
  // Voxel (0,0,0) is the origin: 0-based indices.
  EXPECT_LT(glm::length(rasFromVoxel(g, glm::dvec3(0.0)) - g.originMm), 1e-12);
}

TEST(WorldFrame, AxisCodesFollowTheDirection) {
  VolumeGeometry g;
  EXPECT_EQ(axisCodes(g), "RAS");
  g.direction[0] = {-1, 0, 0};
  EXPECT_EQ(axisCodes(g), "LAS");
  g.direction = glm::dmat3(0, -1, 0, 0, 0, -1, 1, 0, 0);  // i -> P, j -> I, k -> R
  EXPECT_EQ(axisCodes(g), "PIR");
  g.direction = rotationAbout(2, 30);  // 30 degrees off RAS still reads RAS
  EXPECT_EQ(axisCodes(g), "RAS");
  g.direction = rotationAbout(2, 60);  // i is nearer A than R now
  EXPECT_EQ(axisCodes(g), "ALS");
}

TEST(WorldFrame, ReorderedVolumeKeepsEveryVoxelAtItsRasPosition) {
  const auto v = testing::blobVolume({7, 5, 4}, {0.5, 1.0, 2.0});
  for (glm::ivec3 order : {glm::ivec3(0, 1, 2), glm::ivec3(2, 0, 1), glm::ivec3(1, 2, 0)})
    for (glm::bvec3 flip : {glm::bvec3(false), glm::bvec3(true, false, true), glm::bvec3(false, true, false)}) {
      const Volume r = reorderedVolume(*v, order, flip);
      for (int k = 0; k < r.dims().z; ++k)
        for (int j = 0; j < r.dims().y; ++j)
          for (int i = 0; i < r.dims().x; ++i) {
            const glm::dvec3 ras = rasFromVoxel(r.geometry(), glm::dvec3(i, j, k));
            const glm::dvec3 o = voxelFromRas(v->geometry(), ras);
            const glm::ivec3 oi(glm::round(o));
            ASSERT_LT(glm::length(o - glm::dvec3(oi)), 1e-9);
            ASSERT_EQ(r.at(i, j, k), v->at(oi.x, oi.y, oi.z));
          }
      EXPECT_TRUE(sameGrid(reorderedVolume(r, {0, 1, 2}, glm::bvec3(false)).geometry(), r.geometry()));
    }
}

TEST(WorldFrame, SameGridNoticesAShift) {
  VolumeGeometry a;
  a.dims = {4, 4, 4};
  VolumeGeometry b = a;
  EXPECT_TRUE(sameGrid(a, b));
  b.originMm.x += 0.01;
  EXPECT_FALSE(sameGrid(a, b));
  b = a;
  b.direction = rotationAbout(2, 1);
  EXPECT_FALSE(sameGrid(a, b));
}

// Renders of one anatomy agree within resampling noise (here: float rounding, since every copy
// samples the same RAS points and trilinear interpolation commutes with axis reordering).
void expectSameImage(const Image& a, const Image& b, const char* what) {
  const ImageDifference d = compareImages(a, b);
  std::printf("%s: psnr %.1f dB, max %.5f\n", what, d.psnrDb, d.maxAbs);
  EXPECT_GT(d.psnrDb, 60.0) << what;
  EXPECT_LT(d.maxAbs, 4.0 / 255.0) << what;
}

Image render(std::shared_ptr<const Volume> v, CameraPose pose, const TransferFunction& tf) {
  Sampler sampler(v);
  return renderReference(sampler, ViewGeometry(pose, v->geometry()), Sampling{}, testing::twoLights(),
                         MapSettings{tf, {}, {}});
}

TEST(WorldFrame, FlippedAndPermutedCopiesRenderTheSameImage) {
  const auto v = testing::blobVolume({40, 36, 32}, {0.8, 1.0, 1.3});
  const CameraPose pose = testing::smallPose(64, 56);
  const Image base = render(v, pose, testing::blobTf(false));
  // A mirrored copy without its affine flipped is the old voxel-space behaviour: it must differ.
  VolumeGeometry mirrored = reorderedVolume(*v, {0, 1, 2}, {true, false, false}).geometry();
  const Volume flipped = reorderedVolume(*v, {0, 1, 2}, {true, false, false});
  mirrored.direction = glm::dmat3(1.0);
  const auto wrong = std::make_shared<const Volume>(Volume(mirrored, flipped.type(), flipped.bytes(), "wrong"));
  EXPECT_GT(compareImages(base, render(wrong, pose, testing::blobTf(false))).maxAbs, 0.1);
  for (glm::ivec3 order : {glm::ivec3(0, 1, 2), glm::ivec3(1, 0, 2), glm::ivec3(2, 0, 1)})
    for (glm::bvec3 flip : {glm::bvec3(true, false, false), glm::bvec3(false, true, true), glm::bvec3(false)}) {
      const auto r = std::make_shared<const Volume>(reorderedVolume(*v, order, flip));
      char what[96];
      std::snprintf(what, sizeof what, "order %d%d%d flip %d%d%d (%s)", order.x, order.y, order.z, flip.x, flip.y,
                    flip.z, axisCodes(r->geometry()).c_str());
      expectSameImage(base, render(r, pose, testing::blobTf(false)), what);
    }
}

TEST(WorldFrame, ObliqueGridsRenderAsTheirRotation) {
  const auto v = testing::blobVolume({40, 36, 32});
  const TransferFunction tf = testing::blobTf(false);
  CameraPose pose = testing::smallPose(64, 56);
  pose.elevationDeg = 0;
  // Voxels rotated 35 degrees about S: azimuth a on the rotated grid is a + 35 on the straight one.
  VolumeGeometry g = v->geometry();
  g.direction = rotationAbout(2, 35);
  const auto turned = std::make_shared<const Volume>(Volume(g, v->type(), v->bytes(), "turned"));
  CameraPose straight = pose;
  straight.azimuthDeg += 35;
  expectSameImage(render(v, straight, tf), render(turned, pose, tf), "rotated about S");
  EXPECT_GT(compareImages(render(v, pose, tf), render(turned, pose, tf)).maxAbs, 0.1);
  // Tilted 30 degrees about R: elevation e on the tilted grid is e - 30 on the straight one.
  g.direction = rotationAbout(0, 30);
  const auto tilted = std::make_shared<const Volume>(Volume(g, v->type(), v->bytes(), "tilted"));
  pose.azimuthDeg = 0;
  straight = pose;
  straight.elevationDeg = -30;
  expectSameImage(render(v, straight, tf), render(tilted, pose, tf), "tilted about R");
}

// ch2 (mricron-data) through the NIfTI writer and reader: the copies carry their own affines.
TEST(WorldFrame, Ch2CopiesOnDiskRenderLikeTheOriginal) {
  const fs::path file = resolveAlias("ch2");
  if (file.empty() || !fs::exists(file)) GTEST_SKIP() << "ch2 not installed (mricron-data)";
  auto loaded = readVolume(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const auto ch2 = std::make_shared<const Volume>(std::move(*loaded));
  EXPECT_EQ(axisCodes(ch2->geometry()), "RAS");
  EXPECT_EQ(ch2->geometry().frame, WorldFrame::Mni152);  // sform_code 4
  TransferFunction tf;
  tf.opacity = {{0, 0}, {60, 0}, {90, 0.6f}, {255, 1}};
  tf.color = {{0, {0.9f, 0.7f, 0.6f}}, {255, {1, 1, 1}}};
  CameraPose pose;
  pose.width = pose.height = 96;
  pose.azimuthDeg = 60;
  pose.elevationDeg = 25;
  const Image base = render(ch2, pose, tf);
  const fs::path dir = fs::temp_directory_path() / ("seed_world_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  struct Copy {
    glm::ivec3 order;
    glm::bvec3 flip;
    const char* codes;
  };
  for (const Copy& c : {Copy{{0, 1, 2}, {true, false, false}, "LAS"}, Copy{{1, 0, 2}, {false, false, false}, "ARS"},
                        Copy{{2, 0, 1}, {false, true, true}, "SLP"}}) {
    const fs::path out = dir / (std::string(c.codes) + ".nii.gz");
    ASSERT_TRUE(writeVolume(reorderedVolume(*ch2, c.order, c.flip), out).ok());
    auto back = readVolume(out);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_EQ(axisCodes(back->geometry()), c.codes);
    const auto copy = std::make_shared<const Volume>(std::move(*back));
    expectSameImage(base, render(copy, pose, tf), c.codes);
  }
  fs::remove_all(dir);
}

TEST(WorldFrame, NamedViewsAndTheirEdgeLetters) {
  VolumeGeometry g;
  g.dims = {8, 8, 8};
  auto labels = [&](const char* name) {
    CameraPose p;
    p.azimuthDeg = namedView(name)->azimuthDeg;
    p.elevationDeg = namedView(name)->elevationDeg;
    return orientationLabels(ViewGeometry(p, g));
  };
  // Looking at the face: the patient's right on the image's left, superior up (Slicer's A view).
  EXPECT_EQ(labels("anterior"), (EdgeLabels{'R', 'L', 'S', 'I'}));
  EXPECT_EQ(labels("posterior"), (EdgeLabels{'L', 'R', 'S', 'I'}));
  EXPECT_EQ(labels("left"), (EdgeLabels{'A', 'P', 'S', 'I'}));
  EXPECT_EQ(labels("right"), (EdgeLabels{'P', 'A', 'S', 'I'}));
  EXPECT_EQ(labels("superior"), (EdgeLabels{'L', 'R', 'A', 'P'}));
  EXPECT_EQ(labels("inferior"), (EdgeLabels{'R', 'L', 'A', 'P'}));
  EXPECT_FALSE(namedView("front"));
  // A grid stored LPI still shows the patient's right on the left from the anterior view.
  g.direction = glm::dmat3(-1, 0, 0, 0, -1, 0, 0, 0, -1);
  EXPECT_EQ(labels("anterior"), (EdgeLabels{'R', 'L', 'S', 'I'}));
}

TEST(WorldFrame, LabelsAreDrawnAtTheEdges) {
  Image img(96, 96);
  drawOrientationLabels(img, EdgeLabels{'R', 'L', 'S', 'I'});
  auto inked = [&](int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0; y < y1; ++y)
      for (int x = x0; x < x1; ++x) n += img.at(x, y).r > 0.5f;
    return n;
  };
  EXPECT_GT(inked(0, 40, 16, 56), 5);   // left edge
  EXPECT_GT(inked(80, 40, 96, 56), 5);  // right edge
  EXPECT_GT(inked(40, 0, 56, 16), 5);   // top
  EXPECT_GT(inked(40, 80, 56, 96), 5);  // bottom
  EXPECT_EQ(inked(24, 24, 72, 72), 0);  // the middle stays the image's
}

}  // namespace
}  // namespace seed

namespace seed {
namespace {

// Hand-written headers: each format's orientation fields reach the RAS geometry.
fs::path writeText(const fs::path& file, const std::string& header, size_t voxelBytes) {
  std::FILE* f = std::fopen(file.c_str(), "wb");
  std::fputs(header.c_str(), f);
  for (size_t i = 0; i < voxelBytes; ++i) std::fputc(int(i % 7), f);
  std::fclose(f);
  return file;
}

void expectAffine(const VolumeGeometry& g, const glm::dmat4& expected, const char* what) {
  const glm::dmat4 a = rasFromVoxelAffine(g);
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(a[c][r], expected[c][r], 1e-6) << what << " [" << r << "][" << c << "]";
}

TEST(WorldFrame, NrrdSpaceDirectionsAndMetaImageTransformMatrixGiveRas) {
  const fs::path dir = fs::temp_directory_path() / ("seed_headers_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  // NRRD in RAS space: i along -R*2 mm, j along A + S (oblique, 1.414 mm), k along S*3 mm.
  const fs::path nrrd = writeText(dir / "ras.nrrd",
                                  "NRRD0004\ntype: uint8\ndimension: 3\nspace: right-anterior-superior\n"
                                  "sizes: 4 3 2\nspace directions: (-2,0,0) (0,1,1) (0,0,3)\n"
                                  "space origin: (10,-20,30)\nencoding: raw\n\n",
                                  24);
  auto n = readVolume(nrrd);
  ASSERT_TRUE(n.ok()) << n.error().message();
  expectAffine(n->geometry(), glm::dmat4(-2, 0, 0, 0, 0, 1, 1, 0, 0, 0, 3, 0, 10, -20, 30, 1), "nrrd ras");
  EXPECT_EQ(n->geometry().frame, WorldFrame::Scanner);
  // The same grid declared in LPS: x and y negate.
  const fs::path lps = writeText(dir / "lps.nrrd",
                                 "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
                                 "sizes: 4 3 2\nspace directions: (2,0,0) (0,-1,1) (0,0,3)\n"
                                 "space origin: (-10,20,30)\nencoding: raw\n\n",
                                 24);
  auto l = readVolume(lps);
  ASSERT_TRUE(l.ok()) << l.error().message();
  EXPECT_TRUE(sameGrid(l->geometry(), n->geometry()));
  // MetaImage is LPS: TransformMatrix rows are the axes' LPS directions, Offset the LPS origin.
  const fs::path mha = writeText(dir / "m.mha",
                                 "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
                                 "TransformMatrix = 0 1 0 1 0 0 0 0 1\nOffset = 5 6 7\nElementSpacing = 1 2 3\n"
                                 "DimSize = 4 3 2\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n",
                                 24);
  auto m = readVolume(mha);
  ASSERT_TRUE(m.ok()) << m.error().message();
  // i along LPS +P = RAS -A, j along LPS +L = RAS -R; origin LPS (5, 6, 7) = RAS (-5, -6, 7).
  expectAffine(m->geometry(), glm::dmat4(0, -1, 0, 0, -2, 0, 0, 0, 0, 0, 3, 0, -5, -6, 7, 1), "mha");
  EXPECT_EQ(axisCodes(m->geometry()), "PLS");
  // Written and read back through each writer: the same RAS grid.
  for (const char* ext : {".nii.gz", ".nrrd", ".mha"}) {
    const fs::path out = dir / (std::string("back") + ext);
    ASSERT_TRUE(writeVolume(*m, out).ok());
    auto back = readVolume(out);
    ASSERT_TRUE(back.ok()) << back.error().message();
    EXPECT_TRUE(sameGrid(back->geometry(), m->geometry(), 1e-4)) << ext;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace seed
