// SPDX-License-Identifier: MIT
#include "engine/render/isosurface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <random>
#include <tuple>
#include <unordered_map>
#include <vector>

#include "engine/base/parallel.h"
#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/render/sampler.h"

namespace seed {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Every directed edge once and its reverse once: closed, every edge on exactly two triangles,
// consistently oriented. Returns the number of offending directed edges (0 when fine).
// With `gridMaxMm`, edges with both ends on one face of [0, gridMaxMm] may be open (the surface
// leaves the grid there).
int64_t openOrMisorientedEdges(const Mesh& m, glm::vec3 gridMaxMm = glm::vec3(-1.0f)) {
  std::unordered_map<uint64_t, int> directed;
  directed.reserve(m.indices.size());
  auto key = [](uint32_t a, uint32_t b) { return (uint64_t(a) << 32) | b; };
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3)
    for (int e = 0; e < 3; ++e) ++directed[key(m.indices[t + e], m.indices[t + (e + 1) % 3])];
  int64_t bad = 0;
  for (const auto& [k, count] : directed) {
    const auto rev = directed.find(key(uint32_t(k & 0xffffffffu), uint32_t(k >> 32)));
    if (count == 1 && rev == directed.end() && gridMaxMm.x >= 0) {
      const glm::vec3 a = m.positionsMm[k >> 32], b = m.positionsMm[k & 0xffffffffu];
      bool onFace = false;
      for (int ax = 0; ax < 3; ++ax)
        onFace = onFace || (a[ax] == 0 && b[ax] == 0) || (a[ax] == gridMaxMm[ax] && b[ax] == gridMaxMm[ax]);
      if (onFace) continue;
    }
    if (count != 1 || rev == directed.end() || rev->second != 1) ++bad;
  }
  return bad;
}

double area(const Mesh& m) {
  double a = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const glm::dvec3 p0(m.positionsMm[m.indices[t]]), p1(m.positionsMm[m.indices[t + 1]]),
        p2(m.positionsMm[m.indices[t + 2]]);
    a += 0.5 * glm::length(glm::cross(p1 - p0, p2 - p0));
  }
  return a;
}

// Divergence theorem with the winding's right-hand normals: + when they point out of the
// enclosed region.
double signedVolume(const Mesh& m) {
  double v = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const glm::dvec3 p0(m.positionsMm[m.indices[t]]), p1(m.positionsMm[m.indices[t + 1]]),
        p2(m.positionsMm[m.indices[t + 2]]);
    v += glm::dot(p0, glm::cross(p1, p2)) / 6.0;
  }
  return v;
}

// Fraction of non-degenerate triangles whose winding normal agrees with their vertex normals.
double windingAgreesWithNormals(const Mesh& m) {
  int64_t agree = 0, counted = 0;
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const glm::vec3 f = glm::cross(m.positionsMm[b] - m.positionsMm[a], m.positionsMm[c] - m.positionsMm[a]);
    if (glm::length(f) < 1e-6f) continue;
    ++counted;
    agree += glm::dot(f, m.normals[a] + m.normals[b] + m.normals[c]) > 0;
  }
  return counted ? double(agree) / counted : 0.0;
}

bool allFinite(const Mesh& m) {
  for (size_t v = 0; v < m.positionsMm.size(); ++v)
    for (int a = 0; a < 3; ++a)
      if (!std::isfinite(m.positionsMm[v][a]) || !std::isfinite(m.normals[v][a])) return false;
  return true;
}

bool identical(const Mesh& a, const Mesh& b) {
  auto same = [](const auto& x, const auto& y) {
    return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0;
  };
  return same(a.positionsMm, b.positionsMm) && same(a.normals, b.normals) && same(a.indices, b.indices);
}

Volume floatVolume(glm::ivec3 dims, glm::dvec3 spacing, const std::function<float(int, int, int)>& f) {
  VolumeGeometry g;
  g.dims = dims;
  g.spacingMm = spacing;
  std::vector<float> v(size_t(g.voxelCount()));
  size_t at = 0;
  for (int k = 0; k < dims.z; ++k)
    for (int j = 0; j < dims.y; ++j)
      for (int i = 0; i < dims.x; ++i) v[at++] = f(i, j, k);
  return Volume::fromFloats(g, v, "test");
}

