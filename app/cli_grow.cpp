// SPDX-License-Identifier: MIT
// seedlings-cli grow: seedlings grown with the image kept current through the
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
#include "engine/grow/growth_presets.h"
#include "engine/grow/metrics.h"
#include "engine/grow/priority.h"
#include "engine/io/image.h"
#include "engine/io/mask_io.h"
#include "engine/io/phantom.h"
#include "engine/io/video_writer.h"
#include "engine/io/volume_io.h"
#include "engine/io/world_frame.h"
#include "engine/render/compositor.h"
#include "engine/render/orientation_labels.h"
#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"
#include "engine/scene/seedling_mask.h"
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

Status applyGrowFlags(const GrowOptions& g, const VolumeGeometry& geometry, GrowthSettings& s) {
  if (!g.preset.empty()) {
    Result<GrowthPreset> p = parseGrowthPreset(g.preset);
    if (!p) return p.error();
    s = applyGrowthPreset(*p, s);
  }
  if (!g.seed.empty() && !g.seedRas.empty())
    return Error{"--seed-ras", g.seedRas, "give the seed once: --seed (voxel) or --seed-ras (RAS mm), not both"};
  if (!g.seedRas.empty()) {
    auto v = parseList("--seed-ras", g.seedRas, 3, 3);
    if (!v) return v.error();
    Result<glm::ivec3> voxel = voxelOfRas(geometry, glm::dvec3((*v)[0], (*v)[1], (*v)[2]));
    if (!voxel) return Error{"--seed-ras", g.seedRas, voxel.error().reason};
    s.seedVoxel = *voxel;
  }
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
  addMaskSeedlings(*ls, g.fromMask, "", g.label);
  if (g.mip && ls->session.renderMode == RenderMode::Composite) ls->session.renderMode = RenderMode::SideBySide;
  GrowthSettings flagged = ls->session.seedlings[0].growth;
  if (Status st = applyGrowFlags(g, ls->volume->geometry(), flagged); !st) return fail(st.error());
  if (Status st = applyNamedView(ls->session, g.view, "--view"); !st) return fail(st.error());
  if (g.steps < 0 || g.every < 0) return fail(Error{"--steps/--every", "", "must be >= 0"});
  const bool isPhantom = ls->session.dataset.source == "phantom";
  std::optional<VesselPhantom> phantom;
  if (isPhantom) phantom.emplace(makeVesselPhantom(ls->session.dataset.phantom));

  std::optional<std::vector<uint8_t>> truth;
  if (!g.truth.empty()) {
    MaskSelect select;
    if (g.label >= 0) select.label = g.label;
    auto t = readMaskInGrid(g.truth, ls->volume->geometry(), select);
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
  const ViewGeometry shownView(s.camera, opened.volume->geometry());
  const EdgeLabels edgeLabels = orientationLabels(shownView);
  Image labelled;
  auto frameImage = [&]() -> const Image& {
    if (!g.labels) return scene.image();
    labelled = scene.image();
    drawOrientationLabels(labelled, edgeLabels, labelled.width > shownView.width() ? 2 : 1);
    return labelled;
  };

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

  // The union of all seedlings, for the counts and the truth scores (label = first seedling that
  // grew the voxel, 1-based).
  const int64_t voxelCount = opened.volume->geometry().voxelCount();
  std::vector<uint8_t> labels(size_t(voxelCount), 0);
  std::optional<IncrementalOverlap> overlap;
  if (truth) overlap.emplace(*truth);
  int64_t unionVoxels = 0;
  std::vector<int64_t> seen(size_t(count), 0);
  auto account = [&] {
    // Leak control may prune a timeline below what was counted: count again from scratch.
    bool shrank = false;
    for (int i = 0; i < count; ++i) shrank |= scene.session().seedlings[size_t(i)].shownVoxels < seen[size_t(i)];
    if (shrank) {
      std::fill(labels.begin(), labels.end(), uint8_t(0));
      std::fill(seen.begin(), seen.end(), int64_t(0));
      unionVoxels = 0;
      if (truth) overlap.emplace(*truth);
    }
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
      if (added == 0) break;  // every seedling is behind its stop condition (added < 0: pruned)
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
  if (!g.mask.empty()) {  // the workbench's export too: where seedlings overlap, the lowest wins
    if (Result<SeedlingMaskSummary> m = writeSeedlingMask(scene, g.mask); !m) return fail(m.error());
  }
  const Growth* first = scene.growth(0);
  const char* firstStop = first ? growthStopName(first->stop()) : "not grown";
  const std::string why = first ? first->whyStopped() : std::string();
  // The distance range follows a matte radius beyond the session's (never a silent clamp).
  const float rangeMm = scene.cache() ? scene.cache()->channels().maxDistanceMm : s.seedlingMaxDistanceMm;
  std::string rangeNote;
  if (rangeMm > s.seedlingMaxDistanceMm) {
    char buf[200];
    std::snprintf(buf, sizeof buf,
                  "distance range: %.4g mm, widened from seedlingCache.maxDistanceMm %.4g mm to the largest matte "
                  "radius (distance channels re-encoded, no re-cast)",
                  rangeMm, s.seedlingMaxDistanceMm);
    rangeNote = buf;
  }
  // Dropout slabs the first seedling's gap bridging found (0-based slice indices).
  json slabs = json::array();
  std::string slabNote;
  if (first)
    for (const Growth::DropoutSlab& d : first->dropoutSlabs()) {
      const char axis = "ijk"[d.axis];
      slabs.push_back({{"axis", std::string(1, axis)}, {"first", d.first}, {"last", d.last}});
      slabNote += (slabNote.empty() ? "" : ", ") + std::string(1, axis) + " " + std::to_string(d.first) +
                  (d.last > d.first ? "-" + std::to_string(d.last) : "");
    }
  if (o.json) {
    json j = {{"source", s.dataset.source},
              {"seedlings", count},
              {"voxels", unionVoxels},
              {"recorded_steps", frames},
              {"first_seedling_stop", firstStop},
              {"first_seedling_why", why},
              {"distance_range_mm", rangeMm},
              {"distance_range_follows_radius", rangeMm > s.seedlingMaxDistanceMm},
              {"dropout_slabs", slabs}};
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
  if (!why.empty() && first && first->stop() == GrowthStop::Exhausted) std::printf("why: %s\n", why.c_str());
  if (!rangeNote.empty()) std::printf("%s\n", rangeNote.c_str());
  if (!slabNote.empty())
    std::printf("dropout slabs found (0-based slices along the voxel axis): %s\n", slabNote.c_str());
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

}  // namespace seed::cli
