// SPDX-License-Identifier: MIT
#pragma once
// The workbench's model and its worker: the loaded session, the sampler, the current sample
// cache, and one worker thread that builds caches, composites and grows seedlings. The GUI thread
// posts value snapshots (versioned requests) and polls results; it never waits for the worker.
// Images are published by swapping a shared_ptr<const Image>.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/compositor.h"
#include "engine/image.h"
#include "engine/progress.h"
#include "engine/sample_cache.h"
#include "engine/sampler.h"
#include "engine/session.h"
#include "app/workbench_growth.h"

namespace seed::gui {

// Everything the worker needs for the next image, copied from the GUI's values.
struct RenderRequest {
  CameraPose camera;
  Sampling sampling;
  Shading shading;
  MapSettings maps;
  RenderMode mode = RenderMode::Composite;
  bool operator==(const RenderRequest&) const = default;
};

enum class GrowCommand { None, Grow, Pause, Step, Reset, Scrub };

struct GrowRequest {
  GrowCommand command = GrowCommand::None;
  GrowthSettingsPtr settings;   // required for Grow and Step
  int voxelsPerStep = 200;
  int64_t scrubStep = 0;   // Scrub: voxels to show; Step: grow until this many (0: one batch)
};

struct WorkerStatus {
  bool building = false;
  double buildFraction = 0;
  bool idle = true;                  // nothing pending, not growing
  bool cacheMatchesRequest = false;  // the last request needs no rebuild
  std::string error;
  std::optional<CacheStats> stats;
  double castMs = 0, distanceMs = 0, compositeMs = 0;
  int64_t raysTouched = 0;
  int64_t timelineSteps = 0, shownStep = 0;
  bool growing = false;
  std::string growthStatus;
  std::optional<ViewGeometry> view;  // of the current cache
  float maxDistanceMm = 0;
};

struct PublishedImage {
  std::shared_ptr<const Image> image;
  uint64_t version = 0;       // increases with every publish
  uint64_t requestVersion = 0;  // the request version this image reflects
};

class Workbench {
 public:
  // Opens SESSION.json, a volume or an alias ("phantom") and starts the worker (which builds the
  // first cache). Blocks while the volume loads and the sampler is prepared.
  static Result<std::unique_ptr<Workbench>> open(const std::string& arg, const std::vector<std::string>& overrides = {});
  ~Workbench();
  Workbench(const Workbench&) = delete;

  LoadedSession& loaded() { return loaded_; }
  const Sampler& sampler() const { return *sampler_; }

  // GUI thread: post the current values. A request that needs a rebuild (camera, step,
  // transparent range, lights, gradient channel) is held until rebuild() unless autoRebuild.
  uint64_t post(const RenderRequest& request);
  void rebuild();
  void cancelBuild();
  void grow(const GrowRequest& request);
  bool needsRebuild(const RenderRequest& request) const;

  PublishedImage latest() const;
  WorkerStatus status() const;
  // Growth voxels recorded so far (GUI markers), sampled every `stride`.
  std::vector<glm::ivec3> seedlingVoxels(int64_t maxCount) const;

  // Value and depth along the pixel's ray: the first sample where accumulated TF opacity exceeds
  // 0.5 (the visible surface), or the maximum value when none does. Uses the GUI's view copy.
  struct Probe {
    bool hit = false;
    float value = 0, depthMm = 0;
    glm::vec3 voxel{0.0f};
  };
  Probe probe(const ViewGeometry& view, const Sampling& sampling, const TransferFunction& tf, int x, int y) const;

 private:
  Workbench() = default;
  void run();
  bool buildCache(const RenderRequest& r);
  void compositeAll(const RenderRequest& r);
  void stepGrowth(const RenderRequest& r, const GrowRequest& g, int64_t target);
  void scrubTo(const RenderRequest& r, int64_t step);
  void publish(uint64_t requestVersion);

  LoadedSession loaded_;
  std::unique_ptr<Sampler> sampler_;

  mutable std::mutex m_;
  std::condition_variable cv_;
  RenderRequest request_;
  uint64_t requestVersion_ = 0, doneVersion_ = 0;
  bool rebuildRequested_ = true;
  std::vector<GrowRequest> growQueue_;
  bool quit_ = false;
  PublishedImage published_;
  WorkerStatus status_;
  Progress progress_;

  // Worker-owned.
  std::unique_ptr<SampleCache> cache_;
  Image work_;
  std::unique_ptr<GrowthRunner> growth_;
  int64_t applied_ = 0;   // timeline voxels applied to the cache's distance channel
  bool growing_ = false;
  GrowRequest growSettings_;
  std::vector<glm::ivec3> grownVoxels_;  // guarded by m_ (GUI reads for markers)
  std::thread worker_;
};

}  // namespace seed::gui
