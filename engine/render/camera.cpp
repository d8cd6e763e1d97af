// SPDX-License-Identifier: MIT
#include "engine/render/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "engine/base/check.h"
#include "engine/io/world_frame.h"

namespace seed {
namespace {

constexpr float kPi = 3.14159265358979323846f;

// Slab-method clip of origin + t*dir against [lo, hi]; false if the ray misses.
bool clipToBox(glm::vec3 origin, glm::vec3 dir, glm::vec3 lo, glm::vec3 hi, float& tNear, float& tFar) {
  tNear = -std::numeric_limits<float>::infinity();
  tFar = std::numeric_limits<float>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(dir[a]) < 1e-12f) {
      if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
      continue;
    }
    const float inv = 1.0f / dir[a];
    float t0 = (lo[a] - origin[a]) * inv, t1 = (hi[a] - origin[a]) * inv;
    if (t0 > t1) std::swap(t0, t1);
    tNear = std::max(tNear, t0);
    tFar = std::min(tFar, t1);
  }
  return tFar > tNear;
}

}  // namespace

std::optional<NamedView> namedView(const std::string& name) {
  if (name == "anterior") return NamedView{0, 0};
  if (name == "right") return NamedView{90, 0};
  if (name == "posterior") return NamedView{180, 0};
  if (name == "left") return NamedView{-90, 0};
  if (name == "superior") return NamedView{180, 90};
  if (name == "inferior") return NamedView{0, -90};
  return std::nullopt;
}

const char* namedViewNames() { return "anterior, posterior, left, right, superior, inferior"; }

ViewGeometry::ViewGeometry(const CameraPose& pose, const VolumeGeometry& volume) : pose_(pose) {
  SEED_CHECK(pose.width >= 1 && pose.height >= 1);
  SEED_CHECK(pose.zoom > 0);
  const glm::vec3 spacing(volume.spacingMm);
  boxMin_ = -0.5f * spacing;
  boxMax_ = (glm::vec3(volume.dims) - 0.5f) * spacing;
  center_ = 0.5f * (boxMin_ + boxMax_);
  radius_ = std::max(1e-6f, 0.5f * glm::length(boxMax_ - boxMin_));
  const float az = pose.azimuthDeg * kPi / 180.0f;
  const float el = std::clamp(pose.elevationDeg, -90.0f, 90.0f) * kPi / 180.0f;
  // The view frame in RAS. Right is horizontal whatever the elevation, so the poles are defined:
  // cross(-back, S) normalised, written out.
  backRas_ = glm::vec3(std::sin(az) * std::cos(el), std::cos(az) * std::cos(el), std::sin(el));
  rightRas_ = glm::vec3(-std::cos(az), std::sin(az), 0.0f);
  upRas_ = glm::cross(rightRas_, -backRas_);
  // RAS vectors into the volume frame: the transpose of the (orthonormalised) direction.
  const glm::mat3 volumeFromRas = glm::transpose(glm::mat3(orthonormalDirection(volume.direction)));
  back_ = volumeFromRas * backRas_;
  right_ = volumeFromRas * rightRas_;
  up_ = volumeFromRas * upRas_;
  const float aspect = float(pose.width) / float(pose.height);
  // The bounding sphere fits the smaller image dimension at zoom 1.
  float halfH = radius_ / pose.zoom, halfW = halfH * aspect;
  if (aspect < 1.0f) {
    halfW = radius_ / pose.zoom;
    halfH = halfW / aspect;
  }
  halfWidthMm_ = halfW;
  halfHeightMm_ = halfH;
  eye_ = center_ + back_ * (pose.distanceScale * radius_);
  tanHalfFov_ = std::tan(std::clamp(pose.fovDeg, 0.1f, 170.0f) * kPi / 360.0f) / pose.zoom;
}

Ray ViewGeometry::ray(int x, int y) const {
  const float ndcX = 2.0f * (x + 0.5f) / pose_.width - 1.0f;
  const float ndcY = 1.0f - 2.0f * (y + 0.5f) / pose_.height;
  Ray r;
  if (pose_.projection == Projection::Orthographic) {
    r.originMm = center_ + ndcX * halfWidthMm_ * right_ + ndcY * halfHeightMm_ * up_ + back_ * (2.0f * radius_);
    r.dirMm = -back_;
  } else {
    const float sx = halfWidthMm_ / std::max(halfWidthMm_, halfHeightMm_);
    const float sy = halfHeightMm_ / std::max(halfWidthMm_, halfHeightMm_);
    r.originMm = eye_;
    r.dirMm = glm::normalize(-back_ + tanHalfFov_ * (ndcX * sx * right_ + ndcY * sy * up_));
  }
  float t0, t1;
  if (!clipToBox(r.originMm, r.dirMm, boxMin_, boxMax_, t0, t1) || t1 <= 0.0f) {
    r.tNear = 0;
    r.tFar = -1;
    return r;
  }
  r.tNear = std::max(0.0f, t0);  // an eye inside the box starts at the eye
  r.tFar = t1;
  return r;
}

glm::vec3 ViewGeometry::project(glm::vec3 p) const {
  const glm::vec3 rel = p - center_;
  float ndcX, ndcY, depth;
  if (pose_.projection == Projection::Orthographic) {
    ndcX = glm::dot(rel, right_) / halfWidthMm_;
    ndcY = glm::dot(rel, up_) / halfHeightMm_;
    depth = glm::dot(center_ + back_ * (2.0f * radius_) - p, back_);
  } else {
    const glm::vec3 fromEye = p - eye_;
    depth = glm::dot(fromEye, -back_);
    const float sx = halfWidthMm_ / std::max(halfWidthMm_, halfHeightMm_);
    const float sy = halfHeightMm_ / std::max(halfWidthMm_, halfHeightMm_);
    const float d = std::max(depth, 1e-6f) * tanHalfFov_;
    ndcX = glm::dot(fromEye, right_) / (d * sx);
    ndcY = glm::dot(fromEye, up_) / (d * sy);
  }
  return glm::vec3((ndcX + 1.0f) * 0.5f * pose_.width, (1.0f - ndcY) * 0.5f * pose_.height, depth);
}

}  // namespace seed
