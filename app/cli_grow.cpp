// SPDX-License-Identifier: MIT
// seedlings-cli grow and bench-grow: seedlings grown with the image kept current through the
// incremental path Growth::advance -> GrowthPlayer::seek -> DirtyRays -> Compositor::compositeRays.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <random>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/cli_commands.h"
#include "app/cli_print.h"
#include "engine/base/atomic_file.h"
#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/base/progress_bar.h"
#include "engine/base/timing.h"
#include "engine/grow/growth.h"
#include "engine/grow/growth_player.h"
#include "engine/grow/metrics.h"
#include "engine/grow/priority.h"
#include "engine/io/image.h"
#include "engine/io/phantom.h"
#include "engine/io/video_writer.h"
#include "engine/io/volume_io.h"
#include "engine/render/compositor.h"
#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"
#include "engine/scene/session.h"

namespace seed::cli {
namespace {

using json = nlohmann::json;
int fail(const Error& e) { return failWith(e); }

// "a,b,c" -> exactly `lo..hi` numbers.
Result<std::vector<double>> parseList(const std::string& flag, const std::string& text, size_t lo, size_t hi) {
  std::vector<double> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(v))
      return Error{flag, text, "\"" + item + "\" is not a number"};
    out.push_back(v);
  }
  if (out.size() < lo || out.size() > hi)
    return Error{flag, text,
                 lo == hi
                     ? "expected " + std::to_string(lo) + " comma-separated numbers"
                     : "expected " + std::to_string(lo) + " to " + std::to_string(hi) + " comma-separated numbers"};
  return out;
}

Status applyGrowFlags(const GrowOptions& g, GrowthSettings& s) {
  if (!g.seed.empty()) {
    auto v = parseList("--seed", g.seed, 3, 3);
    if (!v) return v.error();
    for (double x : *v)
      if (x != std::floor(x) || x < 0) return Error{"--seed", g.seed, "voxel indices are integers >= 0"};
    s.seedVoxel = glm::ivec3(int((*v)[0]), int((*v)[1]), int((*v)[2]));
  }
  if (!g.weights.empty()) {
    auto v = parseList("--weights", g.weights, 3, 4);
    if (!v) return v.error();
    PriorityWeights w{float((*v)[0]), float((*v)[1]), float((*v)[2]), v->size() > 3 ? float((*v)[3]) : 0.0f};
    if (w.classification < 0 || w.gradient < 0 || w.position < 0 || w.vesselness < 0 || !(w.sum() > 0))
      return Error{"--weights", g.weights, "weights must be >= 0 with a positive sum"};
    s.weights = w;
  }
  if (!g.material.empty()) {
    auto v = parseList("--material", g.material, 2, 2);
    if (!v) return v.error();
    if ((*v)[1] < (*v)[0]) return Error{"--material", g.material, "needs LO <= HI"};
    s.material.source = MaterialSource::ValueRange;
    s.material.lo = float((*v)[0]);
    s.material.hi = float((*v)[1]);
  }
  if (!g.eligibility.empty()) {
    auto v = parseList("--eligibility", g.eligibility, 1, 1);
    if (!v) return v.error();
    if ((*v)[0] < 0 || (*v)[0] > 1) return Error{"--eligibility", g.eligibility, "must be in [0, 1]"};
    s.eligibility = float((*v)[0]);
  }
  if (!g.range.empty()) {
    auto v = parseList("--range", g.range, 2, 2);
    if (!v) return v.error();
    if ((*v)[1] < (*v)[0]) return Error{"--range", g.range, "needs LO <= HI"};
    s.useValueRange = true;
    s.rangeLo = float((*v)[0]);
    s.rangeHi = float((*v)[1]);
  }
  if (!g.maxVoxels.empty()) {
    auto v = parseList("--max-voxels", g.maxVoxels, 1, 1);
    if (!v) return v.error();
    if ((*v)[0] < 0 || (*v)[0] != std::floor((*v)[0]))
      return Error{"--max-voxels", g.maxVoxels, "must be an integer >= 0"};
    s.maxVoxels = int64_t((*v)[0]);
  }
  return okStatus();
}

