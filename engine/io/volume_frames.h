// SPDX-License-Identifier: MIT
#pragma once
// The fourth axis of 4-D files, for the readers (internal to engine/io): which frame to keep,
// or the maximum over all of them, from voxels already in a Volume's scalar type.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/io/volume.h"

namespace seed::detail {

// An Error on "frame" when `chosen` (0-based, or kFrameMip) is not a frame of `count`.
std::optional<Error> checkFrameChoice(const std::string& name, int chosen, int64_t count);
// `all` holds `count` frames of `frameVoxels` voxels of `type`, frame after frame; returns
// frame `chosen`, or the per-voxel maximum (NaN ignored unless every frame is NaN) for kFrameMip.
std::vector<uint8_t> pickFrame(std::vector<uint8_t> all, ScalarType type, int64_t frameVoxels, int count, int chosen);
// `count` frames stored interleaved (voxel after voxel, each with its frames: MINC's time axis as
// ITK gives it, as vector components) reordered frame after frame.
std::vector<uint8_t> framesFromInterleaved(const std::vector<uint8_t>& interleaved, ScalarType type,
                                           int64_t frameVoxels, int count);
// acc[i] = max(acc[i], frame[i]) over `n` voxels of `type` (a NaN loses to any number).
void maxInto(ScalarType type, const uint8_t* frame, uint8_t* acc, int64_t n);
// The time units of NIfTI's xyzt_units (bits 3..5): "s", "ms", "us", "Hz", "ppm", "rad/s", or "".
std::string niftiTimeUnits(int32_t xyztUnits);

}  // namespace seed::detail
