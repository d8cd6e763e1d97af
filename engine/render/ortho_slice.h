// SPDX-License-Identifier: MIT
#pragma once
// The three orthogonal slice views (axial, coronal, sagittal): one voxel plane of the volume,
// one pixel per voxel, turned and flipped into patient orientation by the volume's RAS frame.
// The convention is radiological, as 3D Slicer and ITK-SNAP show by default: axial and coronal
// views have the patient's right on the screen's left (R | L), sagittal views anterior on the
// left (A | P); superior is up (coronal, sagittal) and anterior is up (axial). An oblique grid
// shows its nearest voxel plane with the letters of the nearest directions. Voxel indices are
// 0-based; pixel (x, y) counts from the top-left, its centre at (x + 0.5, y + 0.5).
#include <cstdint>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "engine/io/volume.h"
#include "engine/render/matte.h"
#include "engine/render/orientation_labels.h"
#include "engine/render/window_level.h"

namespace seed {

enum class SliceAxis : uint8_t { Axial, Coronal, Sagittal };
inline constexpr SliceAxis kSliceAxes[3] = {SliceAxis::Axial, SliceAxis::Coronal, SliceAxis::Sagittal};
const char* sliceAxisName(SliceAxis axis);  // "axial", "coronal", "sagittal"

// How a volume's voxel planes across one axis map to the screen.
struct SliceFrame {
  SliceAxis axis = SliceAxis::Axial;
  int normalAxis = 2;                          // voxel axis across the plane (0 i, 1 j, 2 k)
  int columnAxis = 0, rowAxis = 1;             // voxel axes along image x (rightwards) and y (downwards)
  bool columnFlip = false;                     // image x grows as the column axis's index falls
  bool rowFlip = false;                        // image y grows as the row axis's index falls
  int normalSign = 1;                          // +1: the normal axis's index grows toward S, A or R (the
                                               // axial, coronal, sagittal normal letter), else -1
  int width = 1, height = 1;                   // pixels: dims[columnAxis], dims[rowAxis]
  int slices = 1;                              // dims[normalAxis]
  double pixelWidthMm = 1, pixelHeightMm = 1;  // spacing of the column and row axes
  EdgeLabels labels;                           // patient directions the image edges face
  bool operator==(const SliceFrame&) const = default;
};
// From the grid's direction cosines (voxel axes matched to RAS axes as nibabel's aff2axcodes).
SliceFrame sliceFrame(const VolumeGeometry& geometry, SliceAxis axis);

// The voxel shown at integer pixel (x, y) of plane `slice` (0 <= slice < slices): no bounds check.
glm::ivec3 voxelAtPixel(const SliceFrame& frame, int slice, glm::ivec2 pixel);
// Where a continuous voxel index falls on the image, in pixels (voxel centres at pixel centres).
glm::vec2 pixelOfVoxel(const SliceFrame& frame, glm::vec3 voxel);
inline int sliceOfVoxel(const SliceFrame& frame, glm::ivec3 voxel) { return voxel[frame.normalAxis]; }

// 1 where one of `voxels` (linear indices, x fastest, as Growth's timeline) lies on plane
// `slice`, else 0; width * height bytes, row 0 at the top. O(voxels.size()).
std::vector<uint8_t> sliceMask(const SliceFrame& frame, const glm::ivec3& dims, int slice,
                               const std::vector<uint32_t>& voxels);

// A seedling shown on the slice: its voxels tinted, grey * (1 - strength) + 255 * tint * strength.
struct SliceOverlay {
  const std::vector<uint32_t>* voxels = nullptr;  // linear indices; borrowed for the call
  glm::vec3 tint{1.0f, 0.85f, 0.3f};              // [0, 1] each
  float strength = 0.5f;                          // [0, 1]
};
// Plane `slice` (clamped to [0, slices - 1]) as RGBA8 (width * height * 4 bytes, row 0 at the
// top, alpha 255): each voxel's windowedGrey, then the overlays blended in order (a later one
// over an earlier one). O(width * height + overlay voxels); no sampling, so values are exact.
std::vector<uint8_t> renderSlice(const Volume& volume, const SliceFrame& frame, int slice, const WindowLevel& wl,
                                 const std::vector<SliceOverlay>& overlays = {});

// A seed sphere's cut by plane `slice`: an ellipse in pixels (a circle in mm), or nullopt when
// the sphere misses the plane (the plane passes through voxel centres: its offset from the
// seed is measured from slice to positionVoxel along the normal, in mm).
struct SeedSection {
  glm::vec2 centerPixel{0.0f};
  glm::vec2 radiusPixels{0.0f};  // along x and y
};
std::optional<SeedSection> seedOnSlice(const SliceFrame& frame, const VolumeGeometry& geometry, const Seed& seed,
                                       int slice);

}  // namespace seed