glm::vec3 boxCentreMm(const Volume& v) { return 0.5f * (glm::vec3(v.dims()) - 1.0f) * glm::vec3(v.spacingMm()); }

// Sphere SDF, 1 mm voxels, R = 12 mm. Vertex radius: the true distance at a vertex is the
// linear-interpolation error of the SDF along a 1 mm edge, <= h^2/8 * max|f''| with
// |f''| <= 1/(R - h), i.e. 0.0114 mm; plus float rounding. Area: the faceted surface is within
// 1% of 4 pi R^2 at this resolution (measured 0.1-0.3%).
TEST(Isosurface, SphereSdfVerticesAreaClosedOriented) {
  const float radius = 12;
  const Volume sphere = makeSphereVolume({40, 40, 40}, {1, 1, 1}, radius);
  const glm::vec3 c = boxCentreMm(sphere);
  const Mesh m = marchingCubes(sphere, 0.0f, 2);
  ASSERT_GT(m.triangleCount(), 1000u);
  ASSERT_EQ(m.normals.size(), m.positionsMm.size());
  double worst = 0, worstNormal = -1;
  for (size_t v = 0; v < m.positionsMm.size(); ++v) {
    const glm::vec3 r = m.positionsMm[v] - c;
    worst = std::max(worst, std::fabs(double(glm::length(r)) - radius));
    EXPECT_NEAR(glm::length(m.normals[v]), 1.0f, 1e-5f);
    worstNormal = std::max(worstNormal, double(glm::dot(m.normals[v], glm::normalize(r))));
  }
  EXPECT_LE(worst, 1.0 / (8 * (radius - 1)) + 1e-4);
  // Toward lower values = into the SDF sphere; central differences of a distance field keep the
  // direction within about 2 degrees here (cos >= 0.999), 0.995 leaves slack.
  EXPECT_LE(worstNormal, -0.995) << "normals must point toward the centre (lower values)";
  EXPECT_NEAR(area(m) / (4 * kPi * radius * radius), 1.0, 0.01);
  EXPECT_EQ(openOrMisorientedEdges(m), 0);
  // Right-hand winding faces the lower values, i.e. inward: the signed volume is negative.
  EXPECT_NEAR(signedVolume(m) / (4.0 / 3.0 * kPi * radius * radius * radius), -1.0, 0.01);
  EXPECT_EQ(windingAgreesWithNormals(m), 1.0);
}

// The same ball as bright material (values R - distance): normals and winding point outward.
TEST(Isosurface, BrightBallFacesOutward) {
  const float radius = 9;
  const Volume ball = makeSphereVolume({30, 28, 26}, {1, 1, 1}, radius);
  std::vector<float> v = ball.toFloats();
  for (float& x : v) x = -x;
  const Volume bright = Volume::fromFloats(ball.geometry(), v, "bright");
  const Mesh m = marchingCubes(bright, 0.0f, 1);
  const glm::vec3 c = boxCentreMm(bright);
  for (size_t i = 0; i < m.positionsMm.size(); ++i)
    ASSERT_GT(glm::dot(m.normals[i], glm::normalize(m.positionsMm[i] - c)), 0.99f) << i;
  EXPECT_EQ(openOrMisorientedEdges(m), 0);
  EXPECT_NEAR(signedVolume(m) / (4.0 / 3.0 * kPi * radius * radius * radius), 1.0, 0.02);
  EXPECT_EQ(windingAgreesWithNormals(m), 1.0);
}

// Anisotropic spacing: positions are voxel * spacing. An ellipsoid-free check: the SDF is built
// in mm, so vertices still sit on the sphere; the tolerance grows with the coarsest spacing
// (2 mm: h^2/8/(R-h) = 0.05 mm).
TEST(Isosurface, AnisotropicSpacingStaysInMillimetres) {
  const float radius = 14;
  const Volume sphere = makeSphereVolume({40, 36, 20}, {1.0, 1.2, 2.0}, radius);
  const Mesh m = marchingCubes(sphere, 0.0f, 2);
  const glm::vec3 c = boxCentreMm(sphere);
  ASSERT_GT(m.triangleCount(), 500u);
  for (const glm::vec3& p : m.positionsMm) ASSERT_NEAR(glm::length(p - c), radius, 4.0 / (8 * (radius - 2)) + 1e-3);
  EXPECT_EQ(openOrMisorientedEdges(m), 0);
}

