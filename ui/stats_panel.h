// SPDX-License-Identifier: MIT
#pragma once
// Cache statistics and per-stage timings, display only.
#include <vector>

#include "engine/render/sample_cache.h"

namespace seed::ui {

struct StageTimings {
  double castMs = 0;                         // last cache build
  double distanceMs = 0;                     // last applyDistances
  double compositeMs = 0;                    // last composite (all rays or dirty rays)
  int64_t raysTouched = 0;                   // rays re-composited by the last change
  double frameMs = 0;                        // GUI frame time
  double frameMedianMs = 0, frameP95Ms = 0;  // over the recent frames
};

// `stats` may be null (no cache yet).
void showCacheStats(const CacheStats* stats, const StageTimings& timings);
// The memory table of rows by stage (Scene::memory() and the workbench's own): rows named
// "cache <part>" fold into one "sample cache" row, where the first of them was, holding their sum;
// `cache` lists the parts (names without "cache ").
struct MemoryTable {
  uint64_t total = 0;
  std::vector<NamedBytes> rows, cache;
  int cacheAt = -1;  // index of the "sample cache" row, -1 if none
};
MemoryTable memoryTable(const std::vector<NamedBytes>& rows);
// Draws it: the total against the session's memory budget (0: none set), each row in MiB, the
// sample cache as a tree node (open: its parts).
void showMemory(const std::vector<NamedBytes>& rows, uint64_t budgetBytes);

}  // namespace seed::ui
