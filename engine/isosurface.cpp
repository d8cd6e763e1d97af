// SPDX-License-Identifier: MIT
#include "engine/isosurface.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <climits>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>

#include "engine/check.h"
#include "engine/parallel.h"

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
    case 1: return p.y + 2 * p.z;
    case 2: return 4 + p.x + 2 * p.z;
    default: return 8 + p.x + 2 * p.y;
  }
}

struct CaseTable {
  std::array<uint16_t, 257> start{};  // case c's triangles: edges[start[c], start[c + 1])
  std::vector<uint8_t> edges;         // three cube edges per triangle, in winding order
};

CaseTable buildCaseTable() {
  int faces[6][4];
  int edgeFaces[12] = {};  // bit f set: the edge lies on face f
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
        for (int j = 2; j <= n - 2; ++j)
          bad += (edgeFaces[loop[apex]] & edgeFaces[loop[(apex + j) % n]]) != 0;
        if (bad < bestBad) bestBad = bad, bestApex = apex;
      }
      SEED_CHECK_EQ(bestBad, 0);
      for (int j = 1; j + 1 < n; ++j)
        for (int e : {loop[bestApex], loop[(bestApex + j) % n], loop[(bestApex + j + 1) % n]})
          table.edges.push_back(uint8_t(e));
    }
  }
  table.start[256] = uint16_t(table.edges.size());
  return table;
}

const CaseTable& caseTable() {
  static const CaseTable table = buildCaseTable();
  return table;
}

// ---- Slabs ------------------------------------------------------------------------------
// The grid's cell layers are cut into slabs of a fixed thickness (never the thread count), each
// meshed on its own: a slab owns the vertices on its bottom plane and inside, and refers to its
// top plane's vertices by their rank in the next slab, which numbers that plane first.

constexpr int kSlabLayers = 8;
constexpr uint32_t kForeign = 0x80000000u;

struct SlabMesh {
  std::vector<glm::vec3> positions, normals;
  std::vector<uint32_t> indices;  // local ids; kForeign | rank for the next slab's vertices
};

class Grid {
 public:
  Grid(const float* v, glm::ivec3 dims, glm::vec3 spacing) : v_(v), d_(dims), s_(spacing) {}
  float at(int i, int j, int k) const { return v_[(int64_t(k) * d_.y + j) * d_.x + i]; }
  const float* plane(int k) const { return v_ + int64_t(k) * d_.y * d_.x; }
  glm::ivec3 dims() const { return d_; }
  glm::vec3 spacing() const { return s_; }
  // Central differences, one-sided at borders, in value per mm (as the Sampler).
  glm::vec3 gradient(int i, int j, int k) const {
    glm::vec3 g;
    const int p[3] = {i, j, k};
    for (int a = 0; a < 3; ++a) {
      const int n = d_[a];
      if (n == 1) { g[a] = 0.0f; continue; }
      int lo[3] = {i, j, k}, hi[3] = {i, j, k};
      lo[a] = std::max(0, p[a] - 1);
      hi[a] = std::min(n - 1, p[a] + 1);
      g[a] = (at(hi[0], hi[1], hi[2]) - at(lo[0], lo[1], lo[2])) / (float(hi[a] - lo[a]) * s_[a]);
    }
    return g;
  }

 private:
  const float* v_;
  glm::ivec3 d_;
  glm::vec3 s_;
};

class SlabMesher {
 public:
  SlabMesher(const Grid& grid, float iso, SlabMesh& out) : g_(grid), iso_(iso), out_(out) {
    const glm::ivec3 d = grid.dims();
    nx_ = d.x;
    ny_ = d.y;
    for (int b = 0; b < 2; ++b) {
      below_[b].resize(size_t(nx_) * ny_);
      xIds_[b].resize(size_t(nx_ - 1) * ny_);
      yIds_[b].resize(size_t(nx_) * (ny_ - 1));
    }
    zIds_.resize(size_t(nx_) * ny_);
  }

  // Cell layers [z0, z1); the top plane z1 is owned here only when ownTop.
  void run(int z0, int z1, bool ownTop) {
    classify(z0, below_[0]);
    assignPlane(z0, below_[0], xIds_[0], yIds_[0], true);
    for (int z = z0; z < z1; ++z) {
      classify(z + 1, below_[1]);
      assignZEdges(z);
      assignPlane(z + 1, below_[1], xIds_[1], yIds_[1], z + 1 < z1 || ownTop);
      emitCells();
      std::swap(below_[0], below_[1]);
      std::swap(xIds_[0], xIds_[1]);
      std::swap(yIds_[0], yIds_[1]);
    }
  }

