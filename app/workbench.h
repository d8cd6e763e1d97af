// SPDX-License-Identifier: MIT
#pragma once
// The workbench's worker: one thread that drives the engine's Scene (engine/scene/scene.h: the
// same assembly of cache, mattes and growth every CLI command uses) and records videos. The GUI
// thread posts value snapshots (versioned requests) and commands and polls results; it never
// waits for the worker. Images are published by swapping a shared_ptr<const Image>.
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "engine/base/progress.h"
#include "engine/io/image.h"
#include "engine/io/video_writer.h"
#include "engine/render/sampler.h"
#include "engine/scene/scene.h"
#include "engine/scene/session.h"
#include "engine/scene/tf_preset.h"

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
// ExportMask writes the seedlings' label map (engine/scene/seedling_mask.h) on the worker, which
// owns the scene; WorkerStatus::maskExports counts the answers.
enum class GrowCommand { None, Grow, Pause, Step, Reset, Scrub, Add, Remove, RecordStart, RecordStop, ExportMask };

struct GrowRequest {
  GrowCommand command = GrowCommand::None;
  int seedling = 0;           // index into the session's seedlings (not for Add / Record*)
  GrowthSettings settings{};  // Grow, Step: the seedling's current settings
  int voxelsPerStep = 200;    // Grow: voxels per image; Step: one batch of this many
  int64_t scrubStep = 0;      // Scrub: voxels to show; Step: grow until this many (0: one batch)
  std::string videoFile{};    // RecordStart
  std::string maskFile{};     // ExportMask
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
  std::vector<NamedBytes> memory;  // Scene::memory() after the last update
  uint64_t maskExports = 0;        // ExportMask requests answered; maskStatus says how the last went
  std::string maskStatus;
};

// Every seedling's shown voxels (Scene::shownVoxelIndices): the slice views' overlays.
struct SeedlingMembers {
  uint64_t version = 0;                                              // grows with every change
  std::shared_ptr<const std::vector<std::vector<uint32_t>>> voxels;  // per seedling; may be null
};

struct PublishedImage {
  std::shared_ptr<const Image> image;  // null before the first image
  uint64_t version = 0;                // increases with every publish
  uint64_t requestVersion = 0;         // the request version this image reflects
  bool preview = false;                // the progressive image of a cache still building
  int previewRows = 0;                 // its finished rows (the others copy the nearest one)
};

class Workbench {
 public:
  // Opens SESSION.json, a volume or an alias ("phantom") and starts the worker (which builds the
  // first cache, its image shown as it grows). Blocks while the volume loads: call it off the GUI thread.
  // `presets` (ParaView presets, engine/scene/tf_preset.h) are added to the session, the first active.
  static Result<std::unique_ptr<Workbench>> open(const std::string& arg, const std::vector<std::string>& overrides = {},
                                                 const std::vector<NamedTransferFunction>& presets = {});
  // The same for `session` with another frame of its 4-D dataset (the frame slider): the volume
  // is read again and a new Scene made from it, as for any dataset change. Blocks like open().
  static Result<std::unique_ptr<Workbench>> reopenFrame(const LoadedSession& current, const Session& session,
                                                        int frame);
  ~Workbench();
  Workbench(const Workbench&) = delete;

  const LoadedSession& loaded() const { return loaded_; }
  const Sampler& sampler() const { return scene_->sampler(); }  // immutable: any thread
  // `edit` (the GUI's values) with each seedling's timeline as the worker holds it (shown voxels,
  // and the settings it grew with as history), so the saved session re-opens to the live image.
  Session sessionForSave(const Session& edit) const;

  // GUI thread: post the current values. A request that needs a rebuild (camera, step,
  // transparent range, lights, gradient channel) is held until rebuild().
  uint64_t post(const RenderRequest& request);
  void rebuild();
  void cancelBuild();
  void grow(const GrowRequest& request);
  bool needsRebuild(const RenderRequest& request) const;

  // The newest image. While a cache builds, once its coarsest rows are done: a snapshot of the
  // build's progressive image (cache_preview.h), taken here on the caller's thread when rows
  // were added since the last call (O(pixels); for big images at most one snapshot per 8 times
  // its own cost, so snapshot and upload stay a small part of the frames); the final image
  // replaces it. A cancelled or failed build leaves the image published before it.
  PublishedImage latest();
  WorkerStatus status() const;
  // Shown growth voxels of all seedlings (GUI markers), at most maxCount, evenly sampled.
  std::vector<glm::ivec3> seedlingVoxels(int64_t maxCount) const;
  // Republished (a new version) when a seedling's shown count, settings or the seedling count
  // changed; O(shown voxels) on the worker then, O(1) here.
  SeedlingMembers seedlingMembers() const;

  // Value and depth along the pixel's ray (engine probeRay; reads only the sampler).
  using Probe = Scene::Probe;
  Probe probe(const ViewGeometry& view, const Sampling& sampling, const TransferFunction& tf, int x, int y) const;

 private:
  static Result<std::unique_ptr<Workbench>> start(LoadedSession loaded);  // the worker on a loaded session
  Workbench() = default;
  void run();
  Session sessionFor(const RenderRequest& r) const;  // the scene's session with the GUI's values
  void rebuildScene(const Session& next, uint64_t version);
  void apply(const GrowRequest& g, const RenderRequest& r, bool& growthImage);
  void afterGrowth();  // markers and timelines for the GUI thread
  void record(bool start, const std::string& file);
  void exportMask(const std::string& file);
  void publish(uint64_t requestVersion);
  void setError(const std::string& e);

  LoadedSession loaded_;
  std::unique_ptr<Scene> scene_;  // worker-owned after open()

  mutable std::mutex m_;
  std::condition_variable cv_;
  RenderRequest request_;
  uint64_t requestVersion_ = 0, doneVersion_ = 0;
  bool rebuildRequested_ = true;
  std::vector<GrowRequest> growQueue_;
  bool quit_ = false;
  PublishedImage published_;
  std::shared_ptr<CachePreview> building_;              // the running build's preview, else null
  int previewRows_ = 0;                                 // finished rows in the last snapshot of it
  std::chrono::steady_clock::time_point nextSnapshot_;  // none before (big images: see latest())
  uint64_t buildRequest_ = 0;                           // the request version the build serves
  WorkerStatus status_;
  Progress progress_;

  // Guarded by m_: what the GUI thread reads of the scene.
  std::vector<glm::ivec3> markers_;  // shown seedling voxels, evenly sampled
  std::vector<Seedling> timelines_;  // the scene's seedlings (shownVoxels, history, growth)
  SeedlingMembers members_;

  // Worker-owned.
  Image work_;
  std::vector<std::pair<int64_t, GrowthSettings>> membersKey_;  // what members_ was made from
  bool growing_ = false;
  GrowRequest growSettings_;
  std::optional<VideoWriter> video_;
  std::string videoFile_;
  std::thread worker_;
};

}  // namespace seed::gui
