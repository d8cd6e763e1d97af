// SPDX-License-Identifier: MIT
// NIfTI-1 header reading and the NIfTI affine (ITK's zlib; no other ITK).
#include "engine/io/volume_io_itk_nifti.h"

#include <itk_zlib.h>

#include <cmath>
#include <vector>

namespace seed::detail {
namespace {

class GzFile {
 public:
  explicit GzFile(const std::string& name) : f_(gzopen(name.c_str(), "rb")) {}
  ~GzFile() {
    if (f_) gzclose(f_);
  }
  GzFile(const GzFile&) = delete;
  GzFile& operator=(const GzFile&) = delete;
  bool ok() const { return f_ != nullptr; }
  // Bytes actually read from decompressed `offset`; -1 on a corrupt stream. `dst` may be null.
  int64_t readAt(uint64_t offset, uint8_t* dst, uint64_t size) {
    if (gzseek(f_, z_off_t(offset), SEEK_SET) < 0) return 0;
    std::vector<uint8_t> scratch(dst ? 0 : (1u << 20));
    uint64_t done = 0;
    while (done < size) {
      const unsigned chunk = unsigned(std::min<uint64_t>(size - done, dst ? (1u << 30) : scratch.size()));
      const int got = gzread(f_, dst ? dst + done : scratch.data(), chunk);
      if (got < 0) {
        int code = 0;
        gzerror(f_, &code);
        return code == Z_BUF_ERROR ? int64_t(done) : -1;  // Z_BUF_ERROR: the stream just ends
      }
      if (got == 0) break;
      done += unsigned(got);
    }
    return int64_t(done);
  }

 private:
  gzFile f_;
};

}  // namespace

int64_t readGzAt(const std::string& name, uint64_t offset, uint8_t* dst, uint64_t size) {
  GzFile f(name);
  return f.ok() ? f.readAt(offset, dst, size) : -1;
}

std::optional<NiftiHeader> readNiftiHeader(const std::string& name) {
  GzFile f(name);
  if (!f.ok()) return std::nullopt;
  uint8_t raw[348];
  if (f.readAt(0, raw, sizeof raw) != int64_t(sizeof raw)) return std::nullopt;
  // Any 348-byte header: nifticlib also reads a wrong magic ("n+2" here, found by fuzzing) or
  // none (ANALYZE 7.5) as NIfTI-1, so these checks must not depend on it.
  int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, raw, 4);
  NiftiHeader h;
  if (sizeofHdr != 348) {
    if (swapped(sizeofHdr) != 348) return std::nullopt;
    h.swapped = true;
  }
  auto get = [&](auto& out, size_t offset) {
    std::memcpy(&out, raw + offset, sizeof out);
    if (h.swapped) out = swapped(out);
  };
  for (int i = 0; i < 8; ++i) get(h.dim[i], 40 + 2 * i);
  get(h.datatype, 70);
  get(h.bitpix, 72);
  for (int i = 0; i < 8; ++i) get(h.pixdim[i], 76 + 4 * i);
  get(h.voxOffset, 108);
  get(h.sclSlope, 112);
  get(h.sclInter, 116);
  get(h.qformCode, 252);
  get(h.sformCode, 254);
  for (int i = 0; i < 18; ++i) get(h.orientation[i], 256 + 4 * i);
  return h;
}

VolumeGeometry rasFromLps(VolumeGeometry g) {
  for (int a = 0; a < 2; ++a) {
    g.originMm[a] = -g.originMm[a];
    for (int c = 0; c < 3; ++c) g.direction[c][a] = -g.direction[c][a];
  }
  return g;
}

VolumeGeometry niftiGeometry(const NiftiHeader& n, const glm::ivec3& dims) {
  VolumeGeometry g;
  g.dims = dims;
  const float* o = n.orientation;
  glm::dmat3 m(1.0);
  glm::dvec3 t(0.0);
  const glm::dvec3 zooms(n.pixdim[1], n.pixdim[2], n.pixdim[3]);
  if (n.sformCode > 0) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) m[c][r] = o[6 + 4 * r + c];
      t[r] = o[6 + 4 * r + 3];
    }
  } else if (n.qformCode > 0) {
    double b = o[0], c = o[1], d = o[2];
    const double w2 = 1.0 - (b * b + c * c + d * d);
    const double a = w2 > 0 ? std::sqrt(w2) : 0.0;
    if (w2 <= 0) {  // nifti1_io: a = 0 and (b, c, d) normalised
      const double len = std::sqrt(b * b + c * c + d * d);
      b /= len, c /= len, d /= len;
    }
    const double rot[3][3] = {{a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)},
                              {2 * (b * c + a * d), a * a + c * c - b * b - d * d, 2 * (c * d - a * b)},
                              {2 * (b * d - a * c), 2 * (c * d + a * b), a * a + d * d - c * c - b * b}};
    const double qfac = n.pixdim[0] < 0 ? -1.0 : 1.0;
    for (int r = 0; r < 3; ++r)
      for (int col = 0; col < 3; ++col) m[col][r] = rot[r][col] * zooms[col] * (col == 2 ? qfac : 1.0);
    t = glm::dvec3(o[3], o[4], o[5]);
  } else {
    for (int col = 0; col < 3; ++col) m[col][col] = zooms[col] * (col == 0 ? -1.0 : 1.0);
    t = -(m * ((glm::dvec3(dims) - 1.0) * 0.5));
  }
  for (int col = 0; col < 3; ++col) {
    const double len = glm::length(m[col]);
    g.spacingMm[col] = len > 0 ? len : zooms[col];
    g.direction[col] = len > 0 ? m[col] / len : glm::dvec3(col == 0, col == 1, col == 2);
  }
  g.originMm = t;
  static const WorldFrame kFrames[6] = {WorldFrame::Unknown,   WorldFrame::Scanner, WorldFrame::Aligned,
                                        WorldFrame::Talairach, WorldFrame::Mni152,  WorldFrame::Template};
  const int code = n.sformCode > 0 ? n.sformCode : n.qformCode;
  g.frame = code >= 0 && code <= 5 ? kFrames[code] : WorldFrame::Scanner;
  return g;
}

}  // namespace seed::detail
