// SPDX-License-Identifier: MIT
#include "app/workbench.h"

#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>
#include <cstdlib>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "engine/render/reference_renderer.h"
#include "engine/scene/dataset.h"
#include "engine/scene/seedling_mask.h"
#include "ui/widgets.h"

namespace seed::gui {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::string describe(const Error& e) { return e.message(); }

}  // namespace

Result<std::unique_ptr<Workbench>> Workbench::open(const std::string& arg, const std::vector<std::string>& overrides,
                                                   const std::vector<NamedTransferFunction>& presets) {
  Result<LoadedSession> ls = openSessionOrVolume(arg, overrides);
  if (!ls) return ls.error();
  usePresets(ls->session, presets);
  for (const std::string& notice : ls->notices) std::fprintf(stderr, "seedlings: %s\n", notice.c_str());
  return start(std::move(*ls));
}

Result<std::unique_ptr<Workbench>> Workbench::reopenFrame(const LoadedSession& current, const Session& session,
                                                          int frame) {
  LoadedSession ls;
  ls.session = session;
  ls.session.dataset.frame = frame;
  ls.sessionFile = current.sessionFile;
  const std::filesystem::path base =
      current.sessionFile.empty() ? std::filesystem::current_path() : current.sessionFile.parent_path();
  auto volume = loadDataset(ls.session.dataset, base, ReadOptions{ls.session.memoryBudgetBytes}, &ls.notices);
  if (!volume) return volume.error();
  ls.volume = std::move(volume).value();
  return start(std::move(ls));
}

