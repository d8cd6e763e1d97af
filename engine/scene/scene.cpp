// SPDX-License-Identifier: MIT
#include "engine/scene/scene.h"

#include "engine/io/mask_io.h"

#include <algorithm>
#include <cmath>

#include "engine/base/check.h"
#include "engine/base/timing.h"
#include "engine/render/compositor.h"
#include "engine/render/reference_renderer.h"

namespace seed {
namespace {

bool weightsVesselness(const Seedling& s) {
  if (s.growth.weights.vesselness > 0) return true;
  return std::any_of(s.history.begin(), s.history.end(),
                     [](const GrowthSegment& g) { return g.growth.weights.vesselness > 0; });
}

// Sorted union of ray lists.
void mergeRays(std::vector<uint32_t>& into, const std::vector<uint32_t>& more) {
  if (more.empty()) return;
  if (into.empty()) {
    into = more;
    return;
  }
  std::vector<uint32_t> out;
  out.reserve(into.size() + more.size());
  std::set_union(into.begin(), into.end(), more.begin(), more.end(), std::back_inserter(out));
  into.swap(out);
}

// The settings seedling `s` grows with at timeline step `step` (history, then the current ones).
const GrowthSettings& settingsAt(const Seedling& s, int64_t step) {
  for (const GrowthSegment& seg : s.history)
    if (step < seg.untilVoxels) return seg.growth;
  return s.growth;
}

// The rays a seed edit can change, when the change stays inside the seeds' spheres: each changed
// seed keeps its mn and has no cut-away before or after, and is enabled in both (a matte is the
// max over seeds of mn + (mx - mn) * beta, so outside both spheres the changed seed still gives
// mn). Then only pixels whose rays meet the old or the new sphere change: the screen rectangles
// of the spheres' bounding boxes, a pixel wider. nullopt when the change reaches further.
std::optional<std::vector<uint32_t>> seedEditRays(const std::vector<Seed>& before, const std::vector<Seed>& after,
                                                  const ViewGeometry& view, glm::vec3 spacingMm) {
  if (before.size() != after.size()) return std::nullopt;
  const int w = view.width(), h = view.height();
  std::vector<uint8_t> hit;
  auto addSphere = [&](const Seed& seed) {
    if (seed.radiusMm <= 0) return true;  // beta is 0 everywhere: the seed gives mn everywhere
    const glm::vec3 c = seed.positionVoxel * spacingMm;
    glm::vec2 lo(INFINITY), hi(-INFINITY);
    for (int corner = 0; corner < 8; ++corner) {
      const glm::vec3 d((corner & 1) ? 1.0f : -1.0f, (corner & 2) ? 1.0f : -1.0f, (corner & 4) ? 1.0f : -1.0f);
      const glm::vec3 p = view.project(c + seed.radiusMm * d);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) return false;
      if (view.pose().projection == Projection::Perspective && p.z <= 0) return false;  // behind the eye
      lo = glm::min(lo, glm::vec2(p));
      hi = glm::max(hi, glm::vec2(p));
    }
    const int x0 = std::max(0, int(std::floor(lo.x)) - 1), x1 = std::min(w - 1, int(std::ceil(hi.x)) + 1);
    const int y0 = std::max(0, int(std::floor(lo.y)) - 1), y1 = std::min(h - 1, int(std::ceil(hi.y)) + 1);
    if (hit.empty()) hit.assign(size_t(w) * size_t(h), 0);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) hit[size_t(y) * size_t(w) + size_t(x)] = 1;
    return true;
  };
  for (size_t i = 0; i < before.size(); ++i) {
    const Seed &a = before[i], &b = after[i];
    if (a == b || (!a.enabled && !b.enabled)) continue;
    if (!a.enabled || !b.enabled || a.mn != b.mn || a.cut != CutSide::None || b.cut != CutSide::None)
      return std::nullopt;
    if (!addSphere(a) || !addSphere(b)) return std::nullopt;
  }
  std::vector<uint32_t> rays;
  for (size_t i = 0; i < hit.size(); ++i)
    if (hit[i]) rays.push_back(uint32_t(i));
  return rays;
}

