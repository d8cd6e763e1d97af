// SPDX-License-Identifier: MIT
#include "app/workbench.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/reference_renderer.h"

namespace seed::gui {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

}  // namespace

Result<std::unique_ptr<Workbench>> Workbench::open(const std::string& arg, const std::vector<std::string>& overrides) {
  Result<LoadedSession> ls = openSessionOrVolume(arg, overrides);
  if (!ls) return ls.error();
  std::unique_ptr<Workbench> wb(new Workbench());
  wb->loaded_ = std::move(*ls);
  wb->sampler_ = std::make_unique<Sampler>(wb->loaded_.volume, wb->loaded_.session.threads);
  const Session& s = wb->loaded_.session;
  wb->request_ = RenderRequest{s.camera, s.sampling, s.shading, MapSettings{s.activeTf(), s.seeds, {}}};
  wb->requestVersion_ = 1;
  wb->worker_ = std::thread([w = wb.get()] { w->run(); });
  return wb;
}

Workbench::~Workbench() {
  {
    std::lock_guard lk(m_);
    quit_ = true;
    progress_.cancel = true;
  }
  cv_.notify_all();
  if (worker_.joinable()) worker_.join();
}

uint64_t Workbench::post(const RenderRequest& r) {
  std::lock_guard lk(m_);
  if (!(r == request_)) {
    request_ = r;
    ++requestVersion_;
    cv_.notify_all();
  }
  return requestVersion_;
}

void Workbench::rebuild() {
  std::lock_guard lk(m_);
  rebuildRequested_ = true;
  progress_.cancel = false;
  cv_.notify_all();
}

void Workbench::cancelBuild() { progress_.cancel = true; }

void Workbench::grow(const GrowRequest& g) {
  std::lock_guard lk(m_);
  growQueue_.push_back(g);
  cv_.notify_all();
}

bool Workbench::needsRebuild(const RenderRequest& r) const {
  std::lock_guard lk(m_);
  if (!status_.view) return false;
  return !(status_.view->pose() == r.camera) || !status_.cacheMatchesRequest;
}

PublishedImage Workbench::latest() const {
  std::lock_guard lk(m_);
  return published_;
}

WorkerStatus Workbench::status() const {
  std::lock_guard lk(m_);
  WorkerStatus s = status_;
  s.building = status_.building;
  s.buildFraction = progress_.fraction.load();
  return s;
}

std::vector<glm::ivec3> Workbench::seedlingVoxels(int64_t maxCount) const {
  std::lock_guard lk(m_);
  if (int64_t(grownVoxels_.size()) <= maxCount) return grownVoxels_;
  std::vector<glm::ivec3> out;
  const double stride = double(grownVoxels_.size()) / double(maxCount);
  for (int64_t i = 0; i < maxCount; ++i) out.push_back(grownVoxels_[size_t(double(i) * stride)]);
  return out;
}

Workbench::Probe Workbench::probe(const ViewGeometry& view, const Sampling& sampling, const TransferFunction& tf,
                                  int x, int y) const {
  Probe p;
  if (x < 0 || y < 0 || x >= view.width() || y >= view.height()) return p;
  const Ray ray = view.ray(x, y);
  if (!ray.hits()) return p;
  const glm::vec3 spacing = sampler_->spacingMm();
  const float step = stepMm(sampling, spacing);
  const int n = sampleCount(ray, step);
  float acc = 0, best = -INFINITY, bestT = ray.tNear;
  for (int k = 0; k < n; ++k) {
    const float t = ray.tNear + (float(k) + 0.5f) * step;
    const glm::vec3 voxel = (ray.originMm + t * ray.dirMm) / spacing;
    const float v = sampler_->value(voxel);
    if (v > best) best = v, bestT = t;
    if (sampling.transparent.contains(v)) continue;
    acc += (1.0f - acc) * correctOpacity(evalOpacity(tf, v), sampling.stepVoxels);
    if (acc > 0.5f) {
      best = v, bestT = t;
      break;
    }
  }
  p.hit = true;
  p.value = best;
  p.depthMm = bestT - ray.tNear;
  p.voxel = (ray.originMm + bestT * ray.dirMm) / spacing;
  return p;
}

