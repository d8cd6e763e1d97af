// SPDX-License-Identifier: MIT
#pragma once
// Where a reader puts a volume's voxels (internal to engine/io). In this process they go to a
// heap vector; in the reader child (engine/io/isolated_read.h) to the shared memory the parent
// maps, so a volume read straight into its buffer is written once, in place, and never copied.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "engine/io/volume.h"

namespace seed {

// A writable block of voxel bytes on its way into a Volume; move-only.
class VoxelBuffer {
 public:
  VoxelBuffer() = default;
  explicit VoxelBuffer(std::vector<uint8_t> heap);
  // Bytes held elsewhere (a mapping): `owner` keeps them alive and frees them with the last copy.
  VoxelBuffer(std::shared_ptr<void> owner, uint8_t* data, size_t size);
  VoxelBuffer(VoxelBuffer&& other) noexcept;
  VoxelBuffer& operator=(VoxelBuffer&& other) noexcept;
  VoxelBuffer(const VoxelBuffer&) = delete;
  VoxelBuffer& operator=(const VoxelBuffer&) = delete;

  uint8_t* data() { return data_; }
  size_t size() const { return size_; }
  // The Volume that owns these bytes from now on (Volume's checks: size == voxels * type size).
  Volume intoVolume(const VolumeGeometry& geometry, ScalarType type, std::string name) &&;

 private:
  std::vector<uint8_t> heap_;
  std::shared_ptr<void> owner_;
  uint8_t* data_ = nullptr;
  size_t size_ = 0;
};

// The seam between a reader and the memory its Volume lives in. Not thread-safe: one reader.
class VoxelAllocator {
 public:
  virtual ~VoxelAllocator() = default;
  // `bytes` writable bytes (zeroed). Throws std::bad_alloc when they cannot be had; the readers'
  // IO boundary turns that into an Error naming the file.
  virtual VoxelBuffer allocate(size_t bytes) = 0;
};

// In-process reads: a std::vector per call.
class HeapVoxels final : public VoxelAllocator {
 public:
  VoxelBuffer allocate(size_t bytes) override;
};

}  // namespace seed