// How far a seedling's distance updates must reach for its matte (SampleCache::distanceReach):
// r + core as the compositor clamps them, and one code step more, so that every sample the matte
// does not read as beta 0 holds its exact code.
float matteReach(const SeedlingMatte& m, const SampleCache& cache) {
  const float maxD = cache.channels().maxDistanceMm;
  const float core = std::clamp(m.coreMm, 0.0f, maxD);
  const float r = std::clamp(m.radiusMm, 0.0f, maxD - core);
  return std::min(maxD, core + r + cache.distanceScale());
}

}  // namespace

const char* sceneWorkName(SceneWork work) {
  switch (work) {
    case SceneWork::None:
      return "none";
    case SceneWork::DirtyRays:
      return "dirty rays";
    case SceneWork::Recomposite:
      return "re-composite";
    case SceneWork::Redistance:
      return "re-encode distances";
    case SceneWork::Rebuild:
      return "rebuild";
  }
  return "?";
}

Scene::Scene(LoadedSession loaded, const SceneOptions& options)
    : loaded_(std::move(loaded)), options_(options), session_(loaded_.session) {}

Result<std::unique_ptr<Scene>> Scene::create(LoadedSession loaded, const SceneOptions& options) {
  std::unique_ptr<Scene> scene(new Scene(std::move(loaded), options));
  scene->sampler_ = std::make_unique<Sampler>(scene->loaded_.volume, scene->session_.threads);
  scene->tracks_.resize(scene->session_.seedlings.size());
  for (int i = 0; i < int(scene->tracks_.size()); ++i) {
    scene->tracks_[i].player = GrowthPlayer(i);
    if (Status st = scene->loadImport(i); !st) return st.error();
  }
  return scene;
}

MapSettings seedMaps(const Session& session) { return MapSettings{session.activeTf(), session.seeds, {}}; }

CacheChannels sceneChannels(const Session& session, bool growable) {
  CacheChannels c;
  c.gradientMagnitude = session.activeTf().usesGradient();
  c.seedlings = int(session.seedlings.size());
  if (!growable) {
    c.seedlings = 0;
    for (int i = 0; i < int(session.seedlings.size()); ++i)
      if (session.seedlings[size_t(i)].shownVoxels > 0) c.seedlings = i + 1;
  }
  c.maxDistanceMm = distanceRangeMm(session);
  return c;
}

Status Scene::loadImport(int i) {
  Seedling& s = session_.seedlings[size_t(i)];
  Track& t = tracks_[size_t(i)];
  if (t.importedFrom == s.fromMask) return okStatus();
  t.growth.reset();
  t.imported.clear();
  t.importedFrom = s.fromMask;
  if (!s.fromMask) return okStatus();
  std::filesystem::path file = s.fromMask->file;
  if (file.is_relative() && !loaded_.sessionFile.empty()) file = loaded_.sessionFile.parent_path() / file;
  MaskSelect select;
  if (s.fromMask->label >= 0) select.label = s.fromMask->label;
  Result<std::vector<uint8_t>> mask = readMaskInGrid(file, loaded_.volume->geometry(), select);
  if (!mask) {
    t.importedFrom.reset();
    Error e = mask.error();
    e.field = "/seedlings/" + std::to_string(i) + "/fromMask" + (e.field.empty() ? "" : " (" + e.field + ")");
    return e;
  }
  for (size_t n = 0; n < mask->size(); ++n)
    if ((*mask)[n]) t.imported.push_back(uint32_t(n));
  // A newly read map is shown whole.
  s.shownVoxels = std::max(s.shownVoxels, int64_t(t.imported.size()));
  return okStatus();
}

MapSettings Scene::maps() const {
  MapSettings m = seedMaps(session_);
  // An ungrown seedling has no distance to show: its matte stays out (it would dim everything to mn).
  const int channels = cache_ ? cache_->channels().seedlings : 0;
  for (int i = 0; i < int(session_.seedlings.size()) && i < channels; ++i) {
    SeedlingMatte matte = session_.seedlings[i].matte;
    if (i >= int(tracks_.size()) || tracks_[i].player.step() == 0) matte.enabled = false;
    m.seedlings.push_back(matte);
  }
  return m;
}

CacheChannels Scene::channels() const { return sceneChannels(session_, options_.growable); }

