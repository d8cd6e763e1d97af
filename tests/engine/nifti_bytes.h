// SPDX-License-Identifier: MIT
#pragma once
// NIfTI-1, NIfTI-2 and ANALYZE 7.5 headers written byte by byte, for the format tests and the
// fuzz seeds: only the fields set here are non-zero.
#include <cstdint>
#include <cstring>
#include <string>
#include <utility>

namespace seed::testing {

// The fields the tests set; the rest of each header is zero.
struct Fields {
  int64_t dim[8] = {3, 4, 3, 2, 1, 1, 1, 1};
  int16_t datatype = 4, bitpix = 16;  // int16
  double pixdim[8] = {1, 1.5, 2, 2.5, 0, 0, 0, 0};
  double voxOffset = 544, slope = 0, inter = 0;
  int qform = 0, sform = 1;
  double srow[12] = {1.5, 0, 0, -10, 0, 2, 0, 20, 0, 0, 2.5, 30};
  int xyzt = 2 + 8;  // mm and seconds
  std::string magic = "n+2";
  int16_t spmOrigin[3] = {0, 0, 0};
};

template <typename T>
void put(std::string& b, size_t at, T v) {
  std::memcpy(&b[at], &v, sizeof v);
}

inline std::string nifti2Header(const Fields& f) {
  std::string b(540, '\0');
  put<int32_t>(b, 0, 540);
  std::memcpy(&b[4], f.magic.c_str(), 3);
  std::memcpy(&b[8], "\r\n\032\n", 4);
  put<int16_t>(b, 12, f.datatype);
  put<int16_t>(b, 14, f.bitpix);
  for (int i = 0; i < 8; ++i) put<int64_t>(b, 16 + 8 * i, f.dim[i]);
  for (int i = 0; i < 8; ++i) put<double>(b, 104 + 8 * i, f.pixdim[i]);
  put<int64_t>(b, 168, int64_t(f.voxOffset));
  put<double>(b, 176, f.slope);
  put<double>(b, 184, f.inter);
  put<int32_t>(b, 344, f.qform);
  put<int32_t>(b, 348, f.sform);
  for (int i = 0; i < 12; ++i) put<double>(b, 400 + 8 * i, f.srow[i]);
  put<int32_t>(b, 500, f.xyzt);
  return b;
}

// NIfTI-1 (magic "n+1"/"ni1") or, with an empty magic, ANALYZE 7.5.
inline std::string nifti1Header(const Fields& f) {
  std::string b(348, '\0');
  put<int32_t>(b, 0, 348);
  for (int i = 0; i < 8; ++i) put<int16_t>(b, 40 + 2 * i, int16_t(f.dim[i]));
  put<int16_t>(b, 70, f.datatype);
  put<int16_t>(b, 72, f.bitpix);
  for (int i = 0; i < 8; ++i) put<float>(b, 76 + 4 * i, float(f.pixdim[i]));
  put<float>(b, 108, float(f.voxOffset));
  put<float>(b, 112, float(f.slope));
  put<float>(b, 116, float(f.inter));
  b[123] = char(f.xyzt);
  if (f.magic.empty()) {
    for (int i = 0; i < 3; ++i) put<int16_t>(b, 253 + 2 * i, f.spmOrigin[i]);
    return b;
  }
  put<int16_t>(b, 252, int16_t(f.qform));
  put<int16_t>(b, 254, int16_t(f.sform));
  for (int i = 0; i < 12; ++i) put<float>(b, 280 + 4 * i, float(f.srow[i]));
  std::memcpy(&b[344], f.magic.c_str(), 3);
  return b;
}

// A NIfTI-1 header of nifti1Header in the other byte order: every numeric field reversed.
inline std::string byteSwappedNifti1(std::string b) {
  struct Run {
    size_t at, width, count;
  };
  // sizeof_hdr, extents, session_error, dim[8], intent_p1..3, intent_code, datatype, bitpix,
  // slice_start, pixdim[8], vox_offset, scl_slope, scl_inter, slice_end, cal_max, cal_min,
  // slice_duration, toffset, glmax, glmin, qform_code, sform_code, quatern..srow_z (18 floats).
  constexpr Run kRuns[] = {{0, 4, 1},   {32, 4, 1},  {36, 2, 1},  {40, 2, 8},  {56, 4, 3},  {68, 2, 4},
                           {76, 4, 11}, {120, 2, 1}, {124, 4, 4}, {140, 4, 2}, {252, 2, 2}, {256, 4, 18}};
  for (const Run& r : kRuns)
    for (size_t i = 0; i < r.count; ++i)
      for (size_t lo = r.at + i * r.width, hi = lo + r.width - 1; lo < hi; ++lo, --hi) std::swap(b[lo], b[hi]);
  return b;
}

// int16 voxels i + 10 j + 100 k + 1000 frame, x fastest, frame after frame.
inline std::string voxels(const Fields& f) {
  const int64_t frames = f.dim[0] >= 4 ? f.dim[4] : 1;
  std::string b;
  for (int64_t t = 0; t < frames; ++t)
    for (int64_t k = 0; k < f.dim[3]; ++k)
      for (int64_t j = 0; j < f.dim[2]; ++j)
        for (int64_t i = 0; i < f.dim[1]; ++i) {
          const int16_t v = int16_t(i + 10 * j + 100 * k + 1000 * t);
          b.append(reinterpret_cast<const char*>(&v), 2);
        }
  return b;
}

}  // namespace seed::testing
