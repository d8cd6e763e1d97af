// SPDX-License-Identifier: MIT
#pragma once
// The workbench's model and its worker: the loaded session, the sampler, the current sample
// cache, the seedlings' growth timelines, and one worker thread that builds caches, composites,
// grows and records. The GUI thread posts value snapshots (versioned requests) and commands and
// polls results; it never waits for the worker. Images are published by swapping a
// shared_ptr<const Image>. The worker is the one owner of growth: Growth timelines played into
// the cache's distance channels by GrowthPlayer (exact for any step, checkpointed).
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "engine/base/progress.h"
#include "engine/grow/growth.h"
#include "engine/grow/growth_player.h"
#include "engine/grow/priority.h"
#include "engine/io/image.h"
#include "engine/io/video_writer.h"
#include "engine/render/compositor.h"
#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"
#include "engine/scene/session.h"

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

// Add/Remove change the number of distance channels: the cache is rebuilt with one channel per
// seedling and every timeline is replayed into it.
enum class GrowCommand { None, Grow, Pause, Step, Reset, Scrub, Add, Remove, RecordStart, RecordStop };

struct GrowRequest {
  GrowCommand command = GrowCommand::None;
  int seedling = 0;         // index into the session's seedlings (not for Add / Record*)
  GrowthSettings settings;  // Grow, Step: the seedling's current settings
  int voxelsPerStep = 200;  // Grow: voxels per image; Step: one batch of this many
  int64_t scrubStep = 0;    // Scrub: voxels to show; Step: grow until this many (0: one batch)
  std::string videoFile;    // RecordStart
};

struct SeedlingStatus {
  int64_t timelineSteps = 0;  // recorded voxels
  int64_t shownStep = 0;      // voxels applied to the cache's channel
  std::string stop;           // why its growth stopped (growthStopName), empty while it can grow
};

struct WorkerStatus {
  bool building = false;  // a long task with a progress fraction runs
  std::string task;       // what it is ("building the sample cache", ...)
  double buildFraction = 0;
  bool idle = true;                  // nothing pending, not growing
  bool cacheMatchesRequest = false;  // the last request needs no rebuild
  std::string error;
  std::optional<CacheStats> stats;
  double castMs = 0, distanceMs = 0, compositeMs = 0;
  int64_t raysTouched = 0;
  std::vector<SeedlingStatus> seedlings;
  int growingSeedling = -1;
  bool growing = false;
  std::string growthStatus;
  bool recording = false;
  int64_t framesRecorded = 0;
  std::string recordStatus;
  std::optional<ViewGeometry> view;  // of the current cache
  float maxDistanceMm = 0;
  bool hasVesselness = false;
};

struct PublishedImage {
  std::shared_ptr<const Image> image;
  uint64_t version = 0;         // increases with every publish
  uint64_t requestVersion = 0;  // the request version this image reflects
  bool preview = false;         // a low-resolution stand-in while the cache builds
};

class Workbench {
 public:
  // Opens SESSION.json, a volume or an alias ("phantom") and starts the worker (which shows a
  // preview, then builds the first cache). Blocks while the volume loads: call it off the GUI thread.
  static Result<std::unique_ptr<Workbench>> open(const std::string& arg,
                                                 const std::vector<std::string>& overrides = {});
  ~Workbench();
  Workbench(const Workbench&) = delete;

  const LoadedSession& loaded() const { return loaded_; }
  const Sampler& sampler() const { return *sampler_; }

  // GUI thread: post the current values. A request that needs a rebuild (camera, step,
  // transparent range, lights, gradient channel) is held until rebuild().
  uint64_t post(const RenderRequest& request);
  void rebuild();
  void cancelBuild();
  void grow(const GrowRequest& request);
  bool needsRebuild(const RenderRequest& request) const;

  PublishedImage latest() const;
  WorkerStatus status() const;
  // Shown growth voxels of all seedlings (GUI markers), at most maxCount, evenly sampled.
  std::vector<glm::ivec3> seedlingVoxels(int64_t maxCount) const;

  // Value and depth along the pixel's ray: the first sample where accumulated TF opacity exceeds
  // 0.5 (the visible surface), or the maximum value when none does.
  struct Probe {
    bool hit = false;
    float value = 0, depthMm = 0;
    glm::vec3 voxel{0.0f};
  };
  Probe probe(const ViewGeometry& view, const Sampling& sampling, const TransferFunction& tf, int x, int y) const;

 private:
  Workbench() = default;
  struct Track {
    std::optional<Growth> growth;
    GrowthPlayer player{0};
    bool withVesselness = false;    // growth_ borrows vesselness_
    std::vector<glm::ivec3> shown;  // voxels of the shown steps (markers), guarded by m_
  };
  void run();
  void preview(const RenderRequest& r);
  void previewPose(const RenderRequest& r);
  bool buildCache(const RenderRequest& r);
  void compositeAll(const RenderRequest& r);
  void compositeDirty(const RenderRequest& r, const DirtyRays& dirty, double distanceMs);
  bool ensureGrowth(int i, const GrowthSettings& settings);
  bool ensureVesselness();
  void growTo(const RenderRequest& r, int i, const GrowthSettings& settings, int64_t target);
  void seek(const RenderRequest& r, int i, int64_t step);
  void record(bool start, const std::string& file);
  void publish(uint64_t requestVersion, bool preview = false);
  void setError(const std::string& e);
  int64_t checkpointEvery() const;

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

  // Worker-owned (tracks_[i].shown also read by the GUI under m_).
  std::unique_ptr<SampleCache> cache_;
  Image work_;
  std::vector<Track> tracks_;
  std::unique_ptr<PriorityField> vesselness_;
  bool growing_ = false;
  GrowRequest growSettings_;
  std::optional<VideoWriter> video_;
  std::string videoFile_;
  uint64_t previewedVersion_ = 0;  // the request shown by previewPose
  std::thread worker_;
};

}  // namespace seed::gui