bool Workbench::buildCache(const RenderRequest& r) {
  {
    std::lock_guard lk(m_);
    status_.building = true;
    progress_.fraction = 0;
  }
  const Session& s = loaded_.session;
  CacheChannels channels;
  channels.gradientMagnitude = r.maps.transfer.usesGradient();
  channels.seedlings = 1;
  CacheBuildOptions options;
  options.memoryBudgetBytes = s.memoryBudgetBytes;
  options.threads = s.threads;
  options.progress = &progress_;
  const auto start = Clock::now();
  const ViewGeometry view(r.camera, loaded_.volume->geometry());
  Result<SampleCache> built = SampleCache::build(*sampler_, view, r.sampling, r.shading, channels, options);
  const double ms = msSince(start);
  std::lock_guard lk(m_);
  status_.building = false;
  if (!built) {
    status_.error = progress_.cancel ? "cache build cancelled" : built.error().file + ": " + built.error().field + ": " + built.error().reason;
    progress_.cancel = false;
    return false;
  }
  cache_ = std::make_unique<SampleCache>(std::move(*built));
  status_.error.clear();
  status_.castMs = ms;
  status_.stats = cache_->stats();
  status_.view = cache_->view();
  status_.maxDistanceMm = cache_->channels().maxDistanceMm;
  // A new cache has empty distances: re-apply the shown part of the timeline.
  if (growth_ && applied_ > 0) {
    DistanceUpdates u;
    u.voxels.reserve(size_t(applied_));
    for (int64_t i = 0; i < applied_; ++i) u.voxels.push_back(growth_->voxel(i));
    cache_->applyDistances(u, s.threads);
  }
  return true;
}

void Workbench::compositeAll(const RenderRequest& r) {
  const auto start = Clock::now();
  Compositor(*cache_, r.shading, r.maps, r.mode).compositeAll(work_, loaded_.session.threads);
  std::lock_guard lk(m_);
  status_.compositeMs = msSince(start);
  status_.raysTouched = cache_->view().rayCount();
}

void Workbench::publish(uint64_t requestVersion) {
  auto image = std::make_shared<const Image>(work_);
  std::lock_guard lk(m_);
  published_.image = std::move(image);
  ++published_.version;
  published_.requestVersion = requestVersion;
}

void Workbench::stepGrowth(const RenderRequest& r, const GrowRequest& g, int64_t target) {
  // Grows to `target` timeline voxels (beyond the shown ones) and applies them.
  if (applied_ < growth_->size()) growth_->truncate(applied_);
  std::string error;
  if (g.settings && !growth_->sameSettings(*g.settings) && !growth_->setSettings(*g.settings, error)) {
    std::lock_guard lk(m_);
    status_.error = "growth: " + error;
    growing_ = false;
    return;
  }
  const auto start = Clock::now();
  DistanceUpdates u;
  u.voxels = growth_->advance(std::max<int64_t>(0, target - growth_->size()));
  const DirtyRays dirty = cache_->applyDistances(u, loaded_.session.threads);
  const double distMs = msSince(start);
  const auto c0 = Clock::now();
  Compositor(*cache_, r.shading, r.maps, r.mode).compositeRays(dirty.rays, work_, loaded_.session.threads);
  applied_ = growth_->size();
  std::lock_guard lk(m_);
  status_.distanceMs = distMs;
  status_.compositeMs = msSince(c0);
  status_.raysTouched = int64_t(dirty.rays.size());
  grownVoxels_.insert(grownVoxels_.end(), u.voxels.begin(), u.voxels.end());
  if (growth_->finished()) {
    growing_ = false;
    status_.growthStatus = growth_->stopName();
  }
}

void Workbench::scrubTo(const RenderRequest& r, int64_t step) {
  step = std::clamp<int64_t>(step, 0, growth_ ? growth_->size() : 0);
  const auto start = Clock::now();
  DirtyRays dirty;
  if (step < applied_) {
    dirty = cache_->clearDistances(0);
    applied_ = 0;
  }
  DistanceUpdates u;
  for (int64_t i = applied_; i < step; ++i) u.voxels.push_back(growth_->voxel(i));
  const DirtyRays more = cache_->applyDistances(u, loaded_.session.threads);
  std::vector<uint32_t> rays;
  std::set_union(dirty.rays.begin(), dirty.rays.end(), more.rays.begin(), more.rays.end(), std::back_inserter(rays));
  const double distMs = msSince(start);
  const auto c0 = Clock::now();
  Compositor(*cache_, r.shading, r.maps, r.mode).compositeRays(rays, work_, loaded_.session.threads);
  applied_ = step;
  std::lock_guard lk(m_);
  status_.distanceMs = distMs;
  status_.compositeMs = msSince(c0);
  status_.raysTouched = int64_t(rays.size());
  grownVoxels_.resize(size_t(step));
  for (int64_t i = 0; i < step; ++i) grownVoxels_[size_t(i)] = growth_->voxel(i);
}

