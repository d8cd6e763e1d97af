// SPDX-License-Identifier: MIT
#include "engine/io/voxel_buffer.h"

#include <utility>

namespace seed {

VoxelBuffer::VoxelBuffer(std::vector<uint8_t> heap) : heap_(std::move(heap)) {
  data_ = heap_.data();
  size_ = heap_.size();
}

VoxelBuffer::VoxelBuffer(std::shared_ptr<void> owner, uint8_t* data, size_t size)
    : owner_(std::move(owner)), data_(data), size_(size) {}

VoxelBuffer::VoxelBuffer(VoxelBuffer&& other) noexcept { *this = std::move(other); }

VoxelBuffer& VoxelBuffer::operator=(VoxelBuffer&& other) noexcept {
  heap_ = std::move(other.heap_);  // a moved vector keeps its data pointer
  owner_ = std::move(other.owner_);
  data_ = std::exchange(other.data_, nullptr);
  size_ = std::exchange(other.size_, 0);
  return *this;
}

Volume VoxelBuffer::intoVolume(const VolumeGeometry& geometry, ScalarType type, std::string name) && {
  const uint8_t* data = std::exchange(data_, nullptr);
  const size_t size = std::exchange(size_, 0);
  if (!owner_) return Volume(geometry, type, std::move(heap_), std::move(name));
  return Volume(geometry, type, std::shared_ptr<const void>(std::move(owner_)), data, size, std::move(name));
}

VoxelBuffer HeapVoxels::allocate(size_t bytes) { return VoxelBuffer(std::vector<uint8_t>(bytes)); }

}  // namespace seed