int64_t Scene::checkpointEvery() const {
  // Each checkpoint costs one byte per kept sample: keep ~100 of them for a 200k-voxel timeline
  // within ~256 MiB, and no closer than 256 steps (a back-scrub replays < checkpointEvery voxels).
  const int64_t kept = cache_ ? cache_->stats().samplesKept : 0;
  const int64_t byBudget = kept > 0 ? int64_t(200000.0 * double(kept) / double(256 << 20)) : 0;
  return std::clamp<int64_t>(byBudget, 256, 20000);
}

SceneWork Scene::classify(const Session& next) const {
  const Session& s = session_;
  SEED_CHECK(next.dataset == s.dataset);
  if (!cache_) return SceneWork::Rebuild;
  const bool gradient = next.activeTf().usesGradient();
  if (!(next.camera == s.camera) || !cache_->compatibleWith(next.sampling, next.shading, next.activeTf()) ||
      next.seedlings.size() != s.seedlings.size() || (gradient && !cache_->channels().gradientMagnitude))
    return SceneWork::Rebuild;
  if (cache_->channels().seedlings > 0 && distanceRangeMm(next) != cache_->channels().maxDistanceMm)
    return SceneWork::Redistance;
  // A matte reaching past what its channel was updated to: the channel's farther codes are stale.
  for (int i = 0; i < int(next.seedlings.size()) && i < cache_->channels().seedlings; ++i)
    if (matteReach(next.seedlings[size_t(i)].matte, *cache_) > cache_->distanceReach(i)) return SceneWork::Redistance;
  SceneWork work = SceneWork::None;
  for (size_t i = 0; i < next.seedlings.size(); ++i)
    if (next.seedlings[i].shownVoxels != s.seedlings[i].shownVoxels ||
        next.seedlings[i].history != s.seedlings[i].history)
      work = SceneWork::DirtyRays;
  if (!(next.activeTf() == s.activeTf()) || !(next.shading == s.shading) || next.renderMode != s.renderMode)
    return SceneWork::Recomposite;
  if (!(next.seeds == s.seeds)) {
    if (!seedEditRays(s.seeds, next.seeds, cache_->view(), sampler_->spacingMm())) return SceneWork::Recomposite;
    work = SceneWork::DirtyRays;
  }
  for (size_t i = 0; i < next.seedlings.size(); ++i)
    if (!(next.seedlings[i].matte == s.seedlings[i].matte)) return SceneWork::Recomposite;
  return work;
}

SceneWork Scene::edit(const Session& next) {
  const SceneWork work = classify(next);
  SEED_CHECK(next.threads == session_.threads);
  if (work == SceneWork::DirtyRays && !(next.seeds == session_.seeds))
    mergeRays(dirty_, *seedEditRays(session_.seeds, next.seeds, cache_->view(), sampler_->spacingMm()));
  // A timeline whose recorded history differs from the next one's is re-grown.
  for (size_t i = 0; i < next.seedlings.size() && i < tracks_.size(); ++i)
    if (next.seedlings[i].history != session_.seedlings[i].history ||
        (tracks_[i].growth && next.seedlings[i].shownVoxels > tracks_[i].growth->size()))
      tracks_[i].growth.reset();
  const size_t had = tracks_.size();
  tracks_.resize(next.seedlings.size());
  for (size_t i = had; i < tracks_.size(); ++i) tracks_[i].player = GrowthPlayer(int(i));
  session_ = next;
  pending_ = std::max(pending_, work);
  return work;
}

Status Scene::ensureVesselness(Progress* progress) {
  if (vesselness_) return okStatus();
  const auto start = Clock::now();
  VesselnessParams params;
  params.threads = session_.threads;
  auto field = std::make_unique<PriorityField>(computeVesselness(*sampler_, params, progress));
  if (cancelled(progress)) return Error{"", "vesselness", "cancelled"};
  vesselness_ = std::move(field);
  timings_.vesselnessMs = msSince(start);
  return okStatus();
}

Error Scene::seedlingError(int i, Error e) const {
  if (e.file.empty()) e.file = loaded_.sessionFile.empty() ? session_.dataset.source : loaded_.sessionFile.string();
  e.field = "/seedlings/" + std::to_string(i) + "/growth" + (e.field.empty() ? "" : "/" + e.field);
  return e;
}