void Workbench::run() {
  RenderRequest good;  // the last request the cache could serve
  bool haveGood = false;
  for (;;) {
    RenderRequest r;
    uint64_t version = 0;
    bool rebuild = false;
    std::vector<GrowRequest> commands;
    {
      std::unique_lock lk(m_);
      status_.idle = !rebuildRequested_ && requestVersion_ == doneVersion_ && growQueue_.empty() && !growing_;
      cv_.wait(lk, [&] {
        return quit_ || rebuildRequested_ || requestVersion_ != doneVersion_ || !growQueue_.empty() || growing_;
      });
      if (quit_) return;
      status_.idle = false;
      r = request_;
      version = requestVersion_;
      rebuild = rebuildRequested_;
      rebuildRequested_ = false;
      commands.swap(growQueue_);
    }
    bool recomposite = false;
    if (rebuild || !cache_) {
      if (buildCache(r)) recomposite = true;
    }
    if (!cache_) {
      std::lock_guard lk(m_);
      doneVersion_ = version;
      continue;
    }
    const bool compatible =
        cache_->view().pose() == r.camera && cache_->compatibleWith(r.sampling, r.shading, r.maps.transfer) &&
        int(r.maps.seedlings.size()) <= cache_->channels().seedlings;
    {
      std::lock_guard lk(m_);
      status_.cacheMatchesRequest = compatible;
    }
    if (compatible) {
      if (!haveGood || !(good == r) || recomposite) recomposite = true;
      good = r;
      haveGood = true;
    }
    if (!haveGood) {
      std::lock_guard lk(m_);
      doneVersion_ = version;
      continue;
    }
    if (recomposite) compositeAll(good);

    // Only the last of consecutive scrubs matters (each may re-apply many voxels).
    for (size_t i = 0; i + 1 < commands.size(); ++i)
      if (commands[i].command == GrowCommand::Scrub && commands[i + 1].command == GrowCommand::Scrub)
        commands[i].command = GrowCommand::None;
    for (const GrowRequest& g : commands) {
      if (g.command == GrowCommand::None) continue;
      if (g.command == GrowCommand::Reset) {
        growing_ = false;
        growth_.reset();
        applied_ = 0;
        const DirtyRays dirty = cache_->clearDistances(0);
        Compositor(*cache_, good.shading, good.maps, good.mode).compositeRays(dirty.rays, work_, loaded_.session.threads);
        std::lock_guard lk(m_);
        grownVoxels_.clear();
        status_.growthStatus = "reset";
        continue;
      }
      if (g.command == GrowCommand::Pause) {
        growing_ = false;
        continue;
      }
      if (!growth_) {
        std::string error;
        if (g.settings) growth_ = GrowthRunner::create(*sampler_, *g.settings, error);
        std::lock_guard lk(m_);
        if (!growth_) {
          status_.error = "growth: " + (g.settings ? error : std::string("no settings"));
          continue;
        }
        status_.error.clear();
        status_.growthStatus.clear();
      }
      growSettings_ = g;
      if (g.command == GrowCommand::Grow) growing_ = true;
      if (g.command == GrowCommand::Step)
        stepGrowth(good, g, g.scrubStep > 0 ? g.scrubStep : applied_ + g.voxelsPerStep);
      if (g.command == GrowCommand::Scrub) {
        growing_ = false;
        scrubTo(good, g.scrubStep);
      }
    }
    if (growing_ && growth_) {
      stepGrowth(good, growSettings_, applied_ + growSettings_.voxelsPerStep);
    }
    {
      std::lock_guard lk(m_);
      doneVersion_ = version;
      status_.growing = growing_;
      status_.timelineSteps = growth_ ? growth_->size() : 0;
      status_.shownStep = applied_;
    }
    publish(version);
  }
}

}  // namespace seed::gui