// Random noise hits all 256 cube cases and every ambiguous face, in many slabs. With a border
// of one class the surface cannot leave the grid, so it must be closed whatever the data.
TEST(Isosurface, RandomFieldsGiveClosedOrientedMeshes) {
  for (uint32_t seed : {1u, 2u, 3u}) {
    for (float border : {0.0f, 1.0f}) {
      std::mt19937 rng(seed);
      std::uniform_real_distribution<float> u(0.0f, 1.0f);
      const glm::ivec3 d(23, 19, 37);
      const Volume noise = floatVolume(d, {1, 1, 1}, [&](int i, int j, int k) {
        const float x = u(rng);
        const bool edge = i == 0 || j == 0 || k == 0 || i == d.x - 1 || j == d.y - 1 || k == d.z - 1;
        return edge ? border : x;
      });
      const Mesh m = marchingCubes(noise, 0.5f, 2);
      ASSERT_GT(m.triangleCount(), 5000u) << "seed " << seed;
      EXPECT_EQ(openOrMisorientedEdges(m), 0) << "seed " << seed << " border " << border;
      EXPECT_TRUE(allFinite(m));
      // Shared vertices: each vertex is one crossing edge; no two vertices coincide exactly
      // (noise values never equal the iso value).
      std::vector<glm::vec3> p = m.positionsMm;
      std::sort(p.begin(), p.end(),
                [](glm::vec3 a, glm::vec3 b) { return std::tie(a.x, a.y, a.z) < std::tie(b.x, b.y, b.z); });
      EXPECT_EQ(std::adjacent_find(p.begin(), p.end()), p.end()) << "duplicated vertex";
    }
  }
}

TEST(Isosurface, BitIdenticalForAnyThreadCount) {
  const Volume sphere = makeSphereVolume({37, 41, 70}, {1.0, 0.9, 0.7}, 16);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-0.4f, 0.4f);
  std::vector<float> v = sphere.toFloats();
  for (float& x : v) x += u(rng);  // a ragged surface: many cases in every slab
  const Volume ragged = Volume::fromFloats(sphere.geometry(), v, "ragged");
  const Mesh one = extractIsosurface(ragged, {0.0f, 70}, 1);
  ASSERT_GT(one.triangleCount(), 5000u);
  for (int threads : {2, 3, 8}) {
    const Mesh many = extractIsosurface(ragged, {0.0f, 70}, threads);
    EXPECT_EQ(many.triangleCount(), one.triangleCount()) << threads;
    EXPECT_TRUE(identical(one, many)) << threads << " threads";
  }
  EXPECT_EQ(openOrMisorientedEdges(one), 0);
}

TEST(Isosurface, EmptyForIsoOutsideTheRangeAndDegenerateGrids) {
  const Volume sphere = makeSphereVolume({16, 16, 16}, {1, 1, 1}, 5);
  EXPECT_EQ(marchingCubes(sphere, float(sphere.maxValue()) + 1, 2).triangleCount(), 0u);
  EXPECT_EQ(marchingCubes(sphere, float(sphere.minValue()) - 1, 2).triangleCount(), 0u);
  EXPECT_EQ(marchingCubes(sphere, NAN, 2).triangleCount(), 0u);
  // The minimum itself: no voxel is below it.
  EXPECT_EQ(marchingCubes(sphere, float(sphere.minValue()), 2).triangleCount(), 0u);

  const Volume constant = floatVolume({9, 8, 7}, {1, 1, 1}, [](int, int, int) { return 3.0f; });
  for (float iso : {2.0f, 3.0f, 4.0f}) {
    const Mesh m = extractIsosurface(constant, {iso, 8}, 2);
    EXPECT_EQ(m.triangleCount(), 0u) << iso;
    EXPECT_TRUE(m.positionsMm.empty());
  }
  // Lines and planes of voxels have no cells.
  for (glm::ivec3 d : {glm::ivec3(1, 1, 40), glm::ivec3(1, 7, 9), glm::ivec3(12, 11, 1)}) {
    const Volume thin = floatVolume(d, {1, 1, 1}, [](int i, int j, int k) { return float(i + j + k); });
    EXPECT_EQ(extractIsosurface(thin, {3.5f, 4}, 2).triangleCount(), 0u) << d.x << d.y << d.z;
    EXPECT_EQ(marchingCubes(thin, 3.5f, 2).triangleCount(), 0u);
  }
  // Two voxels thick: one layer of cells, a plane across it.
  const Volume twoThick = floatVolume({2, 2, 9}, {1, 1, 1}, [](int, int, int k) { return float(k); });
  const Mesh plane = marchingCubes(twoThick, 4.25f, 2);
  EXPECT_EQ(plane.triangleCount(), 2u);
  for (const glm::vec3& p : plane.positionsMm) EXPECT_NEAR(p.z, 4.25f, 1e-6f);
  for (const glm::vec3& n : plane.normals) EXPECT_NEAR(n.z, -1.0f, 1e-6f);  // toward lower k
}

