// SPDX-License-Identifier: MIT
#include "engine/render/isosurface.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstring>
#include <memory>
#include <type_traits>
#include <utility>

#include "engine/base/check.h"
#include "engine/base/parallel.h"

namespace seed {
namespace {

// ---- The 256-case table, derived from the cube's faces ------------------------------------
// Corner c sits at (c & 1, c >> 1 & 1, c >> 2 & 1). Cube edges: 0-3 run along x at
// (y, z) = (e & 1, e >> 1); 4-7 along y at (x, z); 8-11 along z at (x, y).
// On every face, walked counter-clockwise seen from outside, each crossing from a corner below
// the iso value to one above ("exit") is joined to the preceding crossing from above to below
// ("entry"). The choice depends only on the face's four corners, so the two cells sharing a
// face produce the same segment, in opposite directions: the mesh is closed and oriented.

glm::ivec3 cornerCoord(int c) { return {c & 1, (c >> 1) & 1, (c >> 2) & 1}; }

int edgeBetween(int a, int b) {
  const glm::ivec3 p = cornerCoord(a & b);  // the lower corner
  switch (a ^ b) {
    case 1:
      return p.y + 2 * p.z;
    case 2:
      return 4 + p.x + 2 * p.z;
    default:
      return 8 + p.x + 2 * p.y;
  }
}

struct CaseTable {
  std::array<uint16_t, 257> start{};  // case c's triangles: edges[start[c], start[c + 1])
  std::vector<uint8_t> edges;         // three cube edges per triangle, in winding order
  std::array<uint8_t, 256> triangles{};
};

CaseTable buildCaseTable() {
  int faces[6][4];
  int edgeFaces[12] = {};                                     // bit f set: the edge lies on face f
  const int square[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};  // CCW seen from +a
  for (int a = 0; a < 3; ++a)
    for (int s = 0; s < 2; ++s) {
      const int f = 2 * a + s, b = (a + 1) % 3, c = (a + 2) % 3;
      for (int k = 0; k < 4; ++k) {
        const int q = s == 1 ? k : (4 - k) & 3;  // the -a face walks the square backwards
        glm::ivec3 p;
        p[a] = s;
        p[b] = square[q][0];
        p[c] = square[q][1];
        faces[f][k] = p.x + 2 * p.y + 4 * p.z;
      }
      for (int k = 0; k < 4; ++k) edgeFaces[edgeBetween(faces[f][k], faces[f][(k + 1) & 3])] |= 1 << f;
    }

  CaseTable table;
  for (int cs = 0; cs < 256; ++cs) {
    auto below = [cs](int corner) { return (cs >> corner) & 1; };
    int next[12];
    std::fill(next, next + 12, -1);
    for (int f = 0; f < 6; ++f) {
      int type[4], edge[4];
      for (int k = 0; k < 4; ++k) {
        const int a = faces[f][k], b = faces[f][(k + 1) & 3];
        edge[k] = edgeBetween(a, b);
        type[k] = below(a) == below(b) ? 0 : (below(a) ? 1 : -1);
      }
      for (int k = 0; k < 4; ++k) {
        if (type[k] != 1) continue;
        for (int back = 1; back < 4; ++back) {
          const int m = (k - back) & 3;
          if (type[m] == -1) {
            next[edge[k]] = edge[m];
            break;
          }
        }
      }
    }
    table.start[cs] = uint16_t(table.edges.size());
    bool used[12] = {};
    for (int e0 = 0; e0 < 12; ++e0) {
      if (next[e0] < 0 || used[e0]) continue;
      std::vector<int> loop;
      for (int e = e0; !used[e]; e = next[e]) {
        SEED_CHECK_GE(next[e], 0);
        used[e] = true;
        loop.push_back(e);
      }
      SEED_CHECK_EQ(next[loop.back()], e0);
      // Fan from the apex whose diagonals join no two vertices of a common face: such a
      // diagonal belongs to this cell alone, so no edge ever gets more than two triangles.
      const int n = int(loop.size());
      int bestApex = 0, bestBad = INT_MAX;
      for (int apex = 0; apex < n; ++apex) {
        int bad = 0;
        for (int j = 2; j <= n - 2; ++j) bad += (edgeFaces[loop[apex]] & edgeFaces[loop[(apex + j) % n]]) != 0;
        if (bad < bestBad) bestBad = bad, bestApex = apex;
      }
      SEED_CHECK_EQ(bestBad, 0);
      for (int j = 1; j + 1 < n; ++j)
        for (int e : {loop[bestApex], loop[(bestApex + j) % n], loop[(bestApex + j + 1) % n]})
          table.edges.push_back(uint8_t(e));
    }
  }
  table.start[256] = uint16_t(table.edges.size());
  for (int cs = 0; cs < 256; ++cs) table.triangles[cs] = uint8_t((table.start[cs + 1] - table.start[cs]) / 3);
  return table;
}

const CaseTable& caseTable() {
  static const CaseTable table = buildCaseTable();
  return table;
}

// ---- Slabs ------------------------------------------------------------------------------
// The grid's cell layers are cut into slabs of a fixed thickness (never the thread count).
// Pass 1 counts each slab's vertices and triangles, pass 2 writes them straight into the mesh.
// A slab owns the vertices of its bottom plane and its interior; its top plane's vertices
// belong to the next slab, which numbers that plane first and in the same order, so both slabs
// can name them without talking to each other.

constexpr int kSlabLayers = 8;

class Grid {
 public:
  Grid(const float* v, glm::ivec3 dims, glm::vec3 spacing) : v_(v), d_(dims), s_(spacing) {
    for (int a = 0; a < 3; ++a) {
      inv_[a] = 1.0f / spacing[a];
      invTwo_[a] = 0.5f / spacing[a];
    }
    stride_ = {1, d_.x, int64_t(d_.x) * d_.y};
  }
  float operator[](int64_t idx) const { return v_[idx]; }
  glm::ivec3 dims() const { return d_; }
  glm::vec3 spacing() const { return s_; }
  // Central differences, one-sided at borders, zero across a single voxel; value per mm.
  glm::vec3 gradient(int i, int j, int k, int64_t idx) const {
    if (i > 0 && j > 0 && k > 0 && i < d_.x - 1 && j < d_.y - 1 && k < d_.z - 1)
      return {(v_[idx + 1] - v_[idx - 1]) * invTwo_.x, (v_[idx + stride_[1]] - v_[idx - stride_[1]]) * invTwo_.y,
              (v_[idx + stride_[2]] - v_[idx - stride_[2]]) * invTwo_.z};
    return {diff(idx, i, 0), diff(idx, j, 1), diff(idx, k, 2)};
  }

