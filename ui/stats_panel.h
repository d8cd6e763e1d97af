// SPDX-License-Identifier: MIT
#pragma once
// Cache statistics and per-stage timings, display only.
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

}  // namespace seed::ui
