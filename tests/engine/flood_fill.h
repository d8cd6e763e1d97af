// SPDX-License-Identifier: MIT
#pragma once
// The growth tests' oracle: a plain 26-neighbour flood fill from `seed` over voxels where
// inside(linear index) holds. The seed is in the set always (as Growth grows it), or only when
// inside when seedAlways is false.
#include <cstdint>
#include <deque>
#include <vector>

#include <glm/glm.hpp>

namespace seed::testing {

template <typename Inside>
std::vector<uint8_t> floodFill(glm::ivec3 d, glm::ivec3 seed, Inside inside, bool seedAlways = true) {
  std::vector<uint8_t> in(size_t(d.x) * d.y * d.z, 0);
  auto idx = [&](glm::ivec3 p) { return (int64_t(p.z) * d.y + p.y) * d.x + p.x; };
  if (!seedAlways && !inside(idx(seed))) return in;
  std::deque<glm::ivec3> q{seed};
  in[idx(seed)] = 1;
  while (!q.empty()) {
    const glm::ivec3 p = q.front();
    q.pop_front();
    for (int dz = -1; dz <= 1; ++dz)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
          const glm::ivec3 n = p + glm::ivec3(dx, dy, dz);
          if (n.x < 0 || n.y < 0 || n.z < 0 || n.x >= d.x || n.y >= d.y || n.z >= d.z) continue;
          if (in[idx(n)] || !inside(idx(n))) continue;
          in[idx(n)] = 1;
          q.push_back(n);
        }
  }
  return in;
}

}  // namespace seed::testing