 private:
  float diff(int64_t idx, int at, int a) const {
    const int64_t s = stride_[a];
    if (at > 0 && at < d_[a] - 1) return (v_[idx + s] - v_[idx - s]) * invTwo_[a];
    if (d_[a] == 1) return 0.0f;
    return at == 0 ? (v_[idx + s] - v_[idx]) * inv_[a] : (v_[idx] - v_[idx - s]) * inv_[a];
  }
  const float* v_;
  glm::ivec3 d_;
  glm::vec3 s_, inv_, invTwo_;
  std::array<int64_t, 3> stride_;
};

struct Slab {
  int z0 = 0, z1 = 0;    // cell layers [z0, z1)
  bool ownsTop = false;  // only the last slab owns its top plane
};

int64_t planeCrossings(const uint8_t* below, int nx, int ny) {
  int64_t n = 0;
  for (int j = 0; j < ny; ++j) {
    const uint8_t* row = below + int64_t(j) * nx;
    for (int i = 0; i + 1 < nx; ++i) n += row[i] != row[i + 1];
    if (j + 1 < ny)
      for (int i = 0; i < nx; ++i) n += row[i] != row[i + nx];
  }
  return n;
}

// Pass 1: own vertex and triangle counts; stores every cell's case.
void countSlab(const uint8_t* below, glm::ivec3 d, const Slab& slab, const CaseTable& table, uint8_t* cases,
               int64_t& vertices, int64_t& triangles) {
  const int nx = d.x, ny = d.y;
  const int64_t plane = int64_t(nx) * ny, cellPlane = int64_t(nx - 1) * (ny - 1);
  vertices = 0;
  triangles = 0;
  for (int z = slab.z0; z < slab.z1; ++z) {
    const uint8_t* a = below + z * plane;
    const uint8_t* b = a + plane;
    vertices += planeCrossings(a, nx, ny);
    for (int64_t p = 0; p < plane; ++p) vertices += a[p] != b[p];
    uint8_t* out = cases + z * cellPlane;
    for (int j = 0; j + 1 < ny; ++j) {
      const uint8_t *a0 = a + int64_t(j) * nx, *a1 = a0 + nx, *b0 = b + int64_t(j) * nx, *b1 = b0 + nx;
      int lo = a0[0] | a1[0] << 2 | b0[0] << 4 | b1[0] << 6;
      for (int i = 0; i + 1 < nx; ++i) {
        const int hi = a0[i + 1] << 1 | a1[i + 1] << 3 | b0[i + 1] << 5 | b1[i + 1] << 7;
        const int cs = lo | hi;
        *out++ = uint8_t(cs);
        triangles += table.triangles[cs];
        lo = hi >> 1;
      }
    }
  }
  if (slab.ownsTop) vertices += planeCrossings(below + slab.z1 * plane, nx, ny);
}

// Pass 2: writes the slab's vertices from id `firstId` and its triangles at `indices`.
class SlabWriter {
 public:
  SlabWriter(const Grid& grid, float iso, const uint8_t* below, const uint8_t* cases, Mesh& mesh)
      : g_(grid), iso_(iso), below_(below), cases_(cases), mesh_(mesh) {
    const glm::ivec3 d = grid.dims();
    nx_ = d.x;
    ny_ = d.y;
    plane_ = int64_t(nx_) * ny_;
    for (int b = 0; b < 2; ++b) {
      xIds_[b].resize(size_t(nx_ - 1) * ny_);
      yIds_[b].resize(size_t(nx_) * (ny_ - 1));
    }
    zIds_.resize(size_t(plane_));
  }

