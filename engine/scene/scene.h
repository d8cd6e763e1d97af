// SPDX-License-Identifier: MIT
#pragma once
// A session made live: the one place that turns a Session into a sampler, cache channels, map
// settings, seedling growth and the image. Every front end (the workbench's worker, every CLI
// command, the studies) drives a Scene, so what the CLI renders is what the GUI shows.
//
// Edits are values: edit(next) takes the whole next Session and says what it will cost
// (SceneWork); update() does that work and no more. Growth is the exception, since a timeline
// is recorded state: grow() and show() move one seedling's timeline and keep the session's
// shownVoxels and history current, so session() saved at any time re-opens to the same image.
// Not thread-safe: one thread drives a Scene (the workbench's worker, or the CLI's main thread).
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/progress.h"
#include "engine/grow/growth.h"
#include "engine/grow/growth_player.h"
#include "engine/grow/priority.h"
#include "engine/io/image.h"
#include "engine/render/cache_preview.h"
#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"
#include "engine/scene/session.h"

namespace seed {

// The least work an edit needs, in increasing cost.
enum class SceneWork : uint8_t {
  None,         // nothing shown changed
  DirtyRays,    // distance channels moved, or a seed changed inside its spheres: only those rays
  Recomposite,  // maps changed (TF, mattes, seeds, lights' colours, render mode): every ray, no cast
  Redistance,   // the distance range changed (distanceRangeMm), or a matte reaches past its
                // channel's reach (SampleCache::distanceReach): only the distance channels are
                // re-encoded, by replaying the timelines; every ray re-composited, no cast
  Rebuild,      // the cache no longer fits (camera, step, transparent range, baked shading,
                // gradient channel or seedling count): re-cast, replay timelines
};
const char* sceneWorkName(SceneWork work);

struct SceneTimings {
  double castMs = 0;        // last cache build
  double vesselnessMs = 0;  // once, when a seedling first weights vesselness
  double compositeMs = 0;   // last update's compositing
  double redistanceMs = 0;  // last re-encoding of the distance channels (Redistance)
  int64_t raysTouched = 0;  // by the last update
};

// One growth or seek of one seedling.
struct GrowReport {
  int64_t added = 0;  // voxels grown by this call (0 for a seek)
  double growMs = 0, distanceMs = 0;
  int64_t raysChanged = 0;
  int64_t samplesVisited = 0, samplesChanged = 0;  // distance samples tested / lowered (DirtyRays)
};

struct SceneOptions {
  // false: a scene that only shows (render, cache-stats): the cache gets distance channels only
  // for seedlings that have grown voxels, and grow() is refused.
  bool growable = true;
};

class Scene {
 public:
  // Takes the loaded session; builds the sampler and reads seedlings' imported label maps
  // (fromMask; errors name the map) (the cache and the timelines come with the first update()).
  static Result<std::unique_ptr<Scene>> create(LoadedSession loaded, const SceneOptions& options = {});
  Scene(const Scene&) = delete;

  const Session& session() const { return session_; }
  const LoadedSession& loaded() const { return loaded_; }
  const Sampler& sampler() const { return *sampler_; }
  const SampleCache* cache() const { return cache_ ? &*cache_ : nullptr; }
  const PriorityField* vesselness() const { return vesselness_.get(); }
  const SceneTimings& timings() const { return timings_; }
  // Heap memory by stage, in data-flow order: "volume", "sampler", "vesselness" (once computed),
  // "cache <part>" (CacheStats::parts), "growth, seedling N" (its flags, queue and timeline;
  // N 0-based), "checkpoints, seedling N" (its timeline player's channel snapshots), "images" (composite, MIP and
  // side-by-side buffers). Sums of sizes: cheap, any time.
  std::vector<NamedBytes> memory() const;

  // What taking `next` as the session would cost. The dataset, threads and memory budget are
  // fixed for a scene's life (a new dataset is a new Scene): a change there is SEED_CHECKed.
  SceneWork classify(const Session& next) const;
  // Takes `next` (seedlings' timelines follow their shownVoxels; a new seedling count or growth
  // settings that differ from a timeline's take effect at the shown step). Returns classify().
  SceneWork edit(const Session& next);
  // Does the pending work: with allowRebuild false a needed rebuild waits (returns Rebuild and
  // leaves the image as it was). Errors: the cache over the memory budget, cancel, growth.
  // A rebuild with `preview` composites each row into it as the build finishes it, with the
  // session's shading, TF, seeds and render mode (cache_preview.h: seedlings left out); another
  // thread may snapshot it meanwhile. It must outlive the call.
  Result<SceneWork> update(Progress* progress = nullptr, bool allowRebuild = true, CachePreview* preview = nullptr);
  bool needsRebuild() const { return pending_ == SceneWork::Rebuild || !cache_; }

