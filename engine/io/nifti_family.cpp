// SPDX-License-Identifier: MIT
#include "engine/io/nifti_family.h"

#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include "engine/base/check.h"
#include "engine/io/volume_frames.h"
#include "engine/io/volume_io_itk_nifti.h"

namespace seed::detail {
namespace {

namespace fs = std::filesystem;

struct DataType {
  int16_t code;
  int bytes;
  const char* name;
};
// NIfTI datatype codes we read; the others (binary, complex, RGB, float128) are refused by name.
constexpr DataType kTypes[] = {{2, 1, "uint8"},    {4, 2, "int16"},    {8, 4, "int32"},    {16, 4, "float32"},
                               {64, 8, "float64"}, {256, 1, "int8"},   {512, 2, "uint16"}, {768, 4, "uint32"},
                               {1024, 8, "int64"}, {1280, 8, "uint64"}};

const char* refusedTypeName(int16_t code) {
  switch (code) {
    case 1:
      return "binary (1 bit)";
    case 32:
      return "complex64";
    case 128:
      return "RGB24";
    case 1536:
      return "float128";
    case 1792:
      return "complex128";
    case 2048:
      return "complex256";
    case 2304:
      return "RGBA32";
    default:
      return nullptr;
  }
}

const char* versionName(const NiftiHeader& h) {
  switch (h.version) {
    case NiftiVersion::Analyze:
      return "ANALYZE 7.5";
    case NiftiVersion::Nifti1:
      return "NIfTI-1";
    case NiftiVersion::Nifti2:
      return "NIfTI-2";
  }
  return "?";
}

std::string text(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

// The other file of a .hdr/.img pair (same stem; .img.gz when only that exists).
fs::path partner(const fs::path& file, const char* ext) {
  fs::path p = file;
  p.replace_extension(ext);
  std::error_code ec;
  if (!fs::exists(p, ec)) {
    fs::path gz = p;
    gz += ".gz";
    if (fs::exists(gz, ec)) return gz;
  }
  return p;
}

// The scaling nibabel applies: NIfTI's scl_slope/scl_inter when the slope is finite and not 0;
// SPM2 ANALYZE falls back to (cal_max - cal_min) / (glmax - glmin).
bool scaling(const NiftiHeader& h, double& slope, double& inter) {
  slope = h.sclSlope, inter = std::isfinite(h.sclInter) ? h.sclInter : 0.0;
  if (std::isfinite(slope) && slope != 0.0) return !(slope == 1.0 && inter == 0.0);
  if (h.version == NiftiVersion::Analyze && h.glmax != h.glmin && h.calMax != h.calMin) {
    slope = (h.calMax - h.calMin) / double(int64_t(h.glmax) - h.glmin);
    inter = h.calMin - slope * h.glmin;
    return true;
  }
  return false;
}

template <typename T>
T load(const uint8_t* p, bool swap) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return swap ? swapped(v) : v;
}

template <typename Out>
void store(uint8_t* dst, size_t i, Out v) {
  std::memcpy(dst + i * sizeof(Out), &v, sizeof(Out));
}

// Native voxels of datatype `code` to `target` (scaled to float32 when `scaled`).
template <typename T>
void convertFrom(const uint8_t* src, uint8_t* dst, size_t n, bool swap, ScalarType target, bool scaled, double slope,
                 double inter) {
  for (size_t i = 0; i < n; ++i) {
    const T v = load<T>(src + i * sizeof(T), swap);
    if (scaled) {
      store<float>(dst, i, float(double(v) * slope + inter));
      continue;
    }
    switch (target) {
      case ScalarType::U8:
        store<uint8_t>(dst, i, uint8_t(v));
        break;
      case ScalarType::I16:
        store<int16_t>(dst, i, int16_t(v));
        break;
      case ScalarType::U16:
        store<uint16_t>(dst, i, uint16_t(v));
        break;
      case ScalarType::F32:
        store<float>(dst, i, float(v));
        break;
    }
  }
}

void convert(int16_t code, const uint8_t* src, uint8_t* dst, size_t n, bool swap, ScalarType target, bool scaled,
             double slope, double inter) {
  switch (code) {
    case 2:
      return convertFrom<uint8_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 4:
      return convertFrom<int16_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 8:
      return convertFrom<int32_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 16:
      return convertFrom<float>(src, dst, n, swap, target, scaled, slope, inter);
    case 64:
      return convertFrom<double>(src, dst, n, swap, target, scaled, slope, inter);
    case 256:
      return convertFrom<int8_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 512:
      return convertFrom<uint16_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 768:
      return convertFrom<uint32_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 1024:
      return convertFrom<int64_t>(src, dst, n, swap, target, scaled, slope, inter);
    case 1280:
      return convertFrom<uint64_t>(src, dst, n, swap, target, scaled, slope, inter);
    default:
      SEED_CHECK(false);
  }
}

ScalarType targetOf(int16_t code, bool scaled) {
  if (scaled) return ScalarType::F32;
  switch (code) {
    case 2:
      return ScalarType::U8;
    case 4:
    case 256:
      return ScalarType::I16;
    case 512:
      return ScalarType::U16;
    default:
      return ScalarType::F32;
  }
}

// The header checks of the NIfTI-1 path, for every version: each names its field.
std::optional<Error> checkHeader(const std::string& name, const NiftiHeader& h, const DataType*& type) {
  if (h.intentCode >= 3000 && h.intentCode < 3100)
    return Error{name, "intent_code",
                 "a CIFTI-2 file (intent " + std::to_string(h.intentCode) +
                     "): a matrix over surface vertices and voxels, not a volume; not supported"};
  if (h.dim[0] < 1 || h.dim[0] > 7)
    return Error{name, "dim[0]", "the number of dimensions must be from 1 to 7, got " + std::to_string(h.dim[0])};
  for (int d = 1; d <= h.dim[0]; ++d) {
    const std::string field = "dim[" + std::to_string(d) + "]";
    if (h.dim[d] < 1) return Error{name, field, "each dimension must be >= 1, got " + std::to_string(h.dim[d])};
    if (h.dim[d] > std::numeric_limits<int>::max())
      return Error{name, field, "dimension too large: " + std::to_string(h.dim[d])};
    if (d >= 5 && h.dim[d] > 1)
      return Error{name, field,
                   "only scalar volumes with at most 4 dimensions are supported (" + std::string(versionName(h)) +
                       " dim[5..7] hold vector components or more axes), got " + std::to_string(h.dim[d])};
  }
  for (int d = 1; d <= std::min<int64_t>(3, h.dim[0]); ++d)
    if (!(h.pixdim[d] > 0.0) || !std::isfinite(h.pixdim[d]))
      return Error{name, "pixdim[" + std::to_string(d) + "]",
                   "voxel spacing must be > 0 and finite, got " + text(h.pixdim[d])};
  if (!(h.voxOffset >= 0.0) || !(h.voxOffset < 1e15))
    return Error{name, "vox_offset", "must be a byte offset >= 0, got " + text(h.voxOffset)};
  static const char* const kOrientation[18] = {"quatern_b", "quatern_c", "quatern_d", "qoffset_x", "qoffset_y",
                                               "qoffset_z", "srow_x[0]", "srow_x[1]", "srow_x[2]", "srow_x[3]",
                                               "srow_y[0]", "srow_y[1]", "srow_y[2]", "srow_y[3]", "srow_z[0]",
                                               "srow_z[1]", "srow_z[2]", "srow_z[3]"};
  if (h.version != NiftiVersion::Analyze)
    for (int i = 0; i < 18; ++i)
      if ((i < 6 ? h.qformCode : h.sformCode) > 0 && !std::isfinite(h.orientation[i]))
        return Error{name, kOrientation[i], "must be finite, got " + text(h.orientation[i])};
  type = nullptr;
  for (const DataType& t : kTypes)
    if (t.code == h.datatype) type = &t;
  if (!type) {
    const char* refused = refusedTypeName(h.datatype);
    return Error{name, "datatype",
                 refused ? std::string("only real scalar voxels are supported, got ") + refused
                         : "unknown " + std::string(versionName(h)) + " datatype " + std::to_string(h.datatype)};
  }
  if (h.bitpix != 8 * type->bytes)
    return Error{name, "bitpix",
                 "must be " + std::to_string(8 * type->bytes) + " for datatype " + type->name + ", got " +
                     std::to_string(h.bitpix)};
  return std::nullopt;
}

}  // namespace

bool isOwnNiftiFile(const fs::path& file) {
  const std::string ext = lowerExtension(file);
  if (ext == ".hdr" || ext == ".img") return true;
  if (ext != ".nii" && ext != ".nii.gz") return false;
  const std::optional<NiftiHeader> h = readNiftiHeader(file.string());
  return h && h->version == NiftiVersion::Nifti2;
}

Result<Volume> readOwnNifti(const fs::path& file, const ReadOptions& options) {
  const std::string ext = lowerExtension(file);
  const bool pairFile = ext == ".hdr" || ext == ".img";
  const fs::path headerFile = ext == ".img" ? partner(file, ".hdr") : file;
  const std::string name = headerFile.string();
  std::error_code ec;
  if (!fs::exists(headerFile, ec)) return Error{name, "", "no such file (the header of " + file.string() + ")"};
  const std::optional<NiftiHeader> header = readNiftiHeader(name);
  if (!header)
    return Error{name, "sizeof_hdr",
                 "not a NIfTI-1, NIfTI-2 or ANALYZE 7.5 header (sizeof_hdr must be 348 or 540, either byte order)"};
  NiftiHeader h = *header;
  if (pairFile && !h.pair)
    return Error{name, "magic", std::string("a single-file ") + versionName(h) + " header (n+1/n+2) in a .hdr"};
  if (!pairFile && h.pair)
    return Error{name, "magic", std::string("a ") + versionName(h) + " pair header (ni1/ni2) in a single .nii file"};
  const DataType* type = nullptr;
  if (auto e = checkHeader(name, h, type)) return *e;
  const fs::path dataFile = pairFile ? partner(headerFile, ".img") : headerFile;
  if (!fs::exists(dataFile, ec))
    return Error{
        dataFile.string(), "",
        std::string("no such file: the voxels of the ") + versionName(h) + " header " + name + " belong in it"};
  glm::ivec3 dims(1);
  for (int d = 0; d < std::min<int>(3, int(h.dim[0])); ++d) dims[d] = int(h.dim[d + 1]);
  const int frames = h.dim[0] >= 4 ? int(h.dim[4]) : 1;
  if (auto e = checkFrameChoice(name, options.frame, frames)) return *e;
  double slope = 1.0, inter = 0.0;
  const bool scaled = scaling(h, slope, inter);
  const ScalarType target = targetOf(h.datatype, scaled);
  VolumeGeometry g;
  g.dims = dims;
  const uint64_t frameVoxels = uint64_t(g.voxelCount());
  const uint64_t outBytes = g.byteCount(scalarTypeBytes(target));
  const uint64_t nativeBytes = g.byteCount(uint64_t(type->bytes));
  // Peak: one native frame and the result (two results for a MIP: the running max and a frame).
  const uint64_t peak = outBytes > (std::numeric_limits<uint64_t>::max() - nativeBytes) / 2
                            ? std::numeric_limits<uint64_t>::max()
                            : nativeBytes + outBytes * (options.frame == kFrameMip ? 2 : 1);
  if (auto e = checkBudget(name, dims, target, peak, options)) return *e;
  // A degenerate sform (a zero column, as some writers leave it) falls back to the qform, as in
  // the NIfTI-1 path (engine/io/volume_io_itk.cpp).
  auto usable = [](const VolumeGeometry& v) {
    for (int d = 0; d < 3; ++d)
      if (!(v.spacingMm[d] > 0) || !std::isfinite(v.spacingMm[d]) || !(std::fabs(glm::determinant(v.direction)) > 1e-6))
        return false;
    return true;
  };
  g = niftiGeometry(h, dims);
  if (!usable(g) && h.sformCode > 0) {
    NiftiHeader qformOnly = h;
    qformOnly.sformCode = 0;
    g = niftiGeometry(qformOnly, dims);
  }
  if (!usable(g)) return Error{name, "srow_x", "the affine is singular (a voxel axis has no length)"};
  // All of the voxel block must be present, every frame of it.
  const uint64_t offset = uint64_t(h.voxOffset);
  const uint64_t need = nativeBytes * uint64_t(frames);
  const int64_t got = readGzAt(dataFile.string(), offset, nullptr, need);
  if (got < 0) return Error{dataFile.string(), "voxels", "corrupt compressed data"};
  if (uint64_t(got) < need)
    return Error{dataFile.string(), "voxels",
                 "file truncated: " + std::to_string(need) + " voxel bytes (" + std::to_string(frames) +
                     (frames == 1 ? " frame" : " frames") + " of " + std::to_string(dims.x) + "x" +
                     std::to_string(dims.y) + "x" + std::to_string(dims.z) + " " + type->name +
                     ") expected after byte " + std::to_string(offset) + ", file holds " + std::to_string(got)};
  try {
    std::vector<uint8_t> native(nativeBytes), out(outBytes), frame;
    const int first = options.frame == kFrameMip ? 0 : options.frame;
    const int last = options.frame == kFrameMip ? frames - 1 : options.frame;
    for (int f = first; f <= last; ++f) {
      if (readGzAt(dataFile.string(), offset + nativeBytes * uint64_t(f), native.data(), nativeBytes) !=
          int64_t(nativeBytes))
        return Error{dataFile.string(), "voxels", "read failed"};
      std::vector<uint8_t>& dst = f == first ? out : frame;
      dst.resize(outBytes);
      convert(h.datatype, native.data(), dst.data(), size_t(frameVoxels), h.swapped, target, scaled, slope, inter);
      if (f != first) maxInto(target, frame.data(), out.data(), int64_t(frameVoxels));
    }
    Volume v(g, target, std::move(out), file.filename().string());
    FrameAxis axis;
    axis.count = frames;
    axis.spacing = frames > 1 && std::isfinite(h.pixdim[4]) ? h.pixdim[4] : 0.0;
    axis.units = frames > 1 ? niftiTimeUnits(h.xyztUnits) : "";
    axis.chosen = frames > 1 ? options.frame : 0;
    v.setFrames(axis);
    return v;
  } catch (const std::bad_alloc&) {
    return Error{name, "", "out of memory while reading"};
  }
}

}  // namespace seed::detail