  void run(const Slab& slab, uint32_t firstId, uint32_t nextSlabId, uint32_t* indices) {
    nextId_ = firstId;
    out_ = indices;
    assignPlane(slab.z0, xIds_[0], yIds_[0], nullptr);
    for (int z = slab.z0; z < slab.z1; ++z) {
      assignZEdges(z);
      uint32_t foreign = nextSlabId;
      assignPlane(z + 1, xIds_[1], yIds_[1], z + 1 < slab.z1 || slab.ownsTop ? nullptr : &foreign);
      emitCells(z);
      std::swap(xIds_[0], xIds_[1]);
      std::swap(yIds_[0], yIds_[1]);
    }
  }
  uint32_t endId() const { return nextId_; }
  const uint32_t* endIndex() const { return out_; }

 private:
  uint32_t addVertex(int axis, int i, int j, int k) {
    const int64_t i0 = (int64_t(k) * ny_ + j) * nx_ + i;
    const int64_t i1 = i0 + (axis == 0 ? 1 : axis == 1 ? nx_ : plane_);
    const float v0 = g_[i0], v1 = g_[i1];
    const float t = (iso_ - v0) / (v1 - v0);  // classes differ, so v1 != v0
    glm::vec3 pos{float(i), float(j), float(k)};
    pos[axis] += t;
    glm::ivec3 p1(i, j, k);
    p1[axis] += 1;
    const glm::vec3 g0 = g_.gradient(i, j, k, i0), g1 = g_.gradient(p1.x, p1.y, p1.z, i1);
    const glm::vec3 grad = g0 + t * (g1 - g0);
    const float len2 = glm::dot(grad, grad);
    glm::vec3 n(0.0f);
    if (len2 > 1e-30f && len2 < 1e30f) {
      n = grad * (-1.0f / std::sqrt(len2));
    } else {
      n[axis] = v0 < v1 ? -1.0f : 1.0f;  // toward the lower corner
    }
    const uint32_t id = nextId_++;
    mesh_.positionsMm[id] = pos * g_.spacing();
    mesh_.normals[id] = n;
    return id;
  }