TEST(Isosurface, NanVoxelsGiveNoNanVertices) {
  const Volume sphere = makeSphereVolume({30, 30, 30}, {1, 1, 1}, 9);
  std::vector<float> v = sphere.toFloats();
  for (size_t i = 0; i < v.size(); i += 7) v[i] = NAN;
  v[5] = INFINITY;
  const Volume holes = Volume::fromFloats(sphere.geometry(), v, "holes");
  ASSERT_GT(holes.nonFiniteCount(), 0);
  for (int resolution : {30, 15}) {
    const Mesh m = extractIsosurface(holes, {0.0f, resolution}, 2);
    EXPECT_GT(m.triangleCount(), 100u) << resolution;
    EXPECT_TRUE(allFinite(m)) << resolution;
  }
  // Directly: NaN voxels count as the minimum (pockets everywhere, open at the grid border).
  const Mesh direct = marchingCubes(holes, 0.0f, 2);
  EXPECT_GT(direct.triangleCount(), 1000u);
  EXPECT_TRUE(allFinite(direct));
}

// A box average of a linear field is the field at the block's centre (full blocks) or at the
// centre of the voxels present (the partial last block): exact up to float rounding.
TEST(Isosurface, DownsampleIsABoxFilterInTheVolumeFrame) {
  const glm::vec3 coef(1.5f, -2.0f, 0.25f);
  auto linear = [&](glm::vec3 voxel) { return 10.0f + glm::dot(coef, voxel); };
  VolumeGeometry g;
  g.dims = {13, 10, 7};
  g.spacingMm = {0.5, 1.0, 2.0};
  g.originMm = {-10, 4, 7};
  g.direction = glm::dmat3(0, 1, 0, -1, 0, 0, 0, 0, 1);  // i -> +y, j -> -x
  std::vector<float> values;
  for (int k = 0; k < 7; ++k)
    for (int j = 0; j < 10; ++j)
      for (int i = 0; i < 13; ++i) values.push_back(linear({i, j, k}));
  const Volume in = Volume::fromFloats(g, values, "lin");
  EXPECT_EQ(downsampleFactors(g, 4), glm::ivec3(3, 3, 3));  // round(13 / 4)
  const Volume out = downsample(in, 4, 2);
  EXPECT_EQ(out.type(), ScalarType::F32);
  EXPECT_EQ(out.dims(), glm::ivec3(5, 4, 3));
  EXPECT_EQ(out.spacingMm(), glm::dvec3(1.5, 3.0, 6.0));
  // The first block's centre is voxel (1, 1, 1) of the input.
  const glm::dvec3 expectOrigin = g.originMm + g.direction * (glm::dvec3(1, 1, 1) * g.spacingMm);
  EXPECT_NEAR(glm::length(out.geometry().originMm - expectOrigin), 0.0, 1e-12);
  EXPECT_EQ(out.geometry().direction, g.direction);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 5; ++i) {
        glm::vec3 centre;
        const glm::ivec3 p(i, j, k);
        for (int a = 0; a < 3; ++a) {
          const int first = 3 * p[a], last = std::min(g.dims[a] - 1, first + 2);
          centre[a] = 0.5f * float(first + last);
        }
        EXPECT_NEAR(out.at(i, j, k), linear(centre), 1e-4) << i << " " << j << " " << k;
      }
}