Status Scene::replay(int i, Progress* progress) {
  const Seedling& s = session_.seedlings[size_t(i)];
  Track& t = tracks_[size_t(i)];
  if (weightsVesselness(s))
    if (Status st = ensureVesselness(progress); !st) return st;
  if (Status st = loadImport(i); !st) return st;
  Result<Growth> g = Growth::create(*sampler_, vesselness_.get(), settingsAt(s, 0));
  if (!g) return seedlingError(i, g.error());
  if (!t.imported.empty()) g->adopt(t.imported);
  for (size_t k = 0; k < s.history.size(); ++k) {
    g->advance(std::max<int64_t>(0, s.history[k].untilVoxels - g->size()));
    const GrowthSettings& next = k + 1 < s.history.size() ? s.history[k + 1].growth : s.growth;
    if (!(next == g->settings()))
      if (Status st = g->setSettings(next); !st) return seedlingError(i, st.error());
  }
  g->advance(std::max<int64_t>(0, s.shownVoxels - g->size()));
  t.growth.emplace(std::move(*g));
  t.withVesselness = vesselness_ != nullptr;
  // The channel held another timeline (or none): cleared, then played to the shown step.
  if (cache_) {
    if (t.player.step() > 0) mergeRays(dirty_, cache_->clearDistances(i).rays);
    t.player = GrowthPlayer(i, checkpointEvery());
    const DirtyRays d = t.player.seek(*cache_, t.growth->timeline(), *t.growth, s.shownVoxels, session_.threads);
    mergeRays(dirty_, d.rays);
  }
  return okStatus();
}

Status Scene::ensureGrowth(int i, Progress* progress) {
  Seedling& s = session_.seedlings[size_t(i)];
  Track& t = tracks_[size_t(i)];
  if (!t.growth || (weightsVesselness(s) && !t.withVesselness))
    if (Status st = replay(i, progress); !st) return st;
  // Growing on after a back-scrub continues from the shown step: the timeline past it and the
  // history past it are dropped.
  const int64_t shown = t.player.step();
  if (shown < t.growth->size()) {
    t.growth->truncate(shown);
    t.player.invalidateAfter(shown);
  }
  s.shownVoxels = shown;
  while (!s.history.empty() && s.history.back().untilVoxels > shown) {
    if (s.history.size() == 1 || s.history[s.history.size() - 2].untilVoxels < shown) {
      s.history.back().untilVoxels = shown;
      break;
    }
    s.history.pop_back();
  }
  if (!s.history.empty() && s.history.back().untilVoxels == 0) s.history.pop_back();
  if (!(t.growth->settings() == s.growth)) {
    const GrowthSettings before = t.growth->settings();
    if (Status st = t.growth->setSettings(s.growth); !st) return seedlingError(i, st.error());
    if (shown > 0) s.history.push_back(GrowthSegment{shown, before});
  }
  return okStatus();
}

Result<GrowReport> Scene::grow(int i, int64_t voxels, Progress* progress) {
  SEED_CHECK(i >= 0 && i < seedlingCount());
  if (!cache_) return Error{"", "/seedlings/" + std::to_string(i), "the cache is not built yet"};
  if (i >= cache_->channels().seedlings)
    return Error{"", "/seedlings/" + std::to_string(i), "this scene was opened to show, not to grow"};
  GrowReport report;
  auto start = Clock::now();
  if (Status st = ensureGrowth(i, progress); !st) return st.error();
  Track& t = tracks_[size_t(i)];
  const int64_t before = t.growth->size();
  t.growth->advance(std::max<int64_t>(0, voxels - before));
  report.added = t.growth->size() - before;  // < 0 when leak control pruned
  t.player.invalidateAfter(t.growth->size());
  report.growMs = msSince(start);
  start = Clock::now();
  const DirtyRays d = t.player.seek(*cache_, t.growth->timeline(), *t.growth, t.growth->size(), session_.threads);
  report.distanceMs = msSince(start);
  report.raysChanged = int64_t(d.rays.size());
  report.samplesVisited = d.samplesVisited;
  report.samplesChanged = d.samplesChanged;
  mergeRays(dirty_, d.rays);
  const bool wasEmpty = session_.seedlings[size_t(i)].shownVoxels == 0;
  session_.seedlings[size_t(i)].shownVoxels = t.player.step();
  // The first voxel turns the seedling's matte on: every ray changes, not only the dirty ones.
  pending_ = std::max(pending_, wasEmpty && t.player.step() > 0 ? SceneWork::Recomposite : SceneWork::DirtyRays);
  return report;
}

