// SPDX-License-Identifier: MIT
#include "engine/io/volume_io.h"

#include "engine/base/atomic_file.h"
#include "engine/io/nifti_family.h"

#include <unistd.h>

#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <new>
#include <optional>
#include <string>
#include <system_error>
#include <vector>

namespace seed {
namespace {

namespace fs = std::filesystem;

constexpr const char* kCh2Path = "/usr/share/mricron/templates/ch2.nii.gz";
constexpr const char* kCh2Package = "mricron-data";
constexpr const char* kBrainsmallPath = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den";
constexpr const char* kBrainsmallPackage = "libvolpack1-dev";

// VolPack .den: 29 int16 fields, one int32 voxel count, then u8 voxels (x fastest).
constexpr int16_t kDenVersion = 1;
constexpr int16_t kDenVersionSwapped = 0x0100;
constexpr size_t kDenShorts = 29;
constexpr size_t kDenHeaderBytes = kDenShorts * 2 + 4;
constexpr size_t kDenMapLenIndex = 25;  // map_len[0..2] after version and 8 triples

uint16_t swap16(uint16_t v) { return uint16_t((v >> 8) | (v << 8)); }
uint32_t swap32(uint32_t v) { return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24); }

// Reads exactly `size` bytes at `offset`; the caller has checked the file size.
bool readBytes(const fs::path& file, uint64_t offset, uint8_t* dst, uint64_t size) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return false;
  in.seekg(std::streamoff(offset));
  in.read(reinterpret_cast<char*>(dst), std::streamsize(size));
  return in.good() || (in.eof() && uint64_t(in.gcount()) == size);
}

std::string dimsText(const glm::ivec3& d) {
  return std::to_string(d.x) + "x" + std::to_string(d.y) + "x" + std::to_string(d.z);
}

std::string packageFor(const fs::path& file) {
  if (file == fs::path(kCh2Path)) return kCh2Package;
  if (file == fs::path(kBrainsmallPath)) return kBrainsmallPackage;
  return {};
}

// Formats users have that we do not read, by extension: named in the refusal.
const char* refusedFormat(const fs::path& file) {
  std::string name = file.filename().string();
  for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  auto endsWith = [&](const char* tail) {
    const size_t n = std::strlen(tail);
    return name.size() >= n && name.compare(name.size() - n, n, tail) == 0;
  };
  if (endsWith(".head") || endsWith(".brik") || endsWith(".brik.gz")) return "AFNI BRIK/HEAD";
  if (endsWith(".par") || endsWith(".rec")) return "Philips PAR/REC";
  if (endsWith(".mgh") || endsWith(".mgz")) return "FreeSurfer MGH/MGZ";
  if (endsWith(".v")) return "ECAT 7";
  if (endsWith(".gii") || endsWith(".gii.gz") || endsWith(".gii.bz2")) return "GIfTI (a surface, not a volume)";
  if (endsWith(".trk") || endsWith(".tck")) return "a tractography streamline file (TrackVis/MRtrix), not a volume";
  if (endsWith(".dcm.gz")) return "gzip-compressed DICOM (gunzip it first)";
  return nullptr;
}

}  // namespace

Result<Volume> readVolume(const fs::path& file, const ReadOptions& options) {
  std::error_code ec;
  const fs::file_status status = fs::status(file, ec);
  if (!fs::exists(status)) {
    const std::string package = packageFor(file);
    return Error{file.string(), "",
                 package.empty() ? "no such file" : "no such file (install the Debian package " + package + ")"};
  }
  if (fs::is_directory(status)) return detail::readWithItk(file, options);
  const std::string ext = detail::lowerExtension(file);
  if (ext == ".den") return readDenVolume(file, options);
  if (detail::isOwnNiftiFile(file)) return detail::readOwnNifti(file, options);
  if (ext == ".nii" || ext == ".nii.gz" || ext == ".nrrd" || ext == ".nhdr" || ext == ".mha" || ext == ".mhd" ||
      ext == ".mnc" || ext == ".dcm" || detail::isDicomDir(file))
    return detail::readWithItk(file, options);
  if (const char* format = refusedFormat(file))
    return Error{file.string(), "", std::string(format) + " is not supported (docs/user-guide.md lists the formats)"};
  return Error{file.string(), "",
               "unknown volume format '" + ext +
                   "'; expected .nii, .nii.gz, .hdr/.img, .nrrd, .nhdr, .mha, .mhd, .mnc, .dcm, DICOMDIR, .den or a "
                   "DICOM directory (headerless data: use a raw spec)"};
}