TEST(Isosurface, DownsampleIntegerTypesAndNonFinite) {
  VolumeGeometry g;
  g.dims = {4, 2, 2};
  std::vector<uint8_t> u16Bytes;
  std::vector<uint16_t> u16 = {0, 2, 4, 6, 1, 3, 5, 7, 100, 200, 300, 400, 1000, 2000, 3000, 4000};
  u16Bytes.resize(u16.size() * 2);
  std::memcpy(u16Bytes.data(), u16.data(), u16Bytes.size());
  const Volume in(g, ScalarType::U16, u16Bytes, "u16");
  const Volume out = downsample(in, 4, 1);  // factor round(4/4) = 1: a float copy
  ASSERT_EQ(out.dims(), g.dims);
  for (int v = 0; v < 16; ++v) EXPECT_EQ(out.at(v), double(u16[v]));

  // Factor 2 on 8^3 (resolution 4): NaN voxels are left out of their block's average.
  std::vector<float> f(512, 1.0f);
  f[0] = NAN;                  // block (0,0,0): 7 ones
  f[1] = 9.0f;                 // -> (7 - 1 + 9) / 7
  for (int z = 6; z < 8; ++z)  // block (3,3,3) entirely NaN -> the finite minimum
    for (int y = 6; y < 8; ++y)
      for (int x = 6; x < 8; ++x) f[(z * 8 + y) * 8 + x] = NAN;
  VolumeGeometry g8;
  g8.dims = {8, 8, 8};
  const Volume withNan = Volume::fromFloats(g8, f, "nan");
  const Volume small = downsample(withNan, 4, 2);
  ASSERT_EQ(small.dims(), glm::ivec3(4, 4, 4));
  EXPECT_FLOAT_EQ(float(small.at(0, 0, 0)), 15.0f / 7.0f);
  EXPECT_FLOAT_EQ(float(small.at(3, 3, 3)), 1.0f);
  EXPECT_FLOAT_EQ(float(small.at(1, 2, 3)), 1.0f);
  EXPECT_EQ(small.nonFiniteCount(), 0);
}

// Through the picker path (box filter, factor 2) the sphere keeps its centre and radius in the
// input's frame: a missing block-centre shift would move the centroid by 0.5 mm per axis. The
// box filter biases an SDF by about Var * Laplacian / 2 = 0.25 mm^2 * (2/R) / 2 ~ 0.01 mm and
// interpolation over 2 mm edges adds <= 4/(8(R-2)) ~ 0.023 mm; 0.06 mm covers both.
TEST(Isosurface, ExtractKeepsTheInputFrame) {
  const float radius = 20;
  const Volume sphere = makeSphereVolume({64, 64, 64}, {1, 1, 1}, radius);
  const glm::vec3 c = boxCentreMm(sphere);
  const Mesh m = extractIsosurface(sphere, {0.0f, 32}, 2);
  ASSERT_GT(m.triangleCount(), 1000u);
  glm::dvec3 centroid(0.0);
  double worst = 0;
  for (const glm::vec3& p : m.positionsMm) {
    centroid += glm::dvec3(p);
    worst = std::max(worst, std::fabs(double(glm::length(p - c)) - radius));
  }
  centroid /= double(m.positionsMm.size());
  EXPECT_NEAR(glm::length(centroid - glm::dvec3(c)), 0.0, 0.02);
  EXPECT_LE(worst, 0.06);
  EXPECT_EQ(openOrMisorientedEdges(m), 0);
}

TEST(Isosurface, ProgressAndCancel) {
  const Volume sphere = makeSphereVolume({40, 40, 60}, {1, 1, 1}, 15);
  Progress p;
  const Mesh m = extractIsosurface(sphere, {0.0f, 60}, 2, &p);
  EXPECT_GT(m.triangleCount(), 0u);
  EXPECT_DOUBLE_EQ(p.fraction.load(), 1.0);
  Progress stop;
  stop.cancel = true;
  const Mesh none = extractIsosurface(sphere, {0.0f, 60}, 2, &stop);
  EXPECT_EQ(none.triangleCount(), 0u);
  EXPECT_TRUE(none.positionsMm.empty());
  EXPECT_EQ(marchingCubes(sphere, 0.0f, 1, &stop).triangleCount(), 0u);
}

// ---- ch2: a report, not a timing assert ---------------------------------------------------

// Median wall and process-CPU milliseconds. The machine is shared, so for 1 thread the CPU time
// is the better estimate of the unloaded wall time.
struct Timing {
  double wallMs = 0, cpuMs = 0;
};
double cpuNowMs() {
  timespec ts;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}
