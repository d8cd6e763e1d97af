// SPDX-License-Identifier: MIT
// `bench`'s compositor loop figures (issue 13): the re-composite of one TF through the scalar loop
// and through each SIMD target this CPU runs, in the same run, with the bytes the loop reads per
// visited sample against the memory bandwidth measured here.
#include <algorithm>
#include <cstring>
#include <numeric>
#include <vector>

#include "app/cli_commands.h"

#include <nlohmann/json.hpp>
#include "engine/base/parallel.h"
#include "engine/base/timing.h"
#include "engine/render/compositor.h"
#include "engine/render/compositor_simd.h"
#include "engine/render/simd_targets.h"

namespace seed::cli {

using json = nlohmann::json;

namespace {
bool sameImage(const Image& a, const Image& b) {
  return a.pixels.size() == b.pixels.size() &&
         std::memcmp(a.pixels.data(), b.pixels.data(), a.pixels.size() * sizeof(glm::vec4)) == 0;
}
}  // namespace

json compositorLoops(const SampleCache& cache, const Shading& shading, const MapSettings& maps, int threads,
                     int repeats) {
  json out = json::object();
  Image scalarImage;
  Compositor::enableSimd(false);
  int64_t visited = 0;
  bool half = false;
  {
    const Compositor c(cache, shading, maps);
    out["scalar_ms"] = medianMs(repeats, [&] { c.compositeAll(scalarImage, threads); });
    half = c.halfShading();
    out["scalar_shading_table"] = half ? "half" : "float";
    visited = c.lastSamplesVisited();
  }
  if (half) {  // the same loop over the float table
    Compositor::enableHalfShading(false);
    const Compositor c(cache, shading, maps);
    Image image;
    const double ms = medianMs(repeats, [&] { c.compositeAll(image, threads); });
    Compositor::enableHalfShading(true);
    out["float_table"] = {{"ms", ms}, {"identical_to_scalar", sameImage(image, scalarImage)}};
  }
  Compositor::enableSimd(true);
  json targets = json::object();
  for (const int64_t t : simdTargets()) {
    forceSimdTarget(t);
    const Compositor c(cache, shading, maps);
    if (!c.simd()) break;  // this scene takes the scalar path (a matte or a seedling)
    Image image;
    const double ms = medianMs(repeats, [&] { c.compositeAll(image, threads); });
    targets[simdTargetName(t)] = {{"ms", ms}, {"identical_to_scalar", sameImage(image, scalarImage)}};
  }
  forceSimdTarget(0);
  Compositor::enableSimd(false);  // the default: what a TF change uses
  out["simd"] = targets;
  out["simd_best_target"] = simdTargetName();  // what the SIMD loop would dispatch to here
  out["visited_samples"] = visited;
  // Bytes read per visited sample from the cache's channels (value u8, normal u16, gradient u8);
  // the LUTs stay in cache. The bandwidth is a threaded read of a 256 MiB buffer, same run.
  const double bytesPerSample = 3.0 + (maps.transfer.usesGradient() ? 1.0 : 0.0);
  std::vector<uint64_t> buffer((256u << 20) / sizeof(uint64_t), 1);
  std::vector<uint64_t> sums(64, 0);
  const double readMs = medianMs(5, [&] {
    parallelFor(int64_t(buffer.size()), threads, 1 << 20, [&](int64_t b, int64_t e) {
      const uint64_t s = std::accumulate(buffer.begin() + b, buffer.begin() + e, uint64_t(0));
      sums[size_t(b >> 20) % sums.size()] += s;
    });
  });
  const double bandwidth = double(buffer.size() * sizeof(uint64_t)) / (readMs * 1e-3);  // B/s
  out["bytes_per_visited_sample"] = bytesPerSample;
  out["bandwidth_gb_s"] = bandwidth / 1e9;
  out["bandwidth_floor_ms"] = double(visited) * bytesPerSample / bandwidth * 1e3;
  // Wall time of the default (scalar) loop on the session's threads.
  out["ns_per_visited_sample"] = visited > 0 ? double(out["scalar_ms"]) * 1e6 / double(visited) : 0.0;
  out["checksum"] = int(sums[0] & 1);  // keeps the read from being optimised away
  return out;
}

}  // namespace seed::cli