  // The map settings the image is composited with (ungrown seedlings' mattes off).
  MapSettings mapSettings() const { return maps(); }
  // The session's image in its render mode, current after update(). SideBySide is twice as wide.
  // Composite and MIP return the composited buffer itself (no per-frame copy of the image).
  const Image& image() const {
    return shown_ == RenderMode::Composite ? composite_ : shown_ == RenderMode::Mip ? mip_ : image_;
  }

  // Seedling i grows (with its session settings, from its shown step on; vesselness is computed
  // on first need) until it holds `voxels` voxels or stops. Marks the touched rays dirty.
  Result<GrowReport> grow(int i, int64_t voxels, Progress* progress = nullptr);
  // Shows the first `voxels` voxels of seedling i's recorded timeline (clamped).
  Result<GrowReport> show(int i, int64_t voxels);
  // Clears seedling i's timeline and channel.
  void reset(int i);
  const Growth* growth(int i) const;  // nullptr before its first growth
  int64_t recordedVoxels(int i) const;
  int seedlingCount() const { return int(session_.seedlings.size()); }
  // Shown voxels of every seedling, at most maxCount evenly sampled (markers for views).
  std::vector<glm::ivec3> shownVoxels(int64_t maxCount) const;
  // Seedling i's shown voxels, all of them (linear indices, x fastest, in timeline order; empty
  // before its first growth): the slice views' overlays. O(shown voxels).
  std::vector<uint32_t> shownVoxelIndices(int i) const;

  // Seedlings added at the end or removed by index: one distance channel each, so a rebuild.
  void addSeedling(const Seedling& seedling);
  void removeSeedling(int i);

  // The probe of pixel (x, y) of the current view (see probeRay).
  struct Probe {
    bool hit = false;
    float value = 0, depthMm = 0;
    float opacity = 0;      // the ray's accumulated TF opacity, front to back to its end (no mattes)
    glm::vec3 voxel{0.0f};  // continuous voxel index, 0-based
  };
  Probe probe(int x, int y) const;

 private:
  Scene(LoadedSession loaded, const SceneOptions& options);
  struct Track {
    std::optional<Growth> growth;
    GrowthPlayer player{0};
    bool withVesselness = false;                 // growth borrows vesselness_
    std::optional<SeedlingImport> importedFrom;  // the fromMask `imported` was read from
    std::vector<uint32_t> imported;              // its voxels (linear indices), the timeline's first steps
  };
  Status loadImport(int i);  // reads seedling i's fromMask label map when it changed
  MapSettings maps() const;
  CacheChannels channels() const;
  int64_t checkpointEvery() const;
  Status ensureVesselness(Progress* progress);
  Status ensureGrowth(int i, Progress* progress);
  Status replay(int i, Progress* progress);  // regrow seedling i to its session's timeline
  void composite(bool all);
  Error seedlingError(int i, Error e) const;

  LoadedSession loaded_;
  SceneOptions options_;
  Session session_;  // == loaded_.session after create; follows edits
  std::unique_ptr<Sampler> sampler_;
  std::unique_ptr<PriorityField> vesselness_;
  std::optional<SampleCache> cache_;
  std::vector<Track> tracks_;
  SceneWork pending_ = SceneWork::Rebuild;
  std::vector<uint32_t> dirty_;               // rays to re-composite (sorted, unique)
  Image image_, composite_, mip_;             // image_: side by side only
  RenderMode shown_ = RenderMode::Composite;  // the buffer image() returns, from the last update
  SceneTimings timings_;
};

// The cache channels a session's scene carries: the active TF's gradient, one distance channel
// per seedling (a show-only scene: up to the last grown one) and the distance range. Studies
// that build caches at other sampling settings take their channels from here too.
CacheChannels sceneChannels(const Session& session, bool growable);
// The session's active TF and seeds without seedling mattes: what the oracle renders, and the
// base of a scene's map settings.
MapSettings seedMaps(const Session& session);
// The distance range (mm) the cache's distance channels cover for a session: its
// seedlingCache.maxDistanceMm, or the largest seedling matte radius when that is larger, so no
// radius is ever cut down to the range (the range follows it; see SceneWork::Redistance).
float distanceRangeMm(const Session& session);

// Value and depth along pixel (x, y)'s ray: the first sample where the accumulated opacity of
// `tf` passes 0.5 (the visible surface), else the ray's maximum; and the ray's whole accumulated
// opacity (to its end, or 0.999). Reads only the sampler, so any
// thread may call it while a Scene works.
Scene::Probe probeRay(const Sampler& sampler, const ViewGeometry& view, const Sampling& sampling,
                      const TransferFunction& tf, int x, int y);

}  // namespace seed
