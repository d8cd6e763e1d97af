// SPDX-License-Identifier: MIT
// seedlings-cli bench-grow: growth with the image kept current at 30 frames/s through the
// incremental path Growth::advance -> GrowthPlayer::seek -> DirtyRays -> Compositor::compositeRays,
// for the session's seedling and for a position-only ball from the same seed; then timeline jumps.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <random>

#include <nlohmann/json.hpp>

#include "app/cli_commands.h"
#include "app/cli_print.h"
#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/base/timing.h"
#include "engine/render/compositor.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"

namespace seed::cli {
namespace {

using json = nlohmann::json;

// One sustained run: frames of a 1/30 s budget, the batch adapting so grow + distances + dirty
// composite fill it. Medians over the frames after the first five (the batch adapting).
struct Sustained {
  int64_t frames = 0, voxels = 0, seedlingVoxels = 0;
  double voxelsPerS = 0, medianFrameVoxelsPerS = 0, growNsPerVoxel = 0, distanceNsPerVoxel = 0;
  double recompositeMs = 0, fullMs = 0;
  double cpuNsPerVoxel = 0;  // process CPU time (all threads) of grow + distances + dirty composite
  double samplesVisitedPerVoxel = 0, samplesChangedPerVoxel = 0, dirtyRays = 0;
  bool imageMatches = false;
  std::string stop;
};

Result<Sustained> sustain(Scene& scene, const GrowthSettings& settings, int frameCount) {
  scene.reset(0);
  Session next = scene.session();
  next.seedlings[0].growth = settings;
  scene.edit(next);
  if (Result<SceneWork> u = scene.update(); !u) return u.error();
  const Session& s = scene.session();
  constexpr double kFrameMs = 1000.0 / 30.0;
  int64_t batch = 64;
  struct Frame {
    double growMs, distMs, compMs, fullMs, cpuMs;
    int64_t voxels, visited, changed, rays;
  };
  std::vector<Frame> timed;
  Image full;
  auto grown = [&] { return scene.growth(0) ? scene.growth(0)->size() : 0; };
  for (int f = 0; f < frameCount + 5 && !(scene.growth(0) && scene.growth(0)->finished()); ++f) {
    const int64_t before = grown();
    const std::clock_t cpu0 = std::clock();
    Result<GrowReport> r = scene.grow(0, before + batch);
    if (!r) return r.error();
    auto t0 = Clock::now();
    if (Result<SceneWork> u = scene.update(); !u) return u.error();
    const double cMs = msSince(t0);
    const double cpuMs = 1000.0 * double(std::clock() - cpu0) / CLOCKS_PER_SEC;
    const int64_t rays = scene.timings().raysTouched;
    t0 = Clock::now();
    // The same frame without the dirty list, not in the budget.
    Compositor(*scene.cache(), s.shading, scene.mapSettings()).compositeAll(full, s.threads);
    timed.push_back({r->growMs, r->distanceMs, cMs, msSince(t0), cpuMs, grown() - before, r->samplesVisited,
                     r->samplesChanged, rays});
    const double frame = r->growMs + r->distanceMs + cMs;
    const double factor = std::clamp(kFrameMs / std::max(frame, 1e-3), 0.5, 2.0);
    batch = std::max<int64_t>(1, int64_t(double(batch) * factor));
  }
  const size_t skip = timed.size() >= 10 ? 5 : 0;
  std::vector<double> compMs, fullMs, frameVoxelsPerS, rays;
  double growSum = 0, distSum = 0, frameSum = 0, cpuSum = 0;
  int64_t visited = 0, changed = 0;
  Sustained out;
  for (size_t f = skip; f < timed.size(); ++f) {
    const Frame& t = timed[f];
    const double frame = t.growMs + t.distMs + t.compMs;
    growSum += t.growMs;
    cpuSum += t.cpuMs;
    distSum += t.distMs;
    frameSum += frame;
    out.voxels += t.voxels;
    compMs.push_back(t.compMs);
    rays.push_back(double(t.rays));
    visited += t.visited;
    changed += t.changed;
    fullMs.push_back(t.fullMs);
    frameVoxelsPerS.push_back(frame > 0 ? 1000.0 * double(t.voxels) / frame : 0.0);
    ++out.frames;
  }
  out.voxelsPerS = frameSum > 0 ? 1000.0 * double(out.voxels) / frameSum : 0.0;
  out.medianFrameVoxelsPerS = median(frameVoxelsPerS);
  out.growNsPerVoxel = out.voxels > 0 ? 1e6 * growSum / double(out.voxels) : 0.0;
  out.distanceNsPerVoxel = out.voxels > 0 ? 1e6 * distSum / double(out.voxels) : 0.0;
  out.cpuNsPerVoxel = out.voxels > 0 ? 1e6 * cpuSum / double(out.voxels) : 0.0;
  out.samplesVisitedPerVoxel = out.voxels > 0 ? double(visited) / double(out.voxels) : 0.0;
  out.samplesChangedPerVoxel = out.voxels > 0 ? double(changed) / double(out.voxels) : 0.0;
  out.dirtyRays = median(rays);
  out.recompositeMs = median(compMs);
  out.fullMs = median(fullMs);
  // Compositor(mode composite) vs the scene's image: compare in composite mode only.
  out.imageMatches = s.renderMode != RenderMode::Composite || compareImages(scene.image(), full).maxAbs == 0.0;
  out.seedlingVoxels = grown();
  out.stop = scene.growth(0) ? growthStopName(scene.growth(0)->stop()) : "not grown";
  return out;
}

json toJson(const Sustained& t) {
  return {{"frames", t.frames},
          {"voxels_grown", t.voxels},
          {"voxels_per_s", t.voxelsPerS},
          {"voxels_per_s_median_frame", t.medianFrameVoxelsPerS},
          {"grow_ns_per_voxel", t.growNsPerVoxel},
          {"distance_ns_per_voxel", t.distanceNsPerVoxel},
          {"recomposite_ms_per_frame", t.recompositeMs},
          {"full_recomposite_ms", t.fullMs},
          {"cpu_ns_per_voxel", t.cpuNsPerVoxel},
          {"voxels_per_cpu_s", t.cpuNsPerVoxel > 0 ? 1e9 / t.cpuNsPerVoxel : 0.0},
          {"samples_visited_per_voxel", t.samplesVisitedPerVoxel},
          {"samples_changed_per_voxel", t.samplesChangedPerVoxel},
          {"dirty_rays_per_frame", t.dirtyRays},
          {"speedup_vs_full", t.recompositeMs > 0 ? t.fullMs / t.recompositeMs : 0.0},
          {"dirty_equals_full_image", t.imageMatches},
          {"seedling_voxels", t.seedlingVoxels},
          {"seedling_stop", t.stop}};
}

// Everything eligible, priority falling with the distance to the seed: a dense ball.
GrowthSettings ballSettings(GrowthSettings s) {
  s.weights = PriorityWeights{0, 0, 1, 0};
  s.positionFalloffMm = 1e4f;
  s.eligibility = 0;
  s.useValueRange = false;
  s.priorityFloor = 0;
  return s;
}

}  // namespace

int runBenchGrow(const CommonOptions& o, int frameCount, int jumpCount) {
  Result<LoadedSession> ls = openSessionOrVolume(o.input, o.sets);
  if (!ls) return failWith(ls.error());
  const MemoryStage stage("session", ls->session.memoryBudgetBytes);  // the budget an out-of-memory report names
  std::vector<Seedling>& sls = ls->session.seedlings;
  if (sls.empty()) sls.push_back(defaultSeedling(ls->session, *ls->volume));
  sls.resize(1);
  sls[0].growth.maxVoxels = 0;
  sls[0].shownVoxels = 0;
  sls[0].history.clear();
  Result<std::unique_ptr<Scene>> sceneResult = openScene(std::move(*ls));
  if (!sceneResult) return failWith(sceneResult.error());
  Scene& scene = **sceneResult;
  const Session& s = scene.session();
  if (Result<SceneWork> u = scene.update(); !u) return failWith(u.error());
  const double cacheMs = scene.timings().castMs;
  const GrowthSettings sessionGrowth = s.seedlings[0].growth;

  Result<Sustained> main = sustain(scene, sessionGrowth, frameCount);
  if (!main) return failWith(main.error());
  const double vesselnessMs = scene.timings().vesselnessMs;
  Result<Sustained> ball = sustain(scene, ballSettings(sessionGrowth), frameCount);
  if (!ball) return failWith(ball.error());

  // Jumps on a 20,000-voxel seedling: the same settings if they reach it, else the ball.
  constexpr int64_t kJumpVoxels = 20000;
  std::string jumpSettings = "session seedling";
  auto grown = [&] { return scene.growth(0) ? scene.growth(0)->size() : 0; };
  auto growJumpSeedling = [&](const GrowthSettings& js) -> Status {
    scene.reset(0);
    Session next = scene.session();
    next.seedlings[0].growth = js;
    scene.edit(next);
    Result<GrowReport> r = scene.grow(0, kJumpVoxels);
    if (!r) return r.error();
    if (Result<SceneWork> u = scene.update(); !u) return u.error();
    return okStatus();
  };
  GrowthSettings js = sessionGrowth;
  js.maxVoxels = kJumpVoxels;
  if (Status st = growJumpSeedling(js); !st) return failWith(st.error());
  if (grown() < kJumpVoxels) {
    js = ballSettings(js);
    jumpSettings = "position-only ball";
    if (Status st = growJumpSeedling(js); !st) return failWith(st.error());
  }
  const int64_t jumpVoxels = grown();
  std::mt19937_64 rng(20000);
  std::uniform_int_distribution<int64_t> pick(0, jumpVoxels);
  std::vector<double> jumpMs, jumpCompMs;
  for (int i = 0; i < jumpCount; ++i) {
    const int64_t to = pick(rng);
    Result<GrowReport> r = scene.show(0, to);
    if (!r) return failWith(r.error());
    jumpMs.push_back(r->distanceMs);
    const auto t0 = Clock::now();
    if (Result<SceneWork> u = scene.update(); !u) return failWith(u.error());
    jumpCompMs.push_back(msSince(t0));
  }

  json j = toJson(*main);
  j["source"] = s.dataset.source;
  j["width"] = s.camera.width;
  j["height"] = s.camera.height;
  j["threads"] = s.threads > 0 ? s.threads : defaultThreadCount();
  j["frame_budget_ms"] = 1000.0 / 30.0;
  j["ball"] = toJson(*ball);
  j["jump_voxels"] = jumpVoxels;
  j["jump_settings"] = jumpSettings;
  j["jumps"] = jumpCount;
  j["jump_ms"] = median(jumpMs);
  j["jump_ms_max"] = jumpMs.empty() ? 0.0 : *std::max_element(jumpMs.begin(), jumpMs.end());
  j["jump_composite_ms"] = median(jumpCompMs);
  j["vesselness_ms"] = vesselnessMs;
  j["cache_build_ms"] = cacheMs;
  if (o.json) {
    printJson(j);
    return kExitOk;
  }
  for (const auto& [key, value] : j.items()) std::printf("%-28s %s\n", key.c_str(), value.dump().c_str());
  return kExitOk;
}

}  // namespace seed::cli