 private:
  void classify(int z, std::vector<uint8_t>& below) const {
    const float* v = g_.plane(z);
    const size_t n = below.size();
    for (size_t i = 0; i < n; ++i) below[i] = v[i] < iso_ ? 1 : 0;
  }

  uint32_t addVertex(int axis, int i, int j, int k) {
    glm::ivec3 p0(i, j, k), p1 = p0;
    p1[axis] += 1;
    const float v0 = g_.at(p0.x, p0.y, p0.z), v1 = g_.at(p1.x, p1.y, p1.z);
    const float t = (iso_ - v0) / (v1 - v0);  // classes differ, so v1 != v0
    glm::vec3 pos(p0);
    pos[axis] += t;
    const glm::vec3 g0 = g_.gradient(p0.x, p0.y, p0.z), g1 = g_.gradient(p1.x, p1.y, p1.z);
    const glm::vec3 grad = g0 + t * (g1 - g0);
    const float len = std::sqrt(glm::dot(grad, grad));
    glm::vec3 n(0.0f);
    if (len > 1e-30f && std::isfinite(len)) {
      n = -grad / len;
    } else {
      n[axis] = v0 < v1 ? -1.0f : 1.0f;  // toward the lower corner
    }
    out_.positions.push_back(pos * g_.spacing());
    out_.normals.push_back(n);
    return ownCount_++;
  }

  // x-edges then y-edges, row by row: the order the next slab numbers its bottom plane in.
  void assignPlane(int z, const std::vector<uint8_t>& below, std::vector<uint32_t>& xIds,
                   std::vector<uint32_t>& yIds, bool own) {
    uint32_t rank = 0;
    auto id = [&](int axis, int i, int j) { return own ? addVertex(axis, i, j, z) : (kForeign | rank++); };
    for (int j = 0; j < ny_; ++j) {
      const uint8_t* row = below.data() + size_t(j) * nx_;
      for (int i = 0; i + 1 < nx_; ++i)
        if (row[i] != row[i + 1]) xIds[size_t(j) * (nx_ - 1) + i] = id(0, i, j);
    }
    for (int j = 0; j + 1 < ny_; ++j) {
      const uint8_t* row = below.data() + size_t(j) * nx_;
      for (int i = 0; i < nx_; ++i)
        if (row[i] != row[i + nx_]) yIds[size_t(j) * nx_ + i] = id(1, i, j);
    }
  }

  void assignZEdges(int z) {
    const uint8_t* a = below_[0].data();
    const uint8_t* b = below_[1].data();
    for (int j = 0; j < ny_; ++j)
      for (int i = 0; i < nx_; ++i) {
        const size_t idx = size_t(j) * nx_ + i;
        if (a[idx] != b[idx]) zIds_[idx] = addVertex(2, i, j, z);
      }
  }

  void emitCells() {
    const CaseTable& table = caseTable();
    const uint8_t* a = below_[0].data();
    const uint8_t* b = below_[1].data();
    const uint32_t* xa = xIds_[0].data();
    const uint32_t* xb = xIds_[1].data();
    const uint32_t* ya = yIds_[0].data();
    const uint32_t* yb = yIds_[1].data();
    const size_t nx = size_t(nx_), xr = nx - 1;
    for (int j = 0; j + 1 < ny_; ++j) {
      for (int i = 0; i + 1 < nx_; ++i) {
        const size_t idx = size_t(j) * nx + i;
        const int cs = a[idx] | a[idx + 1] << 1 | a[idx + nx] << 2 | a[idx + nx + 1] << 3 |
                       b[idx] << 4 | b[idx + 1] << 5 | b[idx + nx] << 6 | b[idx + nx + 1] << 7;
        if (cs == 0 || cs == 255) continue;
        const size_t xj = size_t(j) * xr + i;
        const uint32_t ids[12] = {xa[xj],          xa[xj + xr],    xb[xj],      xb[xj + xr],
                                  ya[idx],         ya[idx + 1],    yb[idx],     yb[idx + 1],
                                  zIds_[idx],      zIds_[idx + 1], zIds_[idx + nx],
                                  zIds_[idx + nx + 1]};
        for (int e = table.start[cs]; e < table.start[cs + 1]; ++e)
          out_.indices.push_back(ids[table.edges[e]]);
      }
    }
  }