Result<std::vector<uint8_t>> readTruth(const std::string& path, const Volume& volume) {
  Result<Volume> t = readVolume(path);
  if (!t) return t.error();
  if (t->dims() != volume.dims())
    return Error{path, "dims",
                 "mask grid differs from the volume's (" + std::to_string(t->dims().x) + "x" +
                     std::to_string(t->dims().y) + "x" + std::to_string(t->dims().z) + ")"};
  std::vector<uint8_t> mask(size_t(t->geometry().voxelCount()));
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = t->at(int64_t(i)) > 0.5 ? 1 : 0;
  return mask;
}

std::string frameName(int64_t frame) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "frame_%06lld.png", static_cast<long long>(frame));
  return buf;
}

// A relative dataset path resolves against the session's folder: a session saved elsewhere
// names it absolutely.
DatasetSpec datasetFor(const LoadedSession& ls, const std::string& savedTo) {
  DatasetSpec d = ls.session.dataset;
  namespace fs = std::filesystem;
  const fs::path source(d.source);
  if (ls.sessionFile.empty() || !source.is_relative() || !fs::exists(ls.sessionFile.parent_path() / source)) return d;
  if (fs::absolute(savedTo).parent_path() == fs::absolute(ls.sessionFile).parent_path()) return d;
  d.source = fs::absolute(ls.sessionFile.parent_path() / source).lexically_normal().string();
  return d;
}

}  // namespace