template <typename F>
Timing median(int runs, F&& f) {
  std::vector<double> wall, cpu;
  for (int r = 0; r < runs; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = cpuNowMs();
    f();
    cpu.push_back(cpuNowMs() - c0);
    wall.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(wall.begin(), wall.end());
  std::sort(cpu.begin(), cpu.end());
  return {wall[runs / 2], cpu[runs / 2]};
}

// An n^3 trilinear resample spanning the outer voxel centres, like the VTK comparison
// (the picker itself uses downsample's integer box filter).
Volume resampleCube(const Sampler& s, int n) {
  const glm::vec3 d(s.volume().dims());
  VolumeGeometry g;
  g.dims = glm::ivec3(n);
  g.spacingMm = glm::dvec3(glm::vec3(s.spacingMm()) * (d - 1.0f) / float(n - 1));
  std::vector<float> v;
  v.reserve(size_t(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) v.push_back(s.value(glm::vec3(i, j, k) * (d - 1.0f) / float(n - 1)));
  return Volume::fromFloats(g, v, "resampled");
}

// Prints medians; asserts only behaviour (closed away from the grid border, identical for 1
// and N threads).
TEST(Isosurface, Ch2TimingReport) {
  const std::filesystem::path file = resolveAlias("ch2");
  if (!std::filesystem::exists(file)) GTEST_SKIP() << file << " missing (Debian package mricron-data)";
  auto loaded = readVolume(file);
  ASSERT_TRUE(loaded.ok()) << loaded.error().message();
  const auto ch2 = std::make_shared<const Volume>(std::move(*loaded));
  const int n = defaultThreadCount();
  // Grey matter peaks near 88 and white matter near 114 in ch2's histogram: 100 is the boundary.
  const float wmGm = 100.0f;
  for (int resolution : {64, 128}) {
    const Volume grid = downsample(*ch2, resolution, 0);
    const Timing ds1 = median(7, [&] { downsample(*ch2, resolution, 1); });
    const Timing ds = median(7, [&] { downsample(*ch2, resolution, 0); });
    Mesh m1, m;
    const Timing mc1 = median(15, [&] { m1 = marchingCubes(grid, wmGm, 1); });
    const Timing mc = median(15, [&] { m = marchingCubes(grid, wmGm, 0); });
    EXPECT_TRUE(identical(m1, m));
    EXPECT_EQ(openOrMisorientedEdges(m, glm::vec3(grid.dims() - 1) * glm::vec3(grid.spacingMm())), 0);
    std::printf(
        "ch2 picker path: resolution %d -> %dx%dx%d box grid, iso %.0f: %zu triangles, "
        "%zu vertices\n  downsample     1 thread %6.2f ms wall %6.2f ms cpu | %d threads "
        "%6.2f ms wall %6.2f ms cpu\n  marching cubes 1 thread %6.2f ms wall %6.2f ms cpu | "
        "%d threads %6.2f ms wall %6.2f ms cpu\n",
        resolution, grid.dims().x, grid.dims().y, grid.dims().z, wmGm, m.triangleCount(), m.positionsMm.size(),
        ds1.wallMs, ds1.cpuMs, n, ds.wallMs, ds.cpuMs, mc1.wallMs, mc1.cpuMs, n, mc.wallMs, mc.cpuMs);
  }
  const Sampler sampler(ch2, 0);
  for (int size : {64, 128}) {
    const Volume cube = resampleCube(sampler, size);
    for (float iso : {wmGm, 60.0f}) {
      Mesh m1, m;
      const Timing mc1 = median(15, [&] { m1 = marchingCubes(cube, iso, 1); });
      const Timing mc = median(15, [&] { m = marchingCubes(cube, iso, 0); });
      EXPECT_TRUE(identical(m1, m));
      std::printf(
          "ch2 trilinear %d^3, iso %.0f: %zu triangles\n  marching cubes 1 thread %6.2f ms "
          "wall %6.2f ms cpu | %d threads %6.2f ms wall %6.2f ms cpu\n",
          size, iso, m.triangleCount(), mc1.wallMs, mc1.cpuMs, n, mc.wallMs, mc.cpuMs);
    }
  }
}

}  // namespace
}  // namespace seed
