// SPDX-License-Identifier: MIT
#include "engine/io/nifti_voxels.h"

#include <algorithm>
#include <vector>

#include "engine/io/volume_frames.h"

namespace seed::detail {
namespace {

// "file truncated" or "corrupt compressed data" when fewer than `need` bytes came back.
std::optional<Error> shortRead(const std::string& name, uint64_t offset, uint64_t need, int64_t got) {
  if (got < 0) return Error{name, "voxels", "corrupt compressed data"};
  if (uint64_t(got) >= need) return std::nullopt;
  return Error{name, "voxels",
               "file truncated: " + std::to_string(need) + " voxel bytes expected after byte " +
                   std::to_string(offset) + ", file holds " + std::to_string(got)};
}

// Reverses the bytes of each `width`-byte value in place (width 1: nothing to do).
void swapEach(uint8_t* p, size_t bytes, size_t width) {
  if (width == 2) {
    for (size_t i = 0; i + 1 < bytes; i += 2) std::swap(p[i], p[i + 1]);
  } else if (width == 4) {
    for (size_t i = 0; i + 3 < bytes; i += 4) {
      std::swap(p[i], p[i + 3]);
      std::swap(p[i + 1], p[i + 2]);
    }
  }
}

// Where the voxels start: vox_offset, except that nifticlib (under ITK) never reads a single
// file's voxels from inside its 348-byte header (vox_offset 0, as some writers leave it, reads
// from byte 348). ANALYZE and pair headers (`pair`) keep theirs.
uint64_t voxelStart(const NiftiHeader& h) {
  const uint64_t offset = uint64_t(h.voxOffset);
  return !h.pair && offset < 348 ? 348 : offset;
}

}  // namespace

std::optional<ScalarType> niftiStoredType(const NiftiHeader& h) {
  if (!(h.sclSlope == 0.0 || (h.sclSlope == 1.0 && h.sclInter == 0.0))) return std::nullopt;
  switch (h.datatype) {
    case 2:
      return ScalarType::U8;
    case 4:
      return ScalarType::I16;
    case 512:
      return ScalarType::U16;
    case kNiftiFloat32:
      return ScalarType::F32;
    default:
      return std::nullopt;
  }
}

Result<VoxelBuffer> readNiftiVoxels(const std::string& name, const NiftiHeader& h, ScalarType type, int64_t frameVoxels,
                                    int frames, int frame, VoxelAllocator& voxels) {
  const uint64_t offset = voxelStart(h);
  const size_t width = scalarTypeBytes(type);
  const uint64_t frameBytes = uint64_t(frameVoxels) * width;
  const uint64_t need = frameBytes * uint64_t(frames);
  if (frames == 1) {  // one pass: the read is the check
    VoxelBuffer out = voxels.allocate(size_t(frameBytes));
    if (auto e = shortRead(name, offset, need, readGzAt(name, offset, out.data(), frameBytes))) return *e;
    if (h.swapped) swapEach(out.data(), out.size(), width);
    return out;
  }
  if (auto e = shortRead(name, offset, need, readGzAt(name, offset, nullptr, need))) return *e;
  if (frame != kFrameMip) {
    VoxelBuffer out = voxels.allocate(size_t(frameBytes));
    const uint64_t at = offset + frameBytes * uint64_t(frame);
    if (auto e = shortRead(name, at, frameBytes, readGzAt(name, at, out.data(), frameBytes))) return *e;
    if (h.swapped) swapEach(out.data(), out.size(), width);
    return out;
  }
  std::vector<uint8_t> all(static_cast<size_t>(need));
  if (auto e = shortRead(name, offset, need, readGzAt(name, offset, all.data(), need))) return *e;
  if (h.swapped) swapEach(all.data(), all.size(), width);
  return VoxelBuffer(pickFrame(std::move(all), type, frameVoxels, frames, kFrameMip));
}

std::optional<Error> checkNiftiVoxelBlock(const std::string& name, const NiftiHeader& h, uint64_t voxelCount) {
  const uint64_t offset = voxelStart(h);
  const uint64_t need = voxelCount * uint64_t(std::max<int16_t>(h.bitpix, 8) / 8);
  return shortRead(name, offset, need, readGzAt(name, offset, nullptr, need));
}

}  // namespace seed::detail
