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
  uint8_t raw[540] = {};
  const int64_t got = f.readAt(0, raw, sizeof raw);
  if (got < 348) return std::nullopt;
  // Any 348-byte header: nifticlib also reads a wrong magic ("n+2" here, found by fuzzing) or
  // none (ANALYZE 7.5) as NIfTI-1, so these checks must not depend on it.
  int32_t sizeofHdr;
  std::memcpy(&sizeofHdr, raw, 4);
  NiftiHeader h;
  if (sizeofHdr != 348 && sizeofHdr != 540) {
    sizeofHdr = swapped(sizeofHdr);
    if (sizeofHdr != 348 && sizeofHdr != 540) return std::nullopt;
    h.swapped = true;
  }
  if (sizeofHdr == 540 && got < 540) return std::nullopt;
  auto get = [&](auto& out, size_t offset) {
    std::memcpy(&out, raw + offset, sizeof out);
    if (h.swapped) out = swapped(out);
  };
  // Each field read at its width, then widened.
  auto wide = [&](auto narrow, size_t offset) {
    get(narrow, offset);
    return narrow;
  };
  if (sizeofHdr == 540) {
    h.version = NiftiVersion::Nifti2;
    h.pair = std::memcmp(raw + 4, "ni2", 4) == 0;
    get(h.datatype, 12);
    get(h.bitpix, 14);
    for (int i = 0; i < 8; ++i) get(h.dim[i], 16 + 8 * i);
    for (int i = 0; i < 8; ++i) get(h.pixdim[i], 104 + 8 * i);
    h.voxOffset = double(wide(int64_t(), 168));
    get(h.sclSlope, 176);
    get(h.sclInter, 184);
    get(h.qformCode, 344);
    get(h.sformCode, 348);
    for (int i = 0; i < 18; ++i) get(h.orientation[i], 352 + 8 * i);
    get(h.xyztUnits, 500);
    get(h.intentCode, 504);
    return h;
  }
  const bool single = std::memcmp(raw + 344, "n+1", 4) == 0;
  h.pair = std::memcmp(raw + 344, "ni1", 4) == 0;
  h.version = single || h.pair ? NiftiVersion::Nifti1 : NiftiVersion::Analyze;
  if (h.version == NiftiVersion::Analyze) h.pair = true;
  for (int i = 0; i < 8; ++i) h.dim[i] = wide(int16_t(), 40 + 2 * i);
  h.intentCode = wide(int16_t(), 68);
  get(h.datatype, 70);
  get(h.bitpix, 72);
  for (int i = 0; i < 8; ++i) h.pixdim[i] = wide(float(), 76 + 4 * i);
  h.voxOffset = wide(float(), 108);
  h.sclSlope = wide(float(), 112);
  h.sclInter = wide(float(), 116);
  h.xyztUnits = wide(uint8_t(), 123);
  h.calMax = wide(float(), 124);
  h.calMin = wide(float(), 128);
  get(h.glmax, 140);
  get(h.glmin, 144);
  // ANALYZE has no qform or sform: bytes 252.. are orient and originator. Both are read;
  // niftiGeometry uses what the version has (nifticlib reads any 348 bytes as NIfTI-1).
  for (int i = 0; i < 3; ++i) get(h.spmOrigin[i], 253 + 2 * i);
  h.qformCode = wide(int16_t(), 252);
  h.sformCode = wide(int16_t(), 254);
  for (int i = 0; i < 18; ++i) h.orientation[i] = wide(float(), 256 + 4 * i);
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
  const double* o = n.orientation;
  glm::dmat3 m(1.0);
  glm::dvec3 t(0.0);
  const glm::dvec3 zooms(n.pixdim[1], n.pixdim[2], n.pixdim[3]);
  if (n.version == NiftiVersion::Analyze) {
    // nibabel's SPM Analyze affine: x flipped (radiological storage, LAS), the origin voxel from
    // hist.originator when it lies in a sane range, else the grid centre.
    glm::dvec3 origin = (glm::dvec3(dims) - 1.0) * 0.5;
    bool useSpm = n.spmOrigin[0] != 0 || n.spmOrigin[1] != 0 || n.spmOrigin[2] != 0;
    for (int a = 0; a < 3; ++a) useSpm = useSpm && n.spmOrigin[a] > -dims[a] && n.spmOrigin[a] < 2 * dims[a];
    if (useSpm) origin = glm::dvec3(n.spmOrigin[0], n.spmOrigin[1], n.spmOrigin[2]) - 1.0;
    for (int col = 0; col < 3; ++col) m[col][col] = zooms[col] * (col == 0 ? -1.0 : 1.0);
    t = -(m * origin);
  } else if (n.sformCode > 0) {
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
  const int code = n.version == NiftiVersion::Analyze ? 0 : n.sformCode > 0 ? n.sformCode : n.qformCode;
  g.frame = code >= 0 && code <= 5 ? kFrames[code] : WorldFrame::Scanner;
  return g;
}

}  // namespace seed::detail
