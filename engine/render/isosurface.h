// SPDX-License-Identifier: MIT
#pragma once
// Low-resolution isosurface for the seed picker (paper section 3): marching cubes over a
// downsampled copy of the volume. Pure geometry in the volume frame (mm); the UI uploads it.
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "engine/base/progress.h"
#include "engine/io/volume.h"

namespace seed {

struct IsosurfaceSettings {
  float isoValue = 0;   // in data units
  int resolution = 64;  // voxels along the longest axis of the downsampled grid, >= 4
  bool operator==(const IsosurfaceSettings&) const = default;
};

// Normals point toward lower values (-gradient), like the renderer's shading normals: out of
// bright material (tissue in MR/CT), *into* a signed-distance sphere (negative inside). Each
// triangle winds counter-clockwise seen from the side its normals point to, so front faces
// face the lower values. Away from the grid border the mesh is closed and every edge has two
// triangles; ambiguous cube faces always separate the corners below the iso value.
struct Mesh {
  std::vector<glm::vec3> positionsMm;  // volume frame
  std::vector<glm::vec3> normals;      // unit, pointing toward lower values
  std::vector<uint32_t> indices;       // triangles
  size_t triangleCount() const { return indices.size() / 3; }
};

// Integer box factor per axis for `resolution` (>= 4): round(longest / resolution), at least 1,
// at most the axis length.
glm::ivec3 downsampleFactors(const VolumeGeometry& geometry, int resolution);

// Box-filter downsampling to about `resolution` voxels on the longest axis, keeping the volume
// frame (spacing grows by the factor, origin moves to the first block's centre). Output voxel p
// averages the finite input voxels of block p (the last block per axis may be partial); float32.
// Thread count as parallelFor; the result does not depend on it.
Volume downsample(const Volume& volume, int resolution, int threads = 0);

// Marching cubes with shared vertices; deterministic for any thread count. Downsamples first
// (see downsample) and reports positions in the input volume's frame. Cancel via progress: a
// cancelled call returns an empty mesh. Iso values outside the data range give an empty mesh.
Mesh extractIsosurface(const Volume& volume, const IsosurfaceSettings& settings, int threads = 0,
                       Progress* progress = nullptr);

// Marching cubes on `grid` as it is (no downsampling), positions in grid's own volume frame
// (voxel * spacing). Non-finite voxels count as the finite minimum. Same guarantees as above.
Mesh marchingCubes(const Volume& grid, float isoValue, int threads = 0, Progress* progress = nullptr);

}  // namespace seed
