// SPDX-License-Identifier: MIT
#include "app/workbench.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/render/reference_renderer.h"

namespace seed::gui {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string describe(const Error& e) { return e.message(); }

// Bilinear upscale of a small preview to the view's size (the texture keeps one size).
Image upscale(const Image& small, int width, int height) {
  Image out(width, height);
  const float sx = float(small.width) / float(width), sy = float(small.height) / float(height);
  for (int y = 0; y < height; ++y) {
    const float fy = std::clamp((float(y) + 0.5f) * sy - 0.5f, 0.0f, float(small.height - 1));
    const int y0 = int(fy), y1 = std::min(y0 + 1, small.height - 1);
    const float ty = fy - float(y0);
    for (int x = 0; x < width; ++x) {
      const float fx = std::clamp((float(x) + 0.5f) * sx - 0.5f, 0.0f, float(small.width - 1));
      const int x0 = int(fx), x1 = std::min(x0 + 1, small.width - 1);
      const float tx = fx - float(x0);
      const glm::vec4 top = glm::mix(small.at(x0, y0), small.at(x1, y0), tx);
      const glm::vec4 bottom = glm::mix(small.at(x0, y1), small.at(x1, y1), tx);
      out.at(x, y) = glm::mix(top, bottom, ty);
    }
  }
  return out;
}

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
  wb->tracks_.resize(s.seedlings.size());
  wb->status_.seedlings.resize(s.seedlings.size());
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
  // An unfinished recording is dropped (VideoWriter removes its temporary file).
}

uint64_t Workbench::post(const RenderRequest& r) {
  std::lock_guard lk(m_);
  if (!(r == request_)) {
    request_ = r;
    ++requestVersion_;
    status_.idle = false;  // until the worker has served it (wait-idle must not see a stale idle)
    cv_.notify_all();
  }
  return requestVersion_;
}

void Workbench::rebuild() {
  std::lock_guard lk(m_);
  rebuildRequested_ = true;
  progress_.cancel = false;
  status_.idle = false;
  cv_.notify_all();
}

void Workbench::cancelBuild() { progress_.cancel = true; }

void Workbench::grow(const GrowRequest& g) {
  std::lock_guard lk(m_);
  growQueue_.push_back(g);
  status_.idle = false;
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
  s.buildFraction = progress_.fraction.load();
  return s;
}

std::vector<glm::ivec3> Workbench::seedlingVoxels(int64_t maxCount) const {
  std::lock_guard lk(m_);
  int64_t total = 0;
  for (const Track& t : tracks_) total += int64_t(t.shown.size());
  std::vector<glm::ivec3> out;
  const double stride = std::max(1.0, double(total) / double(std::max<int64_t>(1, maxCount)));
  double next = 0;
  int64_t k = 0;
  for (const Track& t : tracks_)
    for (const glm::ivec3& v : t.shown)
      if (double(k++) >= next) {
        out.push_back(v);
        next += stride;
      }
  return out;
}