  // x-edges then y-edges, row by row: the order the next slab numbers its bottom plane in.
  // foreign == nullptr: create the vertices; else name them foreign, foreign + 1, ...
  void assignPlane(int z, std::vector<uint32_t>& xIds, std::vector<uint32_t>& yIds, uint32_t* foreign) {
    const uint8_t* below = below_ + z * plane_;
    auto id = [&](int axis, int i, int j) { return foreign ? (*foreign)++ : addVertex(axis, i, j, z); };
    for (int j = 0; j < ny_; ++j) {
      const uint8_t* row = below + int64_t(j) * nx_;
      for (int i = 0; i + 1 < nx_; ++i)
        if (row[i] != row[i + 1]) xIds[size_t(j) * (nx_ - 1) + i] = id(0, i, j);
      if (j + 1 == ny_) break;
      for (int i = 0; i < nx_; ++i)
        if (row[i] != row[i + nx_]) yIds[size_t(j) * nx_ + i] = id(1, i, j);
    }
  }

  void assignZEdges(int z) {
    const uint8_t* a = below_ + z * plane_;
    const uint8_t* b = a + plane_;
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const int64_t p = int64_t(j) * nx_ + i;
        if (a[p] != b[p]) zIds_[p] = addVertex(2, i, j, z);
      }
  }

  void emitCells(int z) {
    const CaseTable& table = caseTable();
    const int64_t xr = nx_ - 1;
    const uint8_t* cs = cases_ + int64_t(z) * (nx_ - 1) * (ny_ - 1);
    for (int j = 0; j + 1 < ny_; ++j) {
      // Cube edge e of cell i is row[e][i] (see the edge numbering at the top).
      const uint32_t* xa = xIds_[0].data() + j * xr;
      const uint32_t* xb = xIds_[1].data() + j * xr;
      const uint32_t* ya = yIds_[0].data() + int64_t(j) * nx_;
      const uint32_t* yb = yIds_[1].data() + int64_t(j) * nx_;
      const uint32_t* zs = zIds_.data() + int64_t(j) * nx_;
      const uint32_t* row[12] = {xa, xa + xr, xb, xb + xr, ya, ya + 1, yb, yb + 1, zs, zs + 1, zs + nx_, zs + nx_ + 1};
      for (int i = 0; i + 1 < nx_; ++i) {
        const int c = *cs++;
        if (c == 0 || c == 255) continue;
        for (int e = table.start[c]; e < table.start[c + 1]; ++e) *out_++ = row[table.edges[e]][i];
      }
    }
  }

  const Grid& g_;
  float iso_;
  const uint8_t* below_;
  const uint8_t* cases_;
  Mesh& mesh_;
  int nx_ = 0, ny_ = 0;
  int64_t plane_ = 0;
  uint32_t nextId_ = 0;
  uint32_t* out_ = nullptr;
  std::vector<uint32_t> xIds_[2], yIds_[2], zIds_;
};

void reportMonotonic(Progress* progress, double f) {
  if (!progress) return;
  double cur = progress->fraction.load(std::memory_order_relaxed);
  while (cur < f && !progress->fraction.compare_exchange_weak(cur, f, std::memory_order_relaxed)) {
  }
}

Mesh marchingCubesImpl(const Volume& volume, float iso, int threads, Progress* progress, double progressFrom,
                       double progressTo) {
  Mesh mesh;
  const glm::ivec3 d = volume.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2 || !std::isfinite(iso)) return mesh;
  std::vector<float> converted;
  const float* values;
  if (volume.type() == ScalarType::F32 && volume.nonFiniteCount() == 0) {
    values = reinterpret_cast<const float*>(volume.bytes().data());
  } else {
    converted = volume.toFloats();
    values = converted.data();
  }
  const Grid grid(values, d, glm::vec3(volume.spacingMm()));
  const CaseTable& table = caseTable();  // built once, before the threads need it

