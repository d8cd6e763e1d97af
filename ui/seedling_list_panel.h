// SPDX-License-Identifier: MIT
#pragma once
// The per-seedling list of the playback panel: tint swatch, voxel count, select, add, remove.
// Edits the session's seedlings in place; the app reacts to the action (each seedling has its
// own distance channel, so add and remove mean a cache rebuild).
#include <cstdint>
#include <vector>

#include "engine/grow/growth.h"

namespace seed::ui {

struct SeedlingListAction {
  enum Kind { None, Add, Remove, Select } kind = None;
  int index = -1;  // the added, removed or selected seedling
};

// `voxels[i]` is seedling i's shown voxel count (missing entries show 0). Add appends
// `prototype` and selects it; remove erases the selected one; clicking a row selects it.
// `selected` stays in [-1, size) (-1 only when the list is empty).
SeedlingListAction editSeedlingList(const char* id, std::vector<Seedling>& seedlings, int& selected,
                                    const std::vector<int64_t>& voxels, const Seedling& prototype);

// A distinct tint for the i-th seedling (a fixed palette, cycled).
glm::vec3 seedlingTint(int index);

}  // namespace seed::ui