Result<std::unique_ptr<Workbench>> Workbench::start(LoadedSession loaded) {
  std::unique_ptr<Workbench> wb(new Workbench());
  wb->loaded_ = loaded;
  Result<std::unique_ptr<Scene>> scene = Scene::create(std::move(loaded));
  if (!scene) return scene.error();
  wb->scene_ = std::move(*scene);
  const Session& s = wb->loaded_.session;
  std::vector<SeedlingMatte> mattes;
  for (const Seedling& sl : s.seedlings) mattes.push_back(sl.matte);
  wb->request_ =
      RenderRequest{s.camera, s.sampling, s.shading, MapSettings{s.activeTf(), s.seeds, mattes}, s.renderMode};
  wb->requestVersion_ = 1;
  wb->status_.seedlings.resize(s.seedlings.size());
  wb->timelines_ = s.seedlings;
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

Session Workbench::sessionForSave(const Session& edit) const {
  std::lock_guard lk(m_);
  Session out = edit;
  for (size_t i = 0; i < out.seedlings.size() && i < timelines_.size(); ++i) {
    Seedling& sl = out.seedlings[i];
    const Seedling& t = timelines_[i];
    sl.shownVoxels = t.shownVoxels;
    sl.history = t.history;
    // Settings changed since the last growth apply from the shown step on.
    if (t.shownVoxels > 0 && !(t.growth == sl.growth)) sl.history.push_back(GrowthSegment{t.shownVoxels, t.growth});
  }
  return out;
}

PublishedImage Workbench::latest() {
  std::shared_ptr<CachePreview> preview;
  {
    std::lock_guard lk(m_);
    const int rows = building_ ? building_->rowsDone() : 0;
    if (!building_ || rows == previewRows_ || rows < building_->coarsePassRows() || Clock::now() < nextSnapshot_)
      return published_;
    preview = building_;
  }
  int rows = 0;
  const auto start = Clock::now();
  auto image = std::make_shared<const Image>(preview->snapshot(&rows));  // off the lock: the worker publishes meanwhile
  std::lock_guard lk(m_);
  // At most ten a second, and at most 1/8 of the time: each costs the GUI thread a copy and a
  // texture upload, and frames must stay under 33 ms while the cache builds.
  nextSnapshot_ = Clock::now() + std::max<Clock::duration>(8 * (Clock::now() - start), std::chrono::milliseconds(100));
  if (building_ != preview) return published_;  // the build ended meanwhile: its final image comes next
  published_.image = std::move(image);
  ++published_.version;
  published_.requestVersion = buildRequest_;
  published_.preview = true;
  published_.previewRows = rows;
  previewRows_ = rows;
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
  std::vector<glm::ivec3> out;
  const double stride = std::max(1.0, double(markers_.size()) / double(std::max<int64_t>(1, maxCount)));
  for (double k = 0; k < double(markers_.size()); k += stride) out.push_back(markers_[size_t(k)]);
  return out;
}

Workbench::Probe Workbench::probe(const ViewGeometry& view, const Sampling& sampling, const TransferFunction& tf, int x,
                                  int y) const {
  return probeRay(scene_->sampler(), view, sampling, tf, x, y);
}

void Workbench::setError(const std::string& e) {
  std::lock_guard lk(m_);
  status_.error = e;
}

void Workbench::publish(uint64_t requestVersion) {
  auto image = std::make_shared<const Image>(work_);
  std::lock_guard lk(m_);
  published_.image = std::move(image);
  ++published_.version;
  published_.requestVersion = requestVersion;
  published_.preview = false;
  published_.previewRows = 0;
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
  status_.recordStatus = st ? "wrote " + std::to_string(frames) + " frames to " + ui::displayPath(videoFile_)
                            : "record: " + describe(st.error());
}

void Workbench::exportMask(const std::string& file) {
  Result<SeedlingMaskSummary> r = writeSeedlingMask(*scene_, file);
  std::string text;
  if (r)
    text = "exported " + ui::displayPath(file) + ": " + std::to_string(r->labelledVoxels) + " voxels, " +
           std::to_string(r->labels) + " seedling label" + (r->labels == 1 ? "" : "s") + " (uint8, the volume's grid)";
  else
    text = "export failed: " + describe(r.error());
  std::lock_guard lk(m_);
  status_.maskStatus = text;
  ++status_.maskExports;
}

Session Workbench::sessionFor(const RenderRequest& r) const {
  Session next = scene_->session();
  next.camera = r.camera;
  next.sampling = r.sampling;
  next.shading = r.shading;
  next.transferFunctions[next.activeTransferFunction] = r.maps.transfer;
  next.seeds = r.maps.seeds;
  for (size_t i = 0; i < next.seedlings.size() && i < r.maps.seedlings.size(); ++i)
    next.seedlings[i].matte = r.maps.seedlings[i];
  next.renderMode = r.mode;
  return next;
}

void Workbench::rebuildScene(const Session& next, uint64_t version) {
  scene_->edit(next);
  // The live view shows the build's rows as they are done (latest() snapshots them).
  auto preview = std::make_shared<CachePreview>();
  // Tests: a build slow enough to catch (ms of sleep per row on the build's threads).
  if (const char* e = std::getenv("SEEDLINGS_TEST_BUILD_ROW_MS"); e && *e) preview->setRowDelayMs(std::atof(e));
  PublishedImage before;
  {
    std::lock_guard lk(m_);
    status_.building = true;
    status_.task = "building the sample cache";
    progress_.fraction = 0;
    building_ = preview;
    previewRows_ = 0;
    buildRequest_ = version;
    before = published_;
  }
  Result<SceneWork> done = scene_->update(&progress_, true, preview.get());
  std::lock_guard lk(m_);
  building_.reset();
  status_.building = false;
  status_.task.clear();
  if (!done) {
    // Cancelled or failed: the image from before the build, not a half preview.
    if (published_.version != before.version) {
      published_.image = before.image;
      published_.requestVersion = before.requestVersion;
      published_.preview = before.preview;
      published_.previewRows = before.previewRows;
      ++published_.version;
    }
    status_.error = progress_.cancel ? "cache build cancelled" : describe(done.error());
    progress_.cancel = false;
    return;
  }
  status_.error.clear();
  status_.castMs = scene_->timings().castMs;
  status_.stats = scene_->cache()->stats();
  status_.view = scene_->cache()->view();
  status_.maxDistanceMm = scene_->cache()->channels().maxDistanceMm;
}

SeedlingMembers Workbench::seedlingMembers() const {
  std::lock_guard lk(m_);
  return members_;
}

void Workbench::afterGrowth() {
  std::vector<glm::ivec3> markers = scene_->shownVoxels(50000);
  std::vector<NamedBytes> memory = scene_->memory();
  std::vector<std::pair<int64_t, GrowthSettings>> key;
  for (const Seedling& s : scene_->session().seedlings) key.emplace_back(s.shownVoxels, s.growth);
  std::shared_ptr<std::vector<std::vector<uint32_t>>> members;
  if (key != membersKey_) {
    membersKey_ = key;
    members = std::make_shared<std::vector<std::vector<uint32_t>>>();
    for (int i = 0; i < scene_->seedlingCount(); ++i) members->push_back(scene_->shownVoxelIndices(i));
  }
  std::lock_guard lk(m_);
  if (members) {
    members_.voxels = std::move(members);
    ++members_.version;
  }
  markers_.swap(markers);
  status_.memory.swap(memory);
  timelines_ = scene_->session().seedlings;
  status_.hasVesselness = scene_->vesselness() != nullptr;
  status_.seedlings.resize(size_t(scene_->seedlingCount()));
  for (int i = 0; i < scene_->seedlingCount(); ++i) {
    const Growth* g = scene_->growth(i);
    status_.seedlings[size_t(i)] = {scene_->recordedVoxels(i), scene_->session().seedlings[size_t(i)].shownVoxels,
                                    g && g->finished() ? growthStopName(g->stop()) : ""};
  }
}

void Workbench::apply(const GrowRequest& g, const RenderRequest& r, bool& growthImage) {
  if (g.command == GrowCommand::RecordStart || g.command == GrowCommand::RecordStop) {
    record(g.command == GrowCommand::RecordStart, g.videoFile);
    return;
  }
  if (g.command == GrowCommand::Pause) {
    growing_ = false;
    return;
  }
  if (g.command == GrowCommand::ExportMask) return exportMask(g.maskFile);
  if (g.seedling < 0 || g.seedling >= scene_->seedlingCount()) {
    setError("growth: no seedling " + std::to_string(g.seedling));
    return;
  }
  if (g.command == GrowCommand::Reset) {
    if (growing_ && growSettings_.seedling == g.seedling) growing_ = false;
    scene_->reset(g.seedling);
    growthImage = true;
    std::lock_guard lk(m_);
    status_.growthStatus = "reset";
    return;
  }
  {
    std::lock_guard lk(m_);
    status_.error.clear();
    status_.growthStatus.clear();
  }
  auto growTo = [&](const GrowthSettings& settings, int64_t target) {
    Session next = sessionFor(r);
    next.seedlings[size_t(g.seedling)].growth = settings;
    scene_->edit(next);
    Result<GrowReport> rep = scene_->grow(g.seedling, target, &progress_);
    if (!rep) {
      growing_ = false;
      return setError("growth: " + describe(rep.error()));
    }
    growthImage = true;
    const Growth* gr = scene_->growth(g.seedling);
    std::lock_guard lk(m_);
    status_.distanceMs = rep->distanceMs;
    if (gr && gr->finished()) {
      growing_ = false;
      // Exhausted says why (the failing term and its values), e.g. a seed outside the material.
      status_.growthStatus = growthStopName(gr->stop());
      if (gr->stop() == GrowthStop::Exhausted) status_.growthStatus += ": " + gr->whyStopped();
    }
  };
  if (g.command == GrowCommand::Grow) {
    growSettings_ = g;
    growing_ = true;
  } else if (g.command == GrowCommand::Step) {
    const int64_t shown = scene_->session().seedlings[size_t(g.seedling)].shownVoxels;
    growTo(g.settings, g.scrubStep > 0 ? g.scrubStep : shown + g.voxelsPerStep);
  } else if (g.command == GrowCommand::Scrub) {
    if (growSettings_.seedling == g.seedling) growing_ = false;
    if (Result<GrowReport> rep = scene_->show(g.seedling, g.scrubStep); rep) {
      std::lock_guard lk(m_);
      status_.distanceMs = rep->distanceMs;
    }
    growthImage = true;
  }
}

void Workbench::run() {
  // The worker and the threads its parallelFor starts (they inherit it) yield to the GUI thread:
  // on 2 cores, llvmpipe's drawing competes with cache builds and growth for the same cores, and
  // a frame that waits shows as a stall. SEEDLINGS_WORKER_NICE (0-19, default 5) sets it; 0 is
  // the old behaviour, for same-run comparisons (bench-ui).
  int nice = 5;
  if (const char* e = std::getenv("SEEDLINGS_WORKER_NICE"); e && *e) nice = std::clamp(std::atoi(e), 0, 19);
  if (nice > 0) ::setpriority(PRIO_PROCESS, pid_t(::syscall(SYS_gettid)), nice);
  for (;;) {
    RenderRequest r;
    uint64_t version = 0;
    bool rebuild = false;
    std::vector<GrowRequest> commands;
    {
      std::unique_lock lk(m_);
      // A request the cache cannot serve is pending work: the GUI rebuilds it after a short rest.
      status_.idle = !rebuildRequested_ && requestVersion_ == doneVersion_ && growQueue_.empty() && !growing_ &&
                     status_.cacheMatchesRequest;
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
        Seedling sl = defaultSeedling(scene_->session(), *loaded_.volume);
        sl.growth = g.settings;
        const size_t i = size_t(scene_->seedlingCount());
        if (i < r.maps.seedlings.size()) sl.matte = r.maps.seedlings[i];
        scene_->addSeedling(sl);
        rebuild = true;
      } else if (g.command == GrowCommand::Remove) {
        if (g.seedling < 0 || g.seedling >= scene_->seedlingCount()) continue;
        scene_->removeSeedling(g.seedling);
        if (growSettings_.seedling == g.seedling)
          growing_ = false;
        else if (growSettings_.seedling > g.seedling)
          --growSettings_.seedling;
        rebuild = true;
      } else {
        continue;
      }
      g.command = GrowCommand::None;
    }
    const Session next = sessionFor(r);
    const SceneWork work = scene_->classify(next);
    {
      std::lock_guard lk(m_);
      status_.cacheMatchesRequest = work != SceneWork::Rebuild || rebuild;
    }
    bool shown = false;
    if (rebuild || !scene_->cache()) {
      rebuildScene(next, version);
      shown = true;
    } else if (work != SceneWork::Rebuild) {
      scene_->edit(next);  // otherwise held until rebuild(): the image keeps the last good view
    }
    if (!scene_->cache()) {
      for (const GrowRequest& g : commands)  // a mask needs no cache: answered even without one
        if (g.command == GrowCommand::ExportMask) exportMask(g.maskFile);
      std::lock_guard lk(m_);
      doneVersion_ = version;
      continue;
    }
    // Only the last of consecutive scrubs of a seedling matters.
    for (size_t i = 0; i + 1 < commands.size(); ++i)
      if (commands[i].command == GrowCommand::Scrub && commands[i + 1].command == GrowCommand::Scrub &&
          commands[i].seedling == commands[i + 1].seedling)
        commands[i].command = GrowCommand::None;
    bool growthImage = false;
    for (const GrowRequest& g : commands)
      if (g.command != GrowCommand::None) apply(g, r, growthImage);
    if (growing_) {
      const int i = growSettings_.seedling;
      GrowRequest step = growSettings_;
      step.command = GrowCommand::Step;
      step.scrubStep = scene_->session().seedlings[size_t(i)].shownVoxels + growSettings_.voxelsPerStep;
      apply(step, r, growthImage);
    }
    const auto start = Clock::now();
    Result<SceneWork> done = scene_->update(&progress_, false);
    const double compositeMs = msSince(start);
    if (!done) setError(describe(done.error()));
    const bool changed = shown || (done && *done != SceneWork::None && *done != SceneWork::Rebuild);
    if (changed) work_ = scene_->image();
    afterGrowth();
    {
      std::lock_guard lk(m_);
      doneVersion_ = version;
      status_.growing = growing_;
      status_.growingSeedling = growing_ ? growSettings_.seedling : -1;
      if (done && *done != SceneWork::None && *done != SceneWork::Rebuild) {
        status_.compositeMs = compositeMs;
        status_.raysTouched = scene_->timings().raysTouched;
      }
    }
    publish(version);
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