  const int64_t plane = int64_t(d.x) * d.y;
  // Every byte is written before it is read: skip the zero fill.
  const std::unique_ptr<uint8_t[]> below(new uint8_t[size_t(plane) * d.z]);
  const std::unique_ptr<uint8_t[]> cases(new uint8_t[size_t(d.x - 1) * (d.y - 1) * (d.z - 1)]);
  const int layers = d.z - 1;
  const int slabCount = (layers + kSlabLayers - 1) / kSlabLayers;
  std::vector<Slab> slabs(slabCount);
  for (int s = 0; s < slabCount; ++s)
    slabs[s] = {s * kSlabLayers, std::min(layers, (s + 1) * kSlabLayers), s + 1 == slabCount};

  parallelFor(d.z, threads, kSlabLayers, [&](int64_t k0, int64_t k1) {
    for (int64_t p = k0 * plane; p < k1 * plane; ++p) below[p] = values[p] < iso ? 1 : 0;
  });
  std::vector<int64_t> vertexCount(slabCount), triangleCount(slabCount);
  parallelFor(slabCount, threads, 1, [&](int64_t s0, int64_t s1) {
    for (int64_t s = s0; s < s1; ++s)
      countSlab(below.get(), d, slabs[s], table, cases.get(), vertexCount[s], triangleCount[s]);
  });
  std::vector<int64_t> vertexStart(slabCount + 1, 0), triangleStart(slabCount + 1, 0);
  for (int s = 0; s < slabCount; ++s) {
    vertexStart[s + 1] = vertexStart[s] + vertexCount[s];
    triangleStart[s + 1] = triangleStart[s] + triangleCount[s];
  }
  SEED_CHECK_LT(vertexStart[slabCount], int64_t(UINT32_MAX));
  if (cancelled(progress)) return mesh;
  reportMonotonic(progress, progressFrom + 0.2 * (progressTo - progressFrom));
  mesh.positionsMm.resize(size_t(vertexStart[slabCount]));
  mesh.normals.resize(size_t(vertexStart[slabCount]));
  mesh.indices.resize(size_t(3 * triangleStart[slabCount]));

  std::atomic<int> done{0};
  parallelFor(slabCount, threads, 1, [&](int64_t s0, int64_t s1) {
    for (int64_t s = s0; s < s1; ++s) {
      if (cancelled(progress)) return;
      SlabWriter writer(grid, iso, below.get(), cases.get(), mesh);
      uint32_t* first = mesh.indices.data() + 3 * triangleStart[s];
      writer.run(slabs[s], uint32_t(vertexStart[s]), uint32_t(vertexStart[s + 1]), first);
      SEED_CHECK_EQ(writer.endId(), uint32_t(vertexStart[s + 1]));
      SEED_CHECK_EQ(writer.endIndex() - first, 3 * (triangleStart[s + 1] - triangleStart[s]));
      const int n = done.fetch_add(1) + 1;
      reportMonotonic(progress, progressFrom + (progressTo - progressFrom) * (0.2 + 0.8 * n / slabCount));
    }
  });
  if (cancelled(progress)) return {};
  return mesh;
}

// ---- Downsampling -------------------------------------------------------------------------