Workbench::Probe Workbench::probe(const ViewGeometry& view, const Sampling& sampling, const TransferFunction& tf, int x,
                                  int y) const {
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

void Workbench::setError(const std::string& e) {
  std::lock_guard lk(m_);
  status_.error = e;
}

int64_t Workbench::checkpointEvery() const {
  // Each checkpoint costs one byte per kept sample: keep ~100 of them for a 200k-voxel timeline
  // within ~256 MiB, and no closer than 256 steps (a back-scrub replays < checkpointEvery voxels).
  const int64_t kept = cache_ ? cache_->stats().samplesKept : 0;
  const int64_t byBudget = kept > 0 ? int64_t(200000.0 * double(kept) / double(256 << 20)) : 0;
  return std::clamp<int64_t>(byBudget, 256, 20000);
}

void Workbench::preview(const RenderRequest& r) {
  // A quarter-size reference render, upscaled: the live view is never blank while the cache builds.
  const auto start = Clock::now();
  CameraPose small = r.camera;
  small.width = std::max(1, r.camera.width / 4);
  small.height = std::max(1, r.camera.height / 4);
  const ViewGeometry view(small, loaded_.volume->geometry());
  const MapSettings maps{r.maps.transfer, r.maps.seeds, {}};
  const Image img = renderReference(*sampler_, view, r.sampling, r.shading, maps, r.mode, loaded_.session.threads);
  work_ = upscale(img, r.camera.width, r.camera.height);
  {
    std::lock_guard lk(m_);
    status_.castMs = msSince(start);
  }
  publish(0, true);
}

void Workbench::previewPose(const RenderRequest& r) {
  // A camera the cache does not serve yet: a quarter-size reference render follows it while the
  // GUI waits for the camera to rest before it rebuilds. work_ keeps the cached image, which
  // incremental updates draw on.
  CameraPose small = r.camera;
  small.width = std::max(1, r.camera.width / 4);
  small.height = std::max(1, r.camera.height / 4);
  const ViewGeometry view(small, loaded_.volume->geometry());
  const MapSettings maps{r.maps.transfer, r.maps.seeds, {}};
  auto image = std::make_shared<const Image>(
      upscale(renderReference(*sampler_, view, r.sampling, r.shading, maps, r.mode, loaded_.session.threads),
              r.camera.width, r.camera.height));
  std::lock_guard lk(m_);
  published_.image = std::move(image);
  ++published_.version;
  published_.requestVersion = 0;
  published_.preview = true;
}

bool Workbench::buildCache(const RenderRequest& r) {
  if (!cache_ || !(cache_->view().pose() == r.camera)) preview(r);
  {
    std::lock_guard lk(m_);
    status_.building = true;
    status_.task = "building the sample cache";
    progress_.fraction = 0;
  }
  const Session& s = loaded_.session;
  CacheChannels channels;
  channels.gradientMagnitude = r.maps.transfer.usesGradient();
  channels.seedlings = int(tracks_.size());
  channels.maxDistanceMm = s.seedlingMaxDistanceMm;
  CacheBuildOptions options;
  options.memoryBudgetBytes = s.memoryBudgetBytes;
  options.threads = s.threads;
  options.progress = &progress_;
  const auto start = Clock::now();
  const ViewGeometry view(r.camera, loaded_.volume->geometry());
  Result<SampleCache> built = SampleCache::build(*sampler_, view, r.sampling, r.shading, channels, options);
  const double ms = msSince(start);
  {
    std::lock_guard lk(m_);
    status_.building = false;
    status_.task.clear();
    if (!built) {
      status_.error = progress_.cancel ? "cache build cancelled" : describe(built.error());
      progress_.cancel = false;
      return false;
    }
    status_.error.clear();
    status_.castMs = ms;
  }
  cache_ = std::make_unique<SampleCache>(std::move(*built));
  // A new cache has empty distance channels: replay every seedling's shown steps into its own.
  const int64_t every = checkpointEvery();
  for (int i = 0; i < int(tracks_.size()); ++i) {
    Track& t = tracks_[i];
    const int64_t shown = t.player.step();
    t.player = GrowthPlayer(i, every);
    if (t.growth) t.player.seek(*cache_, t.growth->timeline(), *t.growth, shown, s.threads);
  }
  std::lock_guard lk(m_);
  status_.stats = cache_->stats();
  status_.view = cache_->view();
  status_.maxDistanceMm = cache_->channels().maxDistanceMm;
  return true;
}

void Workbench::compositeAll(const RenderRequest& r) {
  const auto start = Clock::now();
  Compositor(*cache_, r.shading, r.maps, r.mode).compositeAll(work_, loaded_.session.threads);
  std::lock_guard lk(m_);
  status_.compositeMs = msSince(start);
  status_.raysTouched = cache_->view().rayCount();
}

void Workbench::compositeDirty(const RenderRequest& r, const DirtyRays& dirty, double distanceMs) {
  const auto start = Clock::now();
  Compositor(*cache_, r.shading, r.maps, r.mode).compositeRays(dirty.rays, work_, loaded_.session.threads);
  std::lock_guard lk(m_);
  status_.distanceMs = distanceMs;
  status_.compositeMs = msSince(start);
  status_.raysTouched = int64_t(dirty.rays.size());
}

void Workbench::publish(uint64_t requestVersion, bool preview) {
  auto image = std::make_shared<const Image>(work_);
  std::lock_guard lk(m_);
  published_.image = std::move(image);
  ++published_.version;
  published_.requestVersion = requestVersion;
  published_.preview = preview;
}

bool Workbench::ensureVesselness() {
  if (vesselness_) return true;
  {
    std::lock_guard lk(m_);
    status_.building = true;
    status_.task = "computing vesselness";
    progress_.fraction = 0;
    progress_.cancel = false;
  }
  VesselnessParams params;
  params.threads = loaded_.session.threads;
  auto field = std::make_unique<PriorityField>(computeVesselness(*sampler_, params, &progress_));
  std::lock_guard lk(m_);
  status_.building = false;
  status_.task.clear();
  if (progress_.cancel) {
    progress_.cancel = false;
    status_.error = "vesselness cancelled";
    return false;
  }
  vesselness_ = std::move(field);
  status_.hasVesselness = true;
  return true;
}

bool Workbench::ensureGrowth(int i, const GrowthSettings& settings) {
  Track& t = tracks_[i];
  const bool needVessel = settings.weights.vesselness > 0;
  if (needVessel && !ensureVesselness()) return false;
  if (t.growth && needVessel && !t.withVesselness) {
    // The growth borrows its vesselness field at creation: re-create it with the field and
    // replay the shown steps (priorities are pure, so the same voxels come out in the same order).
    const int64_t shown = t.player.step();
    Result<Growth> g = Growth::create(*sampler_, vesselness_.get(), t.growth->settings());
    if (!g) return setError("growth: " + describe(g.error())), false;
    g->advance(shown);
    t.growth.emplace(std::move(*g));
    t.withVesselness = true;
  }
  if (!t.growth) {
    Result<Growth> g = Growth::create(*sampler_, vesselness_.get(), settings);
    if (!g) return setError("growth: " + describe(g.error())), false;
    t.growth.emplace(std::move(*g));
    t.withVesselness = vesselness_ != nullptr;
    t.player = GrowthPlayer(i, checkpointEvery());
  }
  // Growing on after a back-scrub continues from the shown step.
  if (t.player.step() < t.growth->size()) {
    t.growth->truncate(t.player.step());
    t.player.invalidateAfter(t.player.step());
  }
  if (!(t.growth->settings() == settings)) {
    const Status st = t.growth->setSettings(settings);
    if (!st) return setError("growth: " + describe(st.error())), false;
  }
  return true;
}

void Workbench::growTo(const RenderRequest& r, int i, const GrowthSettings& settings, int64_t target) {
  if (!ensureGrowth(i, settings)) {
    growing_ = false;
    return;
  }
  Track& t = tracks_[i];
  const auto start = Clock::now();
  t.growth->advance(std::max<int64_t>(0, target - t.growth->size()));
  const DirtyRays dirty =
      t.player.seek(*cache_, t.growth->timeline(), *t.growth, t.growth->size(), loaded_.session.threads);
  compositeDirty(r, dirty, msSince(start));
  seek(r, i, t.growth->size());  // markers and status (no cache work: already there)
  if (t.growth->finished()) {
    growing_ = false;
    std::lock_guard lk(m_);
    status_.growthStatus = growthStopName(t.growth->stop());
  }
}

void Workbench::seek(const RenderRequest& r, int i, int64_t step) {
  Track& t = tracks_[i];
  if (!t.growth) return;
  if (step != t.player.step()) {
    const auto start = Clock::now();
    const DirtyRays dirty = t.player.seek(*cache_, t.growth->timeline(), *t.growth, step, loaded_.session.threads);
    compositeDirty(r, dirty, msSince(start));
  }
  const int64_t shown = t.player.step();
  std::lock_guard lk(m_);
  const int64_t had = std::min<int64_t>(int64_t(t.shown.size()), shown);
  t.shown.resize(size_t(shown));
  for (int64_t k = had; k < shown; ++k) t.shown[size_t(k)] = t.growth->voxelOf(t.growth->voxelAt(k).index);
}

void Workbench::record(bool start, const std::string& file) {
  if (start) {
    video_.reset();
    Result<VideoWriter> v = VideoWriter::open(file, work_.width, work_.height, 30.0);
    std::lock_guard lk(m_);
    if (!v) {
      status_.recording = false;
      status_.recordStatus = "record: " + describe(v.error());
      return;
    }
    video_.emplace(std::move(*v));
    videoFile_ = file;
    status_.recording = true;
    status_.framesRecorded = 0;
    status_.recordStatus = "recording " + file + " (" + video_->codec() + ")";
    return;
  }
  if (!video_) return;
  const Status st = video_->finish();
  const int64_t frames = video_->frames();
  video_.reset();
  std::lock_guard lk(m_);
  status_.recording = false;
  status_.recordStatus =
      st ? "wrote " + std::to_string(frames) + " frames to " + videoFile_ : "record: " + describe(st.error());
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
    // Seedlings added or removed: one distance channel each, so the cache is rebuilt.
    for (GrowRequest& g : commands) {
      if (g.command == GrowCommand::Add) {
        std::lock_guard lk(m_);
        tracks_.emplace_back();
        rebuild = true;
      } else if (g.command == GrowCommand::Remove) {
        if (g.seedling >= 0 && g.seedling < int(tracks_.size())) {
          std::lock_guard lk(m_);
          tracks_.erase(tracks_.begin() + g.seedling);
          if (growSettings_.seedling == g.seedling)
            growing_ = false;
          else if (growSettings_.seedling > g.seedling)
            --growSettings_.seedling;
          rebuild = true;
        }
      } else {
        continue;
      }
      g.command = GrowCommand::None;
    }
    if (rebuild) {
      std::lock_guard lk(m_);
      status_.seedlings.resize(tracks_.size());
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
    const bool compatible = cache_->view().pose() == r.camera &&
                            cache_->compatibleWith(r.sampling, r.shading, r.maps.transfer) &&
                            int(r.maps.seedlings.size()) <= cache_->channels().seedlings;
    {
      std::lock_guard lk(m_);
      status_.cacheMatchesRequest = compatible;
    }
    if (compatible) {
      if (!haveGood || !(good == r) || recomposite) recomposite = true;
      good = r;
      haveGood = true;
    } else if (haveGood && !(good.maps.seedlings.size() <= size_t(cache_->channels().seedlings))) {
      good.maps.seedlings.resize(size_t(cache_->channels().seedlings));  // after a removal
      recomposite = true;
    }
    const bool poseMoved = !(cache_->view().pose() == r.camera);
    if (poseMoved && previewedVersion_ != version) {
      previewPose(r);
      previewedVersion_ = version;
    }
    if (!haveGood) {
      std::lock_guard lk(m_);
      doneVersion_ = version;
      continue;
    }
    if (recomposite) compositeAll(good);

    // Only the last of consecutive scrubs of a seedling matters.
    for (size_t i = 0; i + 1 < commands.size(); ++i)
      if (commands[i].command == GrowCommand::Scrub && commands[i + 1].command == GrowCommand::Scrub &&
          commands[i].seedling == commands[i + 1].seedling)
        commands[i].command = GrowCommand::None;
    bool growthImage = false;
    for (const GrowRequest& g : commands) {
      if (g.command == GrowCommand::None) continue;
      if (g.command == GrowCommand::RecordStart || g.command == GrowCommand::RecordStop) {
        record(g.command == GrowCommand::RecordStart, g.videoFile);
        continue;
      }
      if (g.command == GrowCommand::Pause) {
        growing_ = false;
        continue;
      }
      if (g.seedling < 0 || g.seedling >= int(tracks_.size())) {
        setError("growth: no seedling " + std::to_string(g.seedling));
        continue;
      }
      Track& t = tracks_[g.seedling];
      if (g.command == GrowCommand::Reset) {
        if (growing_ && growSettings_.seedling == g.seedling) growing_ = false;
        const DirtyRays dirty = cache_->clearDistances(g.seedling);
        t.growth.reset();
        t.player = GrowthPlayer(g.seedling, checkpointEvery());
        compositeDirty(good, dirty, 0);
        std::lock_guard lk(m_);
        t.shown.clear();
        status_.growthStatus = "reset";
        growthImage = true;
        continue;
      }
      {
        std::lock_guard lk(m_);
        status_.error.clear();
        status_.growthStatus.clear();
      }
      if (g.command == GrowCommand::Grow) {
        growSettings_ = g;
        growing_ = true;
      } else if (g.command == GrowCommand::Step) {
        growTo(good, g.seedling, g.settings, g.scrubStep > 0 ? g.scrubStep : t.player.step() + g.voxelsPerStep);
        growthImage = true;
      } else if (g.command == GrowCommand::Scrub) {
        if (growSettings_.seedling == g.seedling) growing_ = false;
        seek(good, g.seedling, g.scrubStep);
        growthImage = true;
      }
    }
    if (growing_) {
      const int i = growSettings_.seedling;
      growTo(good, i, growSettings_.settings, tracks_[i].player.step() + growSettings_.voxelsPerStep);
      growthImage = true;
    }
    {
      std::lock_guard lk(m_);
      doneVersion_ = version;
      status_.growing = growing_;
      status_.growingSeedling = growing_ ? growSettings_.seedling : -1;
      for (size_t i = 0; i < tracks_.size(); ++i)
        status_.seedlings[i] = {
            tracks_[i].growth ? tracks_[i].growth->size() : 0, tracks_[i].player.step(),
            tracks_[i].growth && tracks_[i].growth->finished() ? growthStopName(tracks_[i].growth->stop()) : ""};
    }
    if (!poseMoved) publish(version);  // else the preview of the new pose stays up
    if (video_ && growthImage) {
      const Status st = video_->write(work_);
      std::lock_guard lk(m_);
      status_.framesRecorded = video_->frames();
      if (!st)
        status_.recordStatus = "record: " + describe(st.error());
      else
        status_.recordStatus = "recording " + videoFile_ + ": " + std::to_string(video_->frames()) + " frames";
    }
  }
}

}  // namespace seed::gui