int runGrow(const CommonOptions& o, const GrowOptions& g) {
  // Output formats before any work: a bad extension costs no load and leaves no file.
  if (!g.video.empty())
    if (Result<VideoFormat> format = videoFormatFor(g.video); !format) return fail(format.error());
  Result<std::vector<NamedTransferFunction>> presets = readTfFlag(g.tf);
  if (!presets) return fail(presets.error());
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  usePresets(ls->session, *presets);
  const MemoryStage stage("session", ls->session.memoryBudgetBytes);  // the budget an out-of-memory report names
  if (ls->session.seedlings.empty()) ls->session.seedlings.push_back(defaultSeedling(ls->session, *ls->volume));
  if (g.mip && ls->session.renderMode == RenderMode::Composite) ls->session.renderMode = RenderMode::SideBySide;
  GrowthSettings flagged = ls->session.seedlings[0].growth;
  if (Status st = applyGrowFlags(g, flagged); !st) return fail(st.error());
  if (g.steps < 0 || g.every < 0) return fail(Error{"--steps/--every", "", "must be >= 0"});
  const bool isPhantom = ls->session.dataset.source == "phantom";
  std::optional<VesselPhantom> phantom;
  if (isPhantom) phantom.emplace(makeVesselPhantom(ls->session.dataset.phantom));

  std::optional<std::vector<uint8_t>> truth;
  if (!g.truth.empty()) {
    auto t = readTruth(g.truth, *ls->volume);
    if (!t) return fail(t.error());
    truth = std::move(t).value();
  } else if (phantom) {
    truth = phantom->mask;
  }
  const LoadedSession opened = *ls;
  Result<std::unique_ptr<Scene>> sceneResult = openScene(std::move(*ls));
  if (!sceneResult) return fail(sceneResult.error());
  Scene& scene = **sceneResult;
  // The flags change the first seedling from its shown step on (a saved timeline stays as it grew).
  if (!(flagged == scene.session().seedlings[0].growth)) {
    Session next = scene.session();
    next.seedlings[0].growth = flagged;
    scene.edit(next);
  }
  const Session& s = scene.session();
  const std::vector<Seedling>& seedlings = s.seedlings;
  const int count = scene.seedlingCount();
  auto frameImage = [&]() -> const Image& { return scene.image(); };

  // Total voxels per seedling and the record interval. The default follows the growth, not the
  // budget (which a seedling rarely reaches): a record every 50 voxels, then every 1/40 of what has
  // grown, so ~40 records per e-fold of size and a 30 frames/s video of 3-10 s from 1e4 to 1e6 voxels.
  int64_t total = g.steps;
  auto recordEvery = [&](int64_t grown) { return g.every > 0 ? g.every : std::max<int64_t>(50, grown / 40); };

  std::optional<VideoWriter> video;
  if (!g.video.empty()) {
    const Image first = frameImage();
    auto v = VideoWriter::open(g.video, first.width, first.height, 30.0);
    if (!v) return fail(v.error());
    video.emplace(std::move(v).value());
    if (video->codec() == "mpeg4")
      std::fprintf(stderr, "grow: no H.264 encoder in OpenCV's FFmpeg backend; writing MPEG-4 part 2 (mp4v)\n");
  }
  if (!g.frames.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(g.frames, ec);
    if (ec) return fail(Error{g.frames, "", "cannot create folder: " + ec.message()});
  }
  std::ostringstream csv;  // written atomically to g.csv when complete
  if (!g.csv.empty()) {
    csv << "step,voxels,queue_size,priority,grow_ms,distance_ms,composite_ms,rays_touched,dice,precision,recall\n";
  }

  // The union of all seedlings (label = first seedling that grew the voxel, 1-based).
  const int64_t voxelCount = opened.volume->geometry().voxelCount();
  std::vector<uint8_t> labels(size_t(voxelCount), 0);
  std::optional<IncrementalOverlap> overlap;
  if (truth) overlap.emplace(*truth);
  int64_t unionVoxels = 0;
  std::vector<int64_t> seen(size_t(count), 0);
  auto account = [&] {
    for (int i = 0; i < count; ++i) {
      const Growth* gr = scene.growth(i);
      if (!gr) continue;
      const int64_t shown = scene.session().seedlings[size_t(i)].shownVoxels;
      for (int64_t k = seen[size_t(i)]; k < shown; ++k) {
        const uint32_t idx = gr->voxelAt(k).index;
        if (labels[idx]) continue;
        labels[idx] = uint8_t(std::min(255, i + 1));
        ++unionVoxels;
        if (overlap) overlap->add(idx);
      }
      seen[size_t(i)] = shown;
    }
  };
  account();  // a session's saved timelines

  int64_t step = 0, frames = 0;
  for (const Seedling& sl : seedlings) step = std::max(step, sl.shownVoxels);
  Status status = okStatus();
  auto record = [&](double growMs, double distMs, double compMs, int64_t rays) {
    int64_t queue = 0;
    for (int i = 0; i < count; ++i) queue += scene.growth(i) ? scene.growth(i)->queueSize() : 0;
    const Growth* first = scene.growth(0);
    const double priority = first && first->size() > 0 ? first->voxelAt(first->size() - 1).priority : 0.0;
    if (!g.csv.empty()) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "%lld,%lld,%lld,%.6g,%.4f,%.4f,%.4f,%lld,", static_cast<long long>(step),
                    static_cast<long long>(unionVoxels), static_cast<long long>(queue), priority, growMs, distMs,
                    compMs, static_cast<long long>(rays));
      csv << buf;
      if (overlap) {
        const OverlapScores sc = overlap->scores();
        std::snprintf(buf, sizeof buf, "%.6f,%.6f,%.6f", sc.dice, sc.precision, sc.recall);
        csv << buf;
      } else {
        csv << ",,";
      }
      csv << "\n";
    }
    if (video || !g.frames.empty()) {
      const Image frame = frameImage();
      if (video && status) status = video->write(frame);
      if (!g.frames.empty() && status) status = writePng(frame, std::filesystem::path(g.frames) / frameName(frames));
    }
    ++frames;
  };

  auto finished = [&] {
    bool all = true;
    for (int i = 0; i < count; ++i) all = all && scene.growth(i) && scene.growth(i)->finished();
    return all || (total > 0 && step >= total);
  };
  runWithProgressBar("grow", [&](Progress* progress) {
    record(0, 0, 0, 0);
    while (status && !finished() && !cancelled(progress)) {
      const int64_t target = total > 0 ? std::min(total, step + recordEvery(step)) : step + recordEvery(step);
      int64_t added = 0;
      double growMs = 0, distMs = 0;
      for (int i = 0; i < count; ++i) {
        Result<GrowReport> r = scene.grow(i, target);
        if (!r) {
          status = r.error();
          return;
        }
        added += r->added;
        growMs += r->growMs;
        distMs += r->distanceMs;
      }
      if (added == 0) break;  // every seedling is behind its stop condition
      if (Result<SceneWork> u = scene.update(); !u) {
        status = u.error();
        return;
      }
      account();
      step = target;
      record(growMs, distMs, scene.timings().compositeMs, scene.timings().raysTouched);
      const int64_t budget = total > 0 ? total : seedlings[0].growth.maxVoxels;
      const Growth* first = scene.growth(0);
      reportProgress(progress, budget > 0 && first ? double(first->size()) / double(budget) : 0.0);
    }
  });
  if (!status) return fail(status.error());
  if (video) {
    if (Status st = video->finish(); !st) return fail(st.error());
  }
  if (!g.csv.empty()) {
    if (Status st = writeFileAtomic(g.csv, csv.str()); !st) return fail(st.error());
  }
  if (!g.save.empty()) {
    Session saved = scene.session();
    saved.dataset = datasetFor(opened, g.save);
    if (Status st = saveSession(saved, g.save); !st) return fail(st.error());
  }
  if (!g.mask.empty()) {
    VolumeGeometry geom = opened.volume->geometry();
    Volume maskVolume(geom, ScalarType::U8, labels, "seedling-mask");
    if (Status st = writeVolume(maskVolume, g.mask); !st) return fail(st.error());
  }
  const Growth* first = scene.growth(0);
  const char* firstStop = first ? growthStopName(first->stop()) : "not grown";
  if (o.json) {
    json j = {{"source", s.dataset.source},
              {"seedlings", count},
              {"voxels", unionVoxels},
              {"recorded_steps", frames},
              {"first_seedling_stop", firstStop}};
    if (overlap) {
      const OverlapScores sc = overlap->scores();
      j["vs_truth"] = {
          {"dice", sc.dice}, {"precision", sc.precision}, {"recall", sc.recall}, {"truth_voxels", sc.truth}};
    }
    if (video) j["video"] = {{"file", g.video}, {"frames", video->frames()}, {"codec", video->codec()}};
    for (const auto& [key, file] : {std::pair{"mask", g.mask}, {"csv", g.csv}, {"frames_dir", g.frames}})
      if (!file.empty()) j[key] = file;
    printJson(j);
    return kExitOk;
  }
  std::printf("grew %lld voxels (%d seedling%s) in %lld recorded steps; first seedling stopped: %s\n",
              static_cast<long long>(unionVoxels), count, count == 1 ? "" : "s", static_cast<long long>(frames),
              firstStop);
  if (overlap) {
    const OverlapScores sc = overlap->scores();
    std::printf("vs truth: dice %.4f, precision %.4f, recall %.4f (%lld truth voxels)\n", sc.dice, sc.precision,
                sc.recall, static_cast<long long>(sc.truth));
  }
  if (video)
    std::printf("video: %s, %lld frames, %s\n", g.video.c_str(), static_cast<long long>(video->frames()),
                video->codec().c_str());
  return kExitOk;
}