  const Grid& g_;
  float iso_;
  SlabMesh& out_;
  int nx_ = 0, ny_ = 0;
  uint32_t ownCount_ = 0;
  std::vector<uint8_t> below_[2];
  std::vector<uint32_t> xIds_[2], yIds_[2], zIds_;
};

void reportMonotonic(Progress* progress, double f) {
  if (!progress) return;
  double cur = progress->fraction.load(std::memory_order_relaxed);
  while (cur < f && !progress->fraction.compare_exchange_weak(cur, f, std::memory_order_relaxed)) {
  }
}

Mesh marchingCubesImpl(const Volume& grid, float iso, int threads, Progress* progress,
                       double progressFrom, double progressTo) {
  Mesh mesh;
  const glm::ivec3 d = grid.dims();
  if (d.x < 2 || d.y < 2 || d.z < 2 || !std::isfinite(iso)) return mesh;
  std::vector<float> converted;
  const float* values;
  if (grid.type() == ScalarType::F32 && grid.nonFiniteCount() == 0) {
    values = reinterpret_cast<const float*>(grid.bytes().data());
  } else {
    converted = grid.toFloats();
    values = converted.data();
  }
  const Grid g(values, d, glm::vec3(grid.spacingMm()));
  caseTable();  // built once, before the threads need it

  const int layers = d.z - 1;
  const int slabs = (layers + kSlabLayers - 1) / kSlabLayers;
  std::vector<SlabMesh> parts(slabs);
  std::atomic<int> done{0};
  parallelFor(slabs, threads, 1, [&](int64_t s0, int64_t s1) {
    for (int64_t s = s0; s < s1; ++s) {
      if (cancelled(progress)) return;
      const int z0 = int(s) * kSlabLayers, z1 = std::min(layers, z0 + kSlabLayers);
      SlabMesher(g, iso, parts[s]).run(z0, z1, s + 1 == slabs);
      const int n = done.fetch_add(1) + 1;
      reportMonotonic(progress, progressFrom + (progressTo - progressFrom) * n / slabs);
    }
  });
  if (cancelled(progress)) return mesh;

  std::vector<size_t> vertexStart(slabs + 1, 0), indexStart(slabs + 1, 0);
  for (int s = 0; s < slabs; ++s) {
    vertexStart[s + 1] = vertexStart[s] + parts[s].positions.size();
    indexStart[s + 1] = indexStart[s] + parts[s].indices.size();
  }
  SEED_CHECK_LT(vertexStart[slabs], size_t(kForeign));
  mesh.positionsMm.resize(vertexStart[slabs]);
  mesh.normals.resize(vertexStart[slabs]);
  mesh.indices.resize(indexStart[slabs]);
  parallelFor(slabs, threads, 1, [&](int64_t s0, int64_t s1) {
    for (int64_t s = s0; s < s1; ++s) {
      const SlabMesh& p = parts[s];
      std::copy(p.positions.begin(), p.positions.end(), mesh.positionsMm.begin() + vertexStart[s]);
      std::copy(p.normals.begin(), p.normals.end(), mesh.normals.begin() + vertexStart[s]);
      const uint32_t own = uint32_t(vertexStart[s]), foreign = uint32_t(vertexStart[s + 1]);
      uint32_t* out = mesh.indices.data() + indexStart[s];
      for (uint32_t id : p.indices) *out++ = (id & kForeign) ? foreign + (id & ~kForeign) : own + id;
    }
  });
  return mesh;
}

// ---- Downsampling -------------------------------------------------------------------------

template <typename T>
void boxFilterSlices(const Volume& in, glm::ivec3 f, glm::ivec3 outDims, std::vector<float>& out,
                     int threads) {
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
      for (size_t p = 0; p < outPlane; ++p)
        dst[p] = count[p] > 0 ? float(sum[p] / count[p]) : fallback;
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
    case ScalarType::U8: boxFilterSlices<uint8_t>(volume, f, g.dims, values, threads); break;
    case ScalarType::I16: boxFilterSlices<int16_t>(volume, f, g.dims, values, threads); break;
    case ScalarType::U16: boxFilterSlices<uint16_t>(volume, f, g.dims, values, threads); break;
    case ScalarType::F32: boxFilterSlices<float>(volume, f, g.dims, values, threads); break;
  }
  return Volume::fromFloats(g, values, volume.name());
}

Mesh marchingCubes(const Volume& grid, float isoValue, int threads, Progress* progress) {
  return marchingCubesImpl(grid, isoValue, threads, progress, 0.0, 1.0);
}

Mesh extractIsosurface(const Volume& volume, const IsosurfaceSettings& settings, int threads,
                       Progress* progress) {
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