Result<Volume> readRawVolume(const fs::path& file, const RawSpec& spec, const ReadOptions& options) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) return Error{name, "", "no such file"};
  for (int d = 0; d < 3; ++d) {
    if (spec.dims[d] < 1)
      return Error{name, "dims[" + std::to_string(d) + "]",
                   "each dimension must be >= 1, got " + std::to_string(spec.dims[d])};
    if (!(spec.spacingMm[d] > 0.0) || !std::isfinite(spec.spacingMm[d]))
      return Error{name, "spacing[" + std::to_string(d) + "]",
                   "voxel spacing must be > 0 and finite, got " + std::to_string(spec.spacingMm[d])};
  }
  VolumeGeometry g;
  g.dims = spec.dims;
  g.spacingMm = spec.spacingMm;
  const uint64_t voxelBytes = g.byteCount(scalarTypeBytes(spec.type));  // saturating
  if (auto e = detail::checkBudget(name, g.dims, spec.type, voxelBytes, options)) return *e;
  const uint64_t fileBytes = fs::file_size(file, ec);
  if (ec) return Error{name, "", "cannot get file size: " + ec.message()};
  const uint64_t expected = spec.headerBytes + voxelBytes;
  if (fileBytes < expected)
    return Error{name, "voxels",
                 "file truncated: " + std::to_string(spec.headerBytes) + " header + " + std::to_string(voxelBytes) +
                     " voxel bytes (" + dimsText(g.dims) + " " + scalarTypeName(spec.type) + ") expected, file has " +
                     std::to_string(fileBytes) + " bytes"};
  if (fileBytes > expected)
    return Error{name, "voxels",
                 "file has " + std::to_string(fileBytes - expected) + " trailing bytes: " + std::to_string(expected) +
                     " bytes expected (" + dimsText(g.dims) + " " + scalarTypeName(spec.type) + "), file has " +
                     std::to_string(fileBytes) + "; check dims, type and header bytes"};
  try {
    std::vector<uint8_t> bytes(voxelBytes);
    if (!readBytes(file, spec.headerBytes, bytes.data(), voxelBytes)) return Error{name, "voxels", "read failed"};
    const bool swap = spec.bigEndian != (std::endian::native == std::endian::big);
    const size_t width = scalarTypeBytes(spec.type);
    if (swap && width == 2) {
      for (size_t i = 0; i < bytes.size(); i += 2) std::swap(bytes[i], bytes[i + 1]);
    } else if (swap && width == 4) {
      for (size_t i = 0; i < bytes.size(); i += 4) {
        uint32_t v;
        std::memcpy(&v, &bytes[i], 4);
        v = swap32(v);
        std::memcpy(&bytes[i], &v, 4);
      }
    }
    return Volume(g, spec.type, std::move(bytes), file.filename().string());
  } catch (const std::bad_alloc&) {
    return Error{name, "", "out of memory while reading"};
  }
}

Result<Volume> readDenVolume(const fs::path& file, const ReadOptions& options) {
  const std::string name = file.string();
  std::error_code ec;
  if (!fs::exists(file, ec)) {
    const std::string package = packageFor(file);
    return Error{name, "",
                 package.empty() ? "no such file" : "no such file (install the Debian package " + package + ")"};
  }
  const uint64_t fileBytes = fs::file_size(file, ec);
  if (ec) return Error{name, "", "cannot get file size: " + ec.message()};
  if (fileBytes < kDenHeaderBytes)
    return Error{name, "header",
                 "file truncated: a .den header needs " + std::to_string(kDenHeaderBytes) + " bytes, file has " +
                     std::to_string(fileBytes)};
  std::array<uint8_t, kDenHeaderBytes> raw{};
  if (!readBytes(file, 0, raw.data(), raw.size())) return Error{name, "header", "read failed"};
  std::array<int16_t, kDenShorts> fields{};
  std::memcpy(fields.data(), raw.data(), kDenShorts * 2);
  uint32_t mapLength;
  std::memcpy(&mapLength, raw.data() + kDenShorts * 2, 4);
  bool swap = false;
  if (fields[0] == kDenVersion) {
    swap = false;
  } else if (fields[0] == kDenVersionSwapped) {
    swap = true;
  } else {
    return Error{name, "map_version",
                 "not a VolPack .den file: map_version must be 1, got " + std::to_string(fields[0])};
  }
  if (swap) {
    for (int16_t& f : fields) f = int16_t(swap16(uint16_t(f)));
    mapLength = swap32(mapLength);
  }
  glm::ivec3 dims;
  for (int d = 0; d < 3; ++d) {
    dims[d] = fields[kDenMapLenIndex + d];
    if (dims[d] < 1)
      return Error{name, "map_len[" + std::to_string(d) + "]",
                   "each dimension must be >= 1, got " + std::to_string(dims[d])};
  }
  const uint64_t voxels = uint64_t(dims.x) * uint64_t(dims.y) * uint64_t(dims.z);
  if (uint64_t(int32_t(mapLength)) != voxels || int32_t(mapLength) < 0)
    return Error{name, "map_length",
                 "inconsistent header: map_length " + std::to_string(int32_t(mapLength)) + " != map_len product " +
                     dimsText(dims) + " = " + std::to_string(voxels)};
  if (auto e = detail::checkBudget(name, dims, ScalarType::U8, voxels, options)) return *e;
  const uint64_t available = fileBytes - kDenHeaderBytes;
  if (available < voxels)
    return Error{name, "voxels",
                 "file truncated: " + std::to_string(voxels) + " voxel bytes expected after the " +
                     std::to_string(kDenHeaderBytes) + "-byte header, file has " + std::to_string(available)};
  try {
    std::vector<uint8_t> bytes(voxels);
    if (!readBytes(file, kDenHeaderBytes, bytes.data(), voxels)) return Error{name, "voxels", "read failed"};
    VolumeGeometry g;
    g.dims = dims;
    return Volume(g, ScalarType::U8, std::move(bytes), file.filename().string());
  } catch (const std::bad_alloc&) {
    return Error{name, "", "out of memory while reading"};
  }
}

