// SPDX-License-Identifier: MIT
#include "engine/io/world_frame.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include "engine/base/check.h"

namespace seed {

const char* worldFrameName(WorldFrame f) {
  switch (f) {
    case WorldFrame::Unknown:
      return "unknown";
    case WorldFrame::Scanner:
      return "scanner";
    case WorldFrame::Aligned:
      return "aligned";
    case WorldFrame::Talairach:
      return "talairach";
    case WorldFrame::Mni152:
      return "mni_152";
    case WorldFrame::Template:
      return "template";
  }
  return "?";
}

glm::dvec3 rasFromVoxel(const VolumeGeometry& g, glm::dvec3 voxel) {
  return g.originMm + g.direction * (g.spacingMm * voxel);
}

glm::dvec3 voxelFromRas(const VolumeGeometry& g, glm::dvec3 rasMm) {
  return (glm::inverse(g.direction) * (rasMm - g.originMm)) / g.spacingMm;
}

Result<glm::ivec3> voxelOfRas(const VolumeGeometry& g, glm::dvec3 rasMm) {
  const glm::dvec3 v = voxelFromRas(g, rasMm);
  const glm::dvec3 r = glm::round(v);
  for (int a = 0; a < 3; ++a)
    if (!(r[a] >= 0 && r[a] < g.dims[a])) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "RAS point lies outside the volume: voxel (%.1f, %.1f, %.1f), dims %dx%dx%d", v.x,
                    v.y, v.z, g.dims.x, g.dims.y, g.dims.z);
      return Error{"", "", buf};
    }
  return glm::ivec3(r);
}

glm::dmat4 rasFromVoxelAffine(const VolumeGeometry& g) {
  glm::dmat4 m(1.0);
  for (int c = 0; c < 3; ++c) m[c] = glm::dvec4(g.direction[c] * g.spacingMm[c], 0.0);
  m[3] = glm::dvec4(g.originMm, 1.0);
  return m;
}

char directionLetter(glm::dvec3 ras) {
  static const char kPlus[3] = {'R', 'A', 'S'}, kMinus[3] = {'L', 'P', 'I'};
  int best = 0;
  for (int a = 1; a < 3; ++a)
    if (std::fabs(ras[a]) > std::fabs(ras[best])) best = a;
  return ras[best] < 0 ? kMinus[best] : kPlus[best];
}

std::string axisCodes(const VolumeGeometry& g) {
  static const char kPlus[3] = {'R', 'A', 'S'}, kMinus[3] = {'L', 'P', 'I'};
  const glm::dmat3 r = orthonormalDirection(g.direction);
  std::string codes = "???";
  bool usedIn[3] = {}, usedOut[3] = {};
  for (int round = 0; round < 3; ++round) {
    int bi = -1, bo = -1;
    double best = -1;
    for (int in = 0; in < 3; ++in)
      for (int out = 0; out < 3; ++out)
        if (!usedIn[in] && !usedOut[out] && std::fabs(r[in][out]) > best)
          best = std::fabs(r[in][out]), bi = in, bo = out;
    usedIn[bi] = usedOut[bo] = true;
    codes[size_t(bi)] = r[bi][bo] < 0 ? kMinus[bo] : kPlus[bo];
  }
  return codes;
}

glm::dmat3 orthonormalDirection(const glm::dmat3& d) {
  const auto unit = [](glm::dvec3 v, glm::dvec3 fallback) {
    const double n = glm::length(v);
    return n > 1e-12 ? v / n : fallback;
  };
  glm::dmat3 q;
  q[0] = unit(d[0], {1, 0, 0});
  q[1] = unit(d[1] - glm::dot(d[1], q[0]) * q[0], glm::cross(q[0], {0, 0, 1}));
  q[1] = unit(q[1], glm::cross(q[0], {0, 1, 0}));
  q[2] = glm::cross(q[0], q[1]);
  if (glm::dot(q[2], d[2]) < 0) q[2] = -q[2];
  return q;
}

bool sameGrid(const VolumeGeometry& a, const VolumeGeometry& b, double toleranceMm) {
  if (a.dims != b.dims) return false;
  // The affine is linear, so the 8 corner voxels bound every voxel's displacement.
  for (int c = 0; c < 8; ++c) {
    const glm::dvec3 v((c & 1) ? a.dims.x - 1 : 0, (c & 2) ? a.dims.y - 1 : 0, (c & 4) ? a.dims.z - 1 : 0);
    if (glm::length(rasFromVoxel(a, v) - rasFromVoxel(b, v)) > toleranceMm) return false;
  }
  return true;
}

Volume reorderedVolume(const Volume& v, glm::ivec3 order, glm::bvec3 flip) {
  bool seen[3] = {};
  for (int a = 0; a < 3; ++a) {
    SEED_CHECK(order[a] >= 0 && order[a] < 3);
    seen[order[a]] = true;
  }
  SEED_CHECK(seen[0] && seen[1] && seen[2]);
  const VolumeGeometry& g = v.geometry();
  VolumeGeometry out = g;
  for (int a = 0; a < 3; ++a) {
    out.dims[a] = g.dims[order[a]];
    out.spacingMm[a] = g.spacingMm[order[a]];
    out.direction[a] = g.direction[order[a]] * (flip[a] ? -1.0 : 1.0);
  }
  // New voxel 0 is old voxel (0 or dims-1 along each old axis).
  glm::dvec3 oldCorner(0.0);
  for (int a = 0; a < 3; ++a)
    if (flip[a]) oldCorner[order[a]] = g.dims[order[a]] - 1;
  out.originMm = rasFromVoxel(g, oldCorner);
  const size_t bpv = scalarTypeBytes(v.type());
  std::vector<uint8_t> bytes(v.bytes().size());
  const uint8_t* src = v.bytes().data();
  size_t dst = 0;
  glm::ivec3 n, o;
  for (n.z = 0; n.z < out.dims.z; ++n.z)
    for (n.y = 0; n.y < out.dims.y; ++n.y)
      for (n.x = 0; n.x < out.dims.x; ++n.x, dst += bpv) {
        for (int a = 0; a < 3; ++a) o[order[a]] = flip[a] ? out.dims[a] - 1 - n[a] : n[a];
        std::memcpy(&bytes[dst], src + size_t(v.index(o.x, o.y, o.z)) * bpv, bpv);
      }
  return Volume(out, v.type(), std::move(bytes), v.name());
}

glm::vec3 volumeMmFromRasDirection(const VolumeGeometry& g, glm::vec3 ras) {
  return glm::vec3(glm::transpose(orthonormalDirection(g.direction)) * glm::dvec3(ras));
}

glm::vec3 rasFromVolumeMmDirection(const VolumeGeometry& g, glm::vec3 volumeMm) {
  return glm::vec3(orthonormalDirection(g.direction) * glm::dvec3(volumeMm));
}

}  // namespace seed