int runBenchGrow(const CommonOptions& o, int frameCount, int jumpCount) {
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  const MemoryStage stage("session", ls->session.memoryBudgetBytes);  // the budget an out-of-memory report names
  std::vector<Seedling>& sls = ls->session.seedlings;
  if (sls.empty()) sls.push_back(defaultSeedling(ls->session, *ls->volume));
  sls.resize(1);
  sls[0].growth.maxVoxels = 0;
  sls[0].shownVoxels = 0;
  sls[0].history.clear();
  Result<std::unique_ptr<Scene>> sceneResult = openScene(std::move(*ls));
  if (!sceneResult) return fail(sceneResult.error());
  Scene& scene = **sceneResult;
  const Session& s = scene.session();
  const double cacheMs = scene.timings().castMs;

  // Frames of a 1/30 s budget: the batch adapts so grow + distances + dirty composite fill it.
  constexpr double kFrameMs = 1000.0 / 30.0;
  int64_t batch = 64;
  struct Frame {
    double growMs, distMs, compMs, fullMs;
    int64_t voxels;
  };
  std::vector<Frame> timed;
  Image full;
  auto grown = [&] { return scene.growth(0) ? scene.growth(0)->size() : 0; };
  for (int f = 0; f < frameCount + 5 && !(scene.growth(0) && scene.growth(0)->finished()); ++f) {
    const int64_t before = grown();
    Result<GrowReport> r = scene.grow(0, before + batch);
    if (!r) return fail(r.error());
    auto t0 = Clock::now();
    if (Result<SceneWork> u = scene.update(); !u) return fail(u.error());
    const double cMs = msSince(t0);
    t0 = Clock::now();
    // The same frame without the dirty list, not in the budget.
    Compositor(*scene.cache(), s.shading, scene.mapSettings()).compositeAll(full, s.threads);
    const double aMs = msSince(t0);
    timed.push_back({r->growMs, r->distanceMs, cMs, aMs, grown() - before});
    const double frame = r->growMs + r->distanceMs + cMs;
    const double factor = std::clamp(kFrameMs / std::max(frame, 1e-3), 0.5, 2.0);
    batch = std::max<int64_t>(1, int64_t(double(batch) * factor));
  }
  // The first frames, while the batch adapts to the budget, are left out when there are enough.
  const size_t skip = timed.size() >= 10 ? 5 : 0;
  std::vector<double> compMs, fullMs, frameVoxelsPerS;
  double growSum = 0, distSum = 0, frameSum = 0;
  int64_t voxelSum = 0, framesRun = 0;
  for (size_t f = skip; f < timed.size(); ++f) {
    const Frame& t = timed[f];
    const double frame = t.growMs + t.distMs + t.compMs;
    growSum += t.growMs;
    distSum += t.distMs;
    frameSum += frame;
    voxelSum += t.voxels;
    compMs.push_back(t.compMs);
    fullMs.push_back(t.fullMs);
    frameVoxelsPerS.push_back(frame > 0 ? 1000.0 * double(t.voxels) / frame : 0.0);
    ++framesRun;
  }
  const bool imageMatches = compareImages(scene.image(), full).maxAbs == 0.0;
  const int64_t sustainedVoxels = grown();
  const char* sustainedStop = scene.growth(0) ? growthStopName(scene.growth(0)->stop()) : "not grown";

  // Jumps on a 20,000-voxel seedling: the same settings if they reach it, else a position-only
  // ball (every voxel eligible), which always does.
  constexpr int64_t kJumpVoxels = 20000;
  std::string jumpSettings = "session seedling";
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
  GrowthSettings js = s.seedlings[0].growth;
  js.maxVoxels = kJumpVoxels;
  if (Status st = growJumpSeedling(js); !st) return fail(st.error());
  if (grown() < kJumpVoxels) {
    js.weights = PriorityWeights{0, 0, 1, 0};
    js.positionFalloffMm = 1e4f;
    js.eligibility = 0;
    js.useValueRange = false;
    jumpSettings = "position-only ball";
    if (Status st = growJumpSeedling(js); !st) return fail(st.error());
  }
  const int64_t jumpVoxels = grown();
  std::mt19937_64 rng(20000);
  std::uniform_int_distribution<int64_t> pick(0, jumpVoxels);
  std::vector<double> jumpMs, jumpCompMs;
  for (int i = 0; i < jumpCount; ++i) {
    const int64_t to = pick(rng);
    Result<GrowReport> r = scene.show(0, to);
    if (!r) return fail(r.error());
    jumpMs.push_back(r->distanceMs);
    const auto t0 = Clock::now();
    if (Result<SceneWork> u = scene.update(); !u) return fail(u.error());
    jumpCompMs.push_back(msSince(t0));
  }

  const double rec = median(compMs), fullMed = median(fullMs);
  json j = {{"source", s.dataset.source},
            {"width", s.camera.width},
            {"height", s.camera.height},
            {"threads", s.threads > 0 ? s.threads : defaultThreadCount()},
            {"frames", framesRun},
            {"frame_budget_ms", kFrameMs},
            {"voxels_grown", voxelSum},
            {"voxels_per_s", frameSum > 0 ? 1000.0 * double(voxelSum) / frameSum : 0.0},
            {"voxels_per_s_median_frame", median(frameVoxelsPerS)},
            {"grow_ns_per_voxel", voxelSum > 0 ? 1e6 * growSum / double(voxelSum) : 0.0},
            {"distance_ns_per_voxel", voxelSum > 0 ? 1e6 * distSum / double(voxelSum) : 0.0},
            {"recomposite_ms_per_frame", rec},
            {"full_recomposite_ms", fullMed},
            {"speedup_vs_full", rec > 0 ? fullMed / rec : 0.0},
            {"dirty_equals_full_image", imageMatches},
            {"seedling_voxels", sustainedVoxels},
            {"seedling_stop", sustainedStop},
            {"jump_voxels", jumpVoxels},
            {"jump_settings", jumpSettings},
            {"jumps", jumpCount},
            {"jump_ms", median(jumpMs)},
            {"jump_ms_max", jumpMs.empty() ? 0.0 : *std::max_element(jumpMs.begin(), jumpMs.end())},
            {"jump_composite_ms", median(jumpCompMs)},
            {"vesselness_ms", scene.timings().vesselnessMs},
            {"cache_build_ms", cacheMs}};
  if (o.json) {
    printJson(j);
    return kExitOk;
  }
  for (const auto& [key, value] : j.items()) std::printf("%-28s %s\n", key.c_str(), value.dump().c_str());
  return kExitOk;
}

}  // namespace seed::cli