Status writeVolume(const Volume& volume, const fs::path& file) {
  if (detail::lowerExtension(file) == ".den") return writeDenVolume(volume, file);
  return detail::writeWithItk(volume, file);
}

Status writeDenVolume(const Volume& volume, const fs::path& file) {
  const std::string name = file.string();
  if (volume.type() != ScalarType::U8)
    return Error{name, "type", std::string(".den holds uint8 voxels only, volume is ") + scalarTypeName(volume.type())};
  const glm::ivec3 d = volume.dims();
  if (d.x > std::numeric_limits<int16_t>::max() || d.y > std::numeric_limits<int16_t>::max() ||
      d.z > std::numeric_limits<int16_t>::max())
    return Error{name, "dims", ".den dimensions must be <= 32767, volume is " + dimsText(d)};
  if (volume.geometry().voxelCount() > std::numeric_limits<int32_t>::max())
    return Error{name, "dims", ".den holds at most 2^31-1 voxels, volume is " + dimsText(d)};
  // Version, then orig/extr/map min, max, len triples (whole grid, no extraction), warps = 0.
  std::array<int16_t, kDenShorts> fields{};
  fields[0] = kDenVersion;
  for (int block = 0; block < 3; ++block) {
    const int base = 1 + block * 9;
    for (int a = 0; a < 3; ++a) {
      fields[base + a] = 0;
      fields[base + 3 + a] = int16_t(d[a] - 1);
      fields[base + 6 + a] = int16_t(d[a]);
    }
  }
  fields[28] = 0;
  const int32_t mapLength = int32_t(volume.geometry().voxelCount());
  Result<AtomicFile> out = AtomicFile::create(file);
  if (!out) return out.error();
  if (Status st = out->write(std::string_view(reinterpret_cast<const char*>(fields.data()), kDenShorts * 2)); !st)
    return st;
  if (Status st = out->write(std::string_view(reinterpret_cast<const char*>(&mapLength), 4)); !st) return st;
  const VoxelBytes voxels = volume.bytes();
  if (Status st = out->write(std::string_view(reinterpret_cast<const char*>(voxels.data()), voxels.size())); !st)
    return st;
  return out->commit();
}

fs::path resolveAlias(const std::string& alias) {
  // The Debian paths are fixed; when absent, readVolume names the file and its package.
  if (alias == "ch2") return kCh2Path;
  if (alias == "brainsmall") return kBrainsmallPath;
  return {};
}

namespace detail {

// ".nii.gz" counts as one extension; lower case.
std::string lowerExtension(const fs::path& file) {
  std::string name = file.filename().string();
  for (char& c : name) c = char(std::tolower(static_cast<unsigned char>(c)));
  if (name.size() > 7 && name.compare(name.size() - 7, 7, ".nii.gz") == 0) return ".nii.gz";
  const size_t dot = name.find_last_of('.');
  return dot == std::string::npos || dot == 0 ? std::string() : name.substr(dot);
}

bool isDicomDir(const fs::path& file) {
  std::string name = file.filename().string();
  for (char& c : name) c = char(std::toupper(static_cast<unsigned char>(c)));
  std::error_code ec;
  return name == "DICOMDIR" && fs::is_regular_file(file, ec);
}

std::optional<Error> checkBudget(const std::string& name, const glm::ivec3& dims, ScalarType type, uint64_t bytes,
                                 const ReadOptions& options) {
  if (bytes <= options.memoryBudgetBytes) return std::nullopt;
  return Error{name, "dims",
               std::to_string(dims.x) + "x" + std::to_string(dims.y) + "x" + std::to_string(dims.z) + " " +
                   scalarTypeName(type) + " voxels need " + std::to_string(bytes) +
                   " bytes, over the memory budget of " + std::to_string(options.memoryBudgetBytes) + " bytes"};
}

}  // namespace detail

}  // namespace seed