Result<GrowReport> Scene::show(int i, int64_t voxels) {
  SEED_CHECK(i >= 0 && i < seedlingCount());
  Track& t = tracks_[size_t(i)];
  GrowReport report;
  if (!cache_ || !t.growth) return report;
  const int64_t before = t.player.step();
  const auto start = Clock::now();
  const DirtyRays d = t.player.seek(*cache_, t.growth->timeline(), *t.growth, voxels, session_.threads);
  report.distanceMs = msSince(start);
  report.raysChanged = int64_t(d.rays.size());
  report.samplesVisited = d.samplesVisited;
  report.samplesChanged = d.samplesChanged;
  mergeRays(dirty_, d.rays);
  session_.seedlings[size_t(i)].shownVoxels = t.player.step();
  const bool toggled = (before == 0) != (t.player.step() == 0);
  pending_ = std::max(pending_, toggled ? SceneWork::Recomposite : SceneWork::DirtyRays);
  return report;
}

void Scene::reset(int i) {
  SEED_CHECK(i >= 0 && i < seedlingCount());
  Track& t = tracks_[size_t(i)];
  const bool shown = t.player.step() > 0;
  if (cache_) mergeRays(dirty_, cache_->clearDistances(i).rays);
  t.growth.reset();
  t.player = GrowthPlayer(i, checkpointEvery());
  Seedling& s = session_.seedlings[size_t(i)];
  s.shownVoxels = 0;
  if (!s.history.empty()) s.growth = s.history.front().growth;  // back to how it started
  s.history.clear();
  pending_ = std::max(pending_, shown ? SceneWork::Recomposite : SceneWork::DirtyRays);
}

const Growth* Scene::growth(int i) const {
  return i >= 0 && i < int(tracks_.size()) && tracks_[size_t(i)].growth ? &*tracks_[size_t(i)].growth : nullptr;
}

int64_t Scene::recordedVoxels(int i) const {
  const Growth* g = growth(i);
  return g ? g->size() : 0;
}

void Scene::composite(bool all) {
  const auto start = Clock::now();
  const MapSettings m = maps();
  const RenderMode mode = session_.renderMode;
  const bool wantComposite = mode != RenderMode::Mip, wantMip = mode != RenderMode::Composite;
  const int threads = session_.threads;
  const bool sized = composite_.width == cache_->view().width() && composite_.height == cache_->view().height();
  const bool mipSized = mip_.width == composite_.width && mip_.height == composite_.height;
  if (wantComposite) {
    const Compositor c(*cache_, session_.shading, m, RenderMode::Composite);
    if (all || !sized)
      c.compositeAll(composite_, threads);
    else
      c.compositeRays(dirty_, composite_, threads);
  }
  if (wantMip) {
    const Compositor c(*cache_, session_.shading, m, RenderMode::Mip);
    if (all || !sized || !mipSized)
      c.compositeAll(mip_, threads);
    else
      c.compositeRays(dirty_, mip_, threads);
  }
  // Composite and MIP are shown from their buffers: copying a 512x512 image (4 MiB, a fresh
  // allocation each frame through the conditional's temporary) cost more than a dirty update.
  shown_ = mode;
  if (mode == RenderMode::SideBySide) image_ = hconcat(composite_, mip_);
  timings_.compositeMs = msSince(start);
  timings_.raysTouched = all ? cache_->view().rayCount() : int64_t(dirty_.size());
  dirty_.clear();
}