template <typename T>
void boxFilterSlices(const Volume& in, glm::ivec3 f, glm::ivec3 outDims, std::vector<float>& out, int threads) {
  const glm::ivec3 d = in.dims();
  const T* src = reinterpret_cast<const T*>(in.bytes().data());
  const float fallback = float(in.minValue());
  const size_t outPlane = size_t(outDims.x) * outDims.y;
  parallelFor(outDims.z, threads, 1, [&](int64_t k0, int64_t k1) {
    std::vector<double> sum(outPlane);
    std::vector<int32_t> count(outPlane);
    for (int64_t K = k0; K < k1; ++K) {
      std::fill(sum.begin(), sum.end(), 0.0);
      std::fill(count.begin(), count.end(), 0);
      const int zEnd = std::min(d.z, int(K + 1) * f.z);
      for (int z = int(K) * f.z; z < zEnd; ++z)
        for (int y = 0; y < d.y; ++y) {
          const T* row = src + (int64_t(z) * d.y + y) * d.x;
          const size_t outRow = size_t(y / f.y) * outDims.x;
          for (int I = 0; I < outDims.x; ++I) {
            double s = 0;
            int c = 0;
            const int xEnd = std::min(d.x, (I + 1) * f.x);
            for (int x = I * f.x; x < xEnd; ++x) {
              const double v = double(row[x]);
              if constexpr (std::is_floating_point_v<T>) {
                if (!std::isfinite(v)) continue;
              }
              s += v;
              ++c;
            }
            sum[outRow + I] += s;
            count[outRow + I] += c;
          }
        }
      float* dst = out.data() + K * outPlane;
      for (size_t p = 0; p < outPlane; ++p) dst[p] = count[p] > 0 ? float(sum[p] / count[p]) : fallback;
    }
  });
}

}  // namespace

glm::ivec3 downsampleFactors(const VolumeGeometry& geometry, int resolution) {
  SEED_CHECK_GE(resolution, 4);
  const glm::ivec3 d = geometry.dims;
  const int longest = std::max({d.x, d.y, d.z});
  const int f = std::max(1, int(std::lround(double(longest) / resolution)));
  return glm::min(glm::ivec3(f), d);
}

Volume downsample(const Volume& volume, int resolution, int threads) {
  const VolumeGeometry& in = volume.geometry();
  const glm::ivec3 f = downsampleFactors(in, resolution);
  VolumeGeometry g = in;
  g.dims = (in.dims + f - 1) / f;
  for (int a = 0; a < 3; ++a) {
    g.spacingMm[a] = in.spacingMm[a] * f[a];
    g.originMm += in.direction[a] * (0.5 * (f[a] - 1) * in.spacingMm[a]);
  }
  std::vector<float> values(size_t(g.voxelCount()));
  switch (volume.type()) {
    case ScalarType::U8:
      boxFilterSlices<uint8_t>(volume, f, g.dims, values, threads);
      break;
    case ScalarType::I16:
      boxFilterSlices<int16_t>(volume, f, g.dims, values, threads);
      break;
    case ScalarType::U16:
      boxFilterSlices<uint16_t>(volume, f, g.dims, values, threads);
      break;
    case ScalarType::F32:
      boxFilterSlices<float>(volume, f, g.dims, values, threads);
      break;
  }
  return Volume::fromFloats(g, values, volume.name());
}

Mesh marchingCubes(const Volume& grid, float isoValue, int threads, Progress* progress) {
  return marchingCubesImpl(grid, isoValue, threads, progress, 0.0, 1.0);
}

Mesh extractIsosurface(const Volume& volume, const IsosurfaceSettings& settings, int threads, Progress* progress) {
  if (cancelled(progress)) return {};
  const glm::ivec3 f = downsampleFactors(volume.geometry(), settings.resolution);
  const Volume grid = downsample(volume, settings.resolution, threads);
  reportMonotonic(progress, 0.5);
  Mesh mesh = marchingCubesImpl(grid, settings.isoValue, threads, progress, 0.5, 1.0);
  // Grid voxel p is the centre of input block p: (p * f + (f - 1) / 2) input voxels.
  const glm::vec3 offsetMm = 0.5f * glm::vec3(f - 1) * glm::vec3(volume.spacingMm());
  for (glm::vec3& p : mesh.positionsMm) p += offsetMm;
  return mesh;
}

}  // namespace seed
