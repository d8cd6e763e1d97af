// SPDX-License-Identifier: MIT
#pragma once
// A 3-D scalar volume as loaded: native voxel type, grid geometry, value statistics.
// Immutable after construction; shared as std::shared_ptr<const Volume>.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace seed {

enum class ScalarType : uint8_t { U8, I16, U16, F32 };
const char* scalarTypeName(ScalarType t);  // "uint8", "int16", "uint16", "float32"
size_t scalarTypeBytes(ScalarType t);

// Where a file's world coordinates come from: NIfTI's xform codes (scanner, aligned, talairach,
// mni_152, template), a NRRD/MetaImage/DICOM header (scanner), or none given (voxel grid only:
// phantoms, .den, raw, NIfTI with both codes 0, where the world is nibabel's default affine).
enum class WorldFrame : uint8_t { Unknown, Scanner, Aligned, Talairach, Mni152, Template };
const char* worldFrameName(WorldFrame f);  // "unknown", "scanner", "aligned", ...

// World coordinates are RAS millimetres (x to the patient's Right, y Anterior, z Superior), as
// nibabel and Slicer show them; ITK's LPS is converted at the ITK boundary. Voxel indices are
// 0-based: voxel (i, j, k) sits at originMm + direction * (spacingMm * (i, j, k)).
struct VolumeGeometry {
  glm::ivec3 dims{0};         // voxels along i, j, k; each >= 1
  glm::dvec3 spacingMm{1.0};  // each > 0
  glm::dvec3 originMm{0.0};   // RAS position of voxel (0,0,0)
  glm::dmat3 direction{1.0};  // columns: unit RAS directions of the i, j, k axes
  WorldFrame frame = WorldFrame::Unknown;
  bool operator==(const VolumeGeometry&) const = default;
  // Saturates at INT64_MAX (three dims near 2^21 and up overflow int64; found by fuzzing);
  // 0 when a dim is < 1, as a reader may ask before it validated them.
  int64_t voxelCount() const;
  // voxelCount() * bytesPerVoxel, saturating at UINT64_MAX: what a reader checks against a budget.
  uint64_t byteCount(uint64_t bytesPerVoxel) const;
};

// The fourth axis of a 4-D file (time points of fMRI or time-resolved MRA, echoes, ...) and
// which of its frames a Volume holds. A 3-D file has one frame.
inline constexpr int kFrameMip = -1;  // FrameAxis::chosen: the maximum over all frames, per voxel
struct FrameAxis {
  int count = 1;         // frames in the file, >= 1
  double spacing = 0.0;  // between frames, in `units` (NIfTI pixdim[4], MINC's time step); 0 = not given
  std::string units;     // "s", "ms", "us", "Hz", "ppm", "rad/s", or "" when the file does not say
  int chosen = 0;        // the frame read, 0-based, or kFrameMip
  bool operator==(const FrameAxis&) const = default;
};

struct Histogram {
  double minValue = 0, maxValue = 0;  // bin range (the finite value range)
  std::vector<uint64_t> counts;       // equal-width bins over [minValue, maxValue]
};

// A read-only view of a volume's voxel bytes, read like a vector (data, size, iteration,
// comparison) and convertible to one (a copy).
class VoxelBytes {
 public:
  using value_type = uint8_t;
  using const_iterator = const uint8_t*;
  using iterator = const_iterator;
  VoxelBytes() = default;
  VoxelBytes(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  const uint8_t* data() const { return data_; }
  size_t size() const { return size_; }
  bool empty() const { return size_ == 0; }
  const uint8_t* begin() const { return data_; }
  const uint8_t* end() const { return data_ + size_; }
  uint8_t operator[](size_t i) const { return data_[i]; }
  operator std::vector<uint8_t>() const { return std::vector<uint8_t>(begin(), end()); }
  bool operator==(const VoxelBytes& o) const;

 private:
  const uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

class Volume {
 public:
  // Takes ownership of `bytes` (x fastest, then y, then z), native-endian, of `type`.
  // SEED_CHECKs that bytes.size() == voxelCount * scalarTypeBytes(type) and dims >= 1.
  Volume(VolumeGeometry geometry, ScalarType type, std::vector<uint8_t> bytes, std::string name);
  // Shares bytes held elsewhere (a mapping of the reader process's shared memory): `owner`
  // keeps them alive and frees them with the last copy of it. Same checks as above.
  Volume(VolumeGeometry geometry, ScalarType type, std::shared_ptr<const void> owner, const uint8_t* data, size_t size,
         std::string name);
  static Volume fromFloats(VolumeGeometry geometry, const std::vector<float>& values, std::string name);

  Volume(Volume&&) = default;
  Volume& operator=(Volume&&) = default;
  Volume(const Volume&) = delete;
  Volume& operator=(const Volume&) = delete;

  const VolumeGeometry& geometry() const { return geometry_; }
  const glm::ivec3& dims() const { return geometry_.dims; }
  const glm::dvec3& spacingMm() const { return geometry_.spacingMm; }
  ScalarType type() const { return type_; }
  const std::string& name() const { return name_; }
  VoxelBytes bytes() const { return {data_, size_}; }

  int64_t index(int i, int j, int k) const { return (int64_t(k) * geometry_.dims.y + j) * geometry_.dims.x + i; }
  // Native value converted to double; NaN/Inf float voxels come back as they are.
  double at(int64_t index) const;
  double at(int i, int j, int k) const { return at(index(i, j, k)); }

  // Range over finite voxels; {0,0} when none is finite. nonFiniteCount counts NaN/Inf voxels.
  double minValue() const { return min_; }
  double maxValue() const { return max_; }
  int64_t nonFiniteCount() const { return nonFinite_; }
  const Histogram& histogram() const { return histogram_; }  // 256 bins over [min, max]

  // All voxels as float, NaN/Inf replaced by minValue() (defined samples everywhere).
  std::vector<float> toFloats() const;

  // The file's fourth axis and the frame this volume holds (readers set it before sharing).
  const FrameAxis& frames() const { return frames_; }
  void setFrames(FrameAxis frames) { frames_ = std::move(frames); }

 private:
  void computeStatistics();
  VolumeGeometry geometry_;
  ScalarType type_;
  std::vector<uint8_t> owned_;          // the bytes, unless they are shared
  std::shared_ptr<const void> shared_;  // the owner of shared bytes
  const uint8_t* data_ = nullptr;       // owned_.data() or the shared bytes
  size_t size_ = 0;
  std::string name_;
  double min_ = 0, max_ = 0;
  int64_t nonFinite_ = 0;
  Histogram histogram_;
  FrameAxis frames_;
};

}  // namespace seed
