// SPDX-License-Identifier: MIT
#pragma once
// The image of a sample cache while it builds (issue 13): each row the build finishes is
// composited right away from that row's own samples (value and normal codes, gradients) with the
// maps' TF tables (bakeLuts), the shading table (SampleCache::shadingLut) and the seed mattes
// (evalMatte), front to back with the same early termination, so a finished preview row equals
// the final composite's row. Rows arrive coarse to fine (coarseToFineRows: every 16th, then the
// rest top to bottom); a snapshot fills each unfinished row from the nearest finished one, so
// the picture is whole early.
// Left out: seedling mattes and tints (a new cache's distance channels are empty until the scene
// replays the timelines), so with grown seedlings the preview is the image without them.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <vector>

#include "engine/io/image.h"
#include "engine/render/render_settings.h"
#include "engine/render/sample_cache.h"

namespace seed {

class CachePreview {
 public:
  CachePreview();
  ~CachePreview();
  CachePreview(const CachePreview&) = delete;

  // What to composite: the shading, the TF and seeds of `maps` (its seedlings are ignored) and
  // the render mode (side by side: the composite with the MIP beside it, twice as wide).
  // Call before the build it watches.
  void setMaps(const Shading& shading, const MapSettings& maps, RenderMode mode);
  // Points options.start and options.rowDone at this preview, which must outlive the build.
  void attachTo(CacheBuildOptions& options);
  // Tests: each row's hook then sleeps this long (ms, >= 0), so a GUI test can catch a build.
  void setRowDelayMs(double ms) { rowDelayMs_ = ms; }

  // Any thread, while the build runs (lock-free for the build's threads; a mutex against start).
  int rowsDone() const { return rowsDone_.load(std::memory_order_acquire); }
  // Rows in the first, coarsest pass (every kCoarsestRowStride-th row): once that many are done,
  // every row of a snapshot lies within about half a stride of a finished one. 0 before start.
  int coarsePassRows() const { return coarsePass_.load(std::memory_order_acquire); }
  // Finished rows as composited, each other row a copy of the nearest finished row (the one
  // above on a tie); an empty image before the first row. rowsIncluded: the finished rows it
  // holds. O(pixels).
  Image snapshot(int* rowsIncluded = nullptr) const;
  // Per row, whether it is finished (the image's height entries; empty before the build starts).
  std::vector<bool> finishedRows() const;

 private:
  void start(const SampleCache& cache);
  void addRow(const CacheRow& row);
  glm::vec4 compositeRay(const CacheRow& row, int x, uint64_t s, uint32_t firstRun) const noexcept;
  glm::vec4 mipRay(const CacheRow& row, uint64_t s, uint64_t end) const noexcept;

  // Settings (setMaps), then what start() takes from the cache; read-only during the rows.
  Shading shading_;
  MapSettings maps_;
  RenderMode mode_ = RenderMode::Composite;
  double rowDelayMs_ = 0;
  std::unique_ptr<ViewGeometry> view_;
  std::shared_ptr<const ShadingLut> shade_;
  struct Tables;
  std::unique_ptr<Tables> tables_;

  mutable std::mutex m_;  // start() against snapshot()
  Image image_;           // row y is written by the one thread that finished it, then flagged
  std::unique_ptr<std::atomic<uint8_t>[]> done_;
  std::atomic<int> rowsDone_{0}, coarsePass_{0};
};

}  // namespace seed