Result<SceneWork> Scene::update(Progress* progress, bool allowRebuild, CachePreview* preview) {
  SceneWork work = cache_ ? pending_ : SceneWork::Rebuild;
  if (work == SceneWork::Rebuild) {
    if (!allowRebuild) return SceneWork::Rebuild;
    CacheBuildOptions options;
    options.memoryBudgetBytes = session_.memoryBudgetBytes;
    options.threads = session_.threads;
    options.progress = progress;
    if (preview) {
      preview->setMaps(session_.shading, seedMaps(session_), session_.renderMode);
      preview->attachTo(options);
    }
    const auto start = Clock::now();
    const ViewGeometry view(session_.camera, loaded_.volume->geometry());
    Result<SampleCache> built =
        SampleCache::build(*sampler_, view, session_.sampling, session_.shading, channels(), options);
    if (!built) {
      if (cancelled(progress)) return Error{"", "cache", "cancelled"};
      return built.error();
    }
    cache_.emplace(std::move(*built));
    timings_.castMs = msSince(start);
    // Empty channels: updates need reach only as far as each matte reads. A later matte reaching
    // farther re-encodes the channels at the full range (Redistance), so that dragging r up
    // replays the timelines once.
    for (int i = 0; i < cache_->channels().seedlings && i < int(session_.seedlings.size()); ++i)
      cache_->setDistanceReach(i, matteReach(session_.seedlings[size_t(i)].matte, *cache_));
    // A new cache has empty distance channels: each seedling's shown steps are played into its own.
    for (int i = 0; i < int(tracks_.size()); ++i) tracks_[size_t(i)].player = GrowthPlayer(i, checkpointEvery());
    dirty_.clear();
  } else if (work == SceneWork::Redistance) {
    // Only the distance channels change: cleared at the new scale and the full reach, then
    // replayed below (the replay costs what the seedlings' surfaces cost,
    // DistanceUpdates::openFaces).
    const auto start = Clock::now();
    if (Status st = cache_->setDistanceRange(distanceRangeMm(session_)); !st) return st.error();
    for (int i = 0; i < int(tracks_.size()); ++i) tracks_[size_t(i)].player = GrowthPlayer(i, checkpointEvery());
    for (int i = 0; i < int(tracks_.size()); ++i) {
      Track& t = tracks_[size_t(i)];
      const int64_t want = session_.seedlings[size_t(i)].shownVoxels;
      if (i >= cache_->channels().seedlings || !t.growth || want == 0 || want > t.growth->size()) continue;
      t.player.seek(*cache_, t.growth->timeline(), *t.growth, want, session_.threads);
    }
    timings_.redistanceMs = msSince(start);
    dirty_.clear();
  }
  // Timelines brought to the session's shown steps (after a load, a rebuild or an edit).
  for (int i = 0; i < int(tracks_.size()); ++i)
    if (Status st = loadImport(i); !st) return st.error();
  for (int i = 0; i < int(tracks_.size()); ++i) {
    Track& t = tracks_[size_t(i)];
    const int64_t want = session_.seedlings[size_t(i)].shownVoxels;
    if (i >= cache_->channels().seedlings) continue;
    if (t.growth && t.player.step() == want) continue;
    if (!t.growth && want == 0) continue;
    const bool toggled = (t.player.step() == 0) != (want == 0);
    if (!t.growth || want > t.growth->size()) {
      if (Status st = replay(i, progress); !st) return st.error();
    } else {
      const DirtyRays d = t.player.seek(*cache_, t.growth->timeline(), *t.growth, want, session_.threads);
      mergeRays(dirty_, d.rays);
    }
    session_.seedlings[size_t(i)].shownVoxels = t.player.step();
    work = std::max(work, toggled ? SceneWork::Recomposite : SceneWork::DirtyRays);
  }
  if (work >= SceneWork::Recomposite)
    composite(true);
  else if (work == SceneWork::DirtyRays)
    composite(false);
  pending_ = SceneWork::None;
  return work;
}

float distanceRangeMm(const Session& session) {
  float range = session.seedlingMaxDistanceMm;
  for (const Seedling& s : session.seedlings) range = std::max(range, s.matte.radiusMm);
  return range;
}

void Scene::addSeedling(const Seedling& seedling) {
  session_.seedlings.push_back(seedling);
  tracks_.emplace_back();
  tracks_.back().player = GrowthPlayer(int(tracks_.size()) - 1);
  pending_ = SceneWork::Rebuild;
}

void Scene::removeSeedling(int i) {
  SEED_CHECK(i >= 0 && i < seedlingCount());
  session_.seedlings.erase(session_.seedlings.begin() + i);
  tracks_.erase(tracks_.begin() + i);
  pending_ = SceneWork::Rebuild;
}

}  // namespace seed
