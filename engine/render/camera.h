// SPDX-License-Identifier: MIT
#pragma once
// A static camera orbiting the volume's centre in patient space (RAS, engine/io/volume.h), and
// the rays it casts. The pose is in RAS: azimuth about the patient's superior axis, elevation
// toward it, image up superior; so any voxel order of the same anatomy gives the same image.
// Rays, boxes and points are in the volume frame: millimetres along the voxel axes, voxel
// (0,0,0) at the origin (ViewGeometry turns the RAS pose into it by the grid's direction).
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "engine/io/volume.h"

namespace seed {

enum class Projection { Orthographic, Perspective };

struct CameraPose {
  float azimuthDeg = 0;           // about the patient's S axis: 0 eye anterior, 90 right, 180 posterior
  float elevationDeg = 0;         // toward S, [-90, 90]: 90 looks down from superior (image up anterior)
  float zoom = 1;                 // > 0; 1 frames the bounding sphere
  int width = 512, height = 512;  // pixels, >= 1
  Projection projection = Projection::Orthographic;
  float fovDeg = 30;           // perspective only, (0, 170)
  float distanceScale = 2.5f;  // perspective eye distance in bounding-sphere radii; < 1 is inside
  bool operator==(const CameraPose&) const = default;
};

// Slicer's named views: the eye on that side of the patient looking at the centre, image up
// superior ("superior" and "inferior": image up anterior). Empty for another name.
struct NamedView {
  float azimuthDeg = 0, elevationDeg = 0;
};
std::optional<NamedView> namedView(const std::string& name);
const char* namedViewNames();  // "anterior, posterior, left, right, superior, inferior"

struct Ray {
  glm::vec3 originMm{0.0f};
  glm::vec3 dirMm{0.0f, 0.0f, -1.0f};  // unit length
  float tNear = 0, tFar = -1;          // parametric interval inside the volume box
  bool hits() const { return tFar > tNear; }
};

// The volume box is the voxels' full extent, [-0.5, dims - 0.5] * spacing; samples beyond the
// outermost voxel centres take the border value (clamped interpolation).
class ViewGeometry {
 public:
  ViewGeometry(const CameraPose& pose, const VolumeGeometry& volume);
  const CameraPose& pose() const { return pose_; }
  int width() const { return pose_.width; }
  int height() const { return pose_.height; }
  int64_t rayCount() const { return int64_t(pose_.width) * pose_.height; }
  // Ray through the centre of pixel (x, y); y = 0 is the top row. Clipped to the box.
  Ray ray(int x, int y) const;
  // Unit vectors of the view frame in the volume frame.
  glm::vec3 rightMm() const { return right_; }
  glm::vec3 upMm() const { return up_; }
  glm::vec3 towardEyeMm() const { return back_; }  // view direction is -towardEye
  glm::vec3 centerMm() const { return center_; }
  glm::vec3 eyeMm() const { return eye_; }  // perspective only
  glm::vec3 boxMinMm() const { return boxMin_; }
  glm::vec3 boxMaxMm() const { return boxMax_; }
  float boundingRadiusMm() const { return radius_; }
  // The same view frame in RAS (for orientation labels and readouts).
  glm::vec3 rightRas() const { return rightRas_; }
  glm::vec3 upRas() const { return upRas_; }
  glm::vec3 towardEyeRas() const { return backRas_; }
  // Light direction (toward the light) in the volume frame.
  glm::vec3 volumeFromView(glm::vec3 v) const { return v.x * right_ + v.y * up_ + v.z * back_; }
  // Pixel (fractional, y down) where a volume-frame point projects; z = depth along the view.
  glm::vec3 project(glm::vec3 pointMm) const;

 private:
  CameraPose pose_;
  glm::vec3 right_, up_, back_, center_, eye_, boxMin_, boxMax_;
  glm::vec3 rightRas_, upRas_, backRas_;
  float radius_ = 1;
  float halfWidthMm_ = 1, halfHeightMm_ = 1, tanHalfFov_ = 0;
};

}  // namespace seed
