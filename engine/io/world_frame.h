// SPDX-License-Identifier: MIT
#pragma once
// The voxel-to-world transform of a VolumeGeometry: RAS millimetres from 0-based voxel indices,
// the nibabel affine and axis codes, grid comparison and reordering of a volume's voxels.
#include <string>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/io/volume.h"

namespace seed {

// RAS mm of a continuous 0-based voxel index (i, j, k), and back (direction inverted as a
// general 3x3, so sheared grids invert exactly).
glm::dvec3 rasFromVoxel(const VolumeGeometry& g, glm::dvec3 voxel);
glm::dvec3 voxelFromRas(const VolumeGeometry& g, glm::dvec3 rasMm);
// The voxel (0-based) nearest a RAS point; an Error (reason only) when it lies outside the grid.
Result<glm::ivec3> voxelOfRas(const VolumeGeometry& g, glm::dvec3 rasMm);
// The 4x4 affine nibabel gives (img.affine): column j = RAS step of voxel axis j, last column
// the RAS position of voxel (0,0,0). glm is column-major: m[col][row].
glm::dmat4 rasFromVoxelAffine(const VolumeGeometry& g);

// nibabel's aff2axcodes: for each voxel axis i, j, k the world direction it increases toward,
// e.g. "RAS", "LAS", "LPI", "ASR". Axes are matched greedily, most aligned first.
std::string axisCodes(const VolumeGeometry& g);
// The letter of the world direction closest to `ras` (a vector in RAS): R L A P S I.
char directionLetter(glm::dvec3 ras);

// The rotation (or rotation with reflection) nearest `direction`, by Gram-Schmidt in i, j, k
// order keeping the handedness: what the camera turns the world by (sheared grids are rendered
// as this orthogonal grid). Equals `direction` when it is orthonormal.
glm::dmat3 orthonormalDirection(const glm::dmat3& direction);

// A direction (not a point) between RAS and the volume frame the renderer works in (voxel axes
// i, j, k in mm, turned by orthonormalDirection, as the camera is). Lengths are kept.
glm::vec3 volumeMmFromRasDirection(const VolumeGeometry& g, glm::vec3 ras);
glm::vec3 rasFromVolumeMmDirection(const VolumeGeometry& g, glm::vec3 volumeMm);

// Same dims and every voxel centre within `toleranceMm` of the other grid's.
bool sameGrid(const VolumeGeometry& a, const VolumeGeometry& b, double toleranceMm = 1e-3);

// The same anatomy stored in another voxel order: new axis a is old axis order[a] (a
// permutation of 0, 1, 2), run backwards when flip[a]. Geometry follows, so every voxel keeps its
// RAS position (up to rounding). For tests and for comparing orderings.
Volume reorderedVolume(const Volume& v, glm::ivec3 order, glm::bvec3 flip);

}  // namespace seed
