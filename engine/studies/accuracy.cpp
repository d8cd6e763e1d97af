// SPDX-License-Identifier: MIT
#include "engine/studies/accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "engine/base/atomic_file.h"
#include "engine/base/timing.h"
#include "engine/grow/growth.h"
#include "engine/render/compositor.h"
#include "engine/render/reference_renderer.h"
#include "engine/render/sample_cache.h"
#include "engine/scene/scene.h"
#include "engine/studies/plot.h"

namespace seed {
namespace {

// An untimed warm-up first: first touch of fresh buffers is not what a user waits for.
template <typename F>
double warmMedianMs(int repeats, F&& f) {
  f();
  return medianMs(repeats, f);
}

std::string fmt(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

double fitOrder(const std::vector<double>& steps, const std::vector<double>& errors) {
  // Least squares slope of log(error) against log(step), over points with error > 0.
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (size_t i = 0; i < steps.size(); ++i) {
    if (!(errors[i] > 0)) continue;
    const double x = std::log(steps[i]), y = std::log(errors[i]);
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++n;
  }
  if (n < 2) return 0;
  return (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

// Indices of the points of `knob` that no other point of it beats on both time and RMSE.
std::vector<size_t> paretoFront(const std::vector<AccuracyPoint>& points, const std::string& knob) {
  std::vector<size_t> front;
  for (size_t i = 0; i < points.size(); ++i) {
    const AccuracyPoint& p = points[i];
    if (p.knob != knob) continue;
    bool dominated = false;
    for (const AccuracyPoint& q : points)
      dominated |= &q != &p && q.knob == knob && q.timeMs <= p.timeMs && q.rmse <= p.rmse &&
                   (q.timeMs < p.timeMs || q.rmse < p.rmse);
    if (!dominated) front.push_back(i);
  }
  return front;
}

}  // namespace

int paretoChoice(const std::vector<AccuracyPoint>& points, const std::string& knob, double frameBudgetMs,
                 double invisibleRmse) {
  std::vector<size_t> front = paretoFront(points, knob);
  if (front.empty()) return -1;
  std::sort(front.begin(), front.end(), [&](size_t a, size_t b) { return points[a].timeMs < points[b].timeMs; });
  auto fits = [&](const AccuracyPoint& p) {
    const double cost = p.worstMs > 0 ? p.worstMs : p.timeMs;
    return cost <= (p.isDefault ? kDefaultBudgetSlack : 1.0) * frameBudgetMs;
  };
  // From the fastest, refine while refining pays: the finer setting fits the frame budget, the
  // current image is still visibly wrong, and the error falls by at least kMinGain.
  size_t choice = front[0];
  for (size_t k = 1; k < front.size(); ++k) {
    const AccuracyPoint &cur = points[choice], &next = points[front[k]];
    if (cur.rmse <= invisibleRmse || !fits(next) || next.rmse * kMinGain > cur.rmse) break;
    choice = front[k];
  }
  // Timing noise: the current default keeps its place when it is as good to the eye (no visible
  // error beyond the choice's) and within the slack of the choice's time.
  for (size_t i : front)
    if (points[i].isDefault && i != choice && points[i].timeMs <= kDefaultBudgetSlack * points[choice].timeMs &&
        points[i].rmse <= std::max(points[choice].rmse, invisibleRmse))
      choice = i;
  return int(choice);
}

Result<AccuracyReport> measureAccuracy(const LoadedSession& loaded, const std::string& scene,
                                       const AccuracyOptions& o) {
  AccuracyReport report;
  report.scene = scene;
  Session s = loaded.session;
  s.camera.width = o.width;
  s.camera.height = o.height;
  const Sampler sampler(loaded.volume, o.threads);
  const ViewGeometry view(s.camera, loaded.volume->geometry());
  // The scene's own maps and channels (the study composites without seedling mattes, so without
  // distance channels: the seedling-distance rows below build theirs).
  const MapSettings maps = seedMaps(s);
  CacheChannels channels = sceneChannels(s, false);
  channels.seedlings = 0;
  const float step0 = s.sampling.stepVoxels;

  // Steps 2 .. 1/8 voxel plus the session's own, coarsest first.
  std::vector<float> sweep = {2.0f, 1.0f, 0.5f, 0.25f, 0.125f};
  if (std::find(sweep.begin(), sweep.end(), step0) == sweep.end()) sweep.push_back(step0);
  std::sort(sweep.begin(), sweep.end(), std::greater<>());
  // Ground truth: float, no cache, no early termination, 8x finer than the finest step tried (so
  // at least 8x finer than the default, and the same truth whatever the default is).
  Sampling truthSampling = s.sampling;
  truthSampling.stepVoxels = sweep.back() / 8;
  truthSampling.earlyTermination = 1.0f;
  // These two 1/64-voxel renders take about a third of the run: they report their own rays, so
  // the bar moves from the start instead of sitting at 0% until they are done.
  Progress truthProgress(o.progress, 0.0, 0.25), truthMipProgress(o.progress, 0.25, 0.3);
  const Image truth =
      renderReference(sampler, view, truthSampling, s.shading, maps, RenderMode::Composite, o.threads, &truthProgress);
  const Image truthMip =
      renderReference(sampler, view, truthSampling, s.shading, maps, RenderMode::Mip, o.threads, &truthMipProgress);
  reportProgress(o.progress, 0.3);

  auto add = [&](const std::string& knob, const std::string& setting, double x, double ms, const Image& img,
                 const Image& ref, bool isDefault) {
    const ImageDifference d = compareImages(img, ref);
    report.points.push_back({knob, setting, x, ms, d.rmse, d.psnrDb, d.maxAbs, isDefault});
  };
  auto buildCache = [&](const Sampling& sampling) {
    return SampleCache::build(sampler, view, sampling, s.shading, channels,
                              cacheBuildOptions(s.memoryBudgetBytes, o.threads));
  };

  // Step size: reference (direct) and cache re-composite.
  std::vector<double> steps, refErr, cacheErr;
  for (size_t i = 0; i < sweep.size(); ++i) {
    if (cancelled(o.progress)) return Error{"", "", "cancelled"};
    reportProgress(o.progress, 0.3 + 0.3 * double(i) / double(sweep.size()));
    const bool isDefault = sweep[i] == step0;
    Sampling sampling = s.sampling;
    sampling.stepVoxels = sweep[i];
    Image ref;
    const double refMs = warmMedianMs(o.repeats, [&] {
      ref = renderReference(sampler, view, sampling, s.shading, maps, RenderMode::Composite, o.threads);
    });
    add("step (reference)", fmt(sampling.stepVoxels), sampling.stepVoxels, refMs, ref, truth, isDefault);
    auto cache = buildCache(sampling);
    if (!cache.ok()) return cache.error();
    Image img;
    const double ms =
        warmMedianMs(o.repeats, [&] { Compositor(*cache, s.shading, maps).compositeAll(img, o.threads); });
    add("step (cache)", fmt(sampling.stepVoxels), sampling.stepVoxels, ms, img, truth, isDefault);
    // What the frame budget is checked against: the slowest of the session's transfer functions
    // (a user toggles between them on the same cache).
    double worst = ms;
    for (const auto& [name, tf] : s.transferFunctions) {
      if (name == s.activeTransferFunction || (tf.usesGradient() && !channels.gradientMagnitude)) continue;
      Image other;
      const MapSettings m{tf, s.seeds, {}};
      worst = std::max(worst, warmMedianMs(std::max(o.repeats, 9),
                                           [&] { Compositor(*cache, s.shading, m).compositeAll(other, o.threads); }));
    }
    report.points.back().worstMs = worst;
    steps.push_back(sampling.stepVoxels);
    refErr.push_back(report.points[report.points.size() - 2].rmse);
    cacheErr.push_back(report.points.back().rmse);
  }
  report.stepOrderReference = fitOrder(steps, refErr);
  report.stepOrderCache = fitOrder(steps, cacheErr);

  // The default cache, reused by the knobs below.
  auto cache = buildCache(s.sampling);
  if (!cache.ok()) return cache.error();
  Image cached;
  const double cachedMs =
      warmMedianMs(o.repeats, [&] { Compositor(*cache, s.shading, maps).compositeAll(cached, o.threads); });

  // Quantization widths, emulated in the reference (the cache stores 8 bits of each), against the
  // float reference at the same step so that only the quantization differs.
  Sampling sameStep = s.sampling;
  sameStep.earlyTermination = 1.0f;
  std::vector<Seed> distanceSeeds = s.seeds;
  if (distanceSeeds.empty()) {  // a seed matte at the centre stands in for a seedling's distances
    Seed seed;
    seed.positionVoxel = glm::vec3(loaded.volume->dims() - 1) * 0.5f;
    seed.radiusMm = s.seedlingMaxDistanceMm;
    seed.mn = 0.1f;
    distanceSeeds.push_back(seed);
  }
  const MapSettings distanceMaps{maps.transfer, distanceSeeds, {}};
  const Image floatRef = renderReference(sampler, view, sameStep, s.shading, maps, RenderMode::Composite, o.threads);
  const Image floatRefSeeded =
      renderReference(sampler, view, sameStep, s.shading, distanceMaps, RenderMode::Composite, o.threads);
  for (int bits : {4, 6, 8, 10, 12}) {
    if (cancelled(o.progress)) return Error{"", "", "cancelled"};
    reportProgress(o.progress, 0.6 + 0.15 * (bits - 4) / 8.0);
    for (const std::string which : {"value bits", "illumination bits", "normal bits", "distance bits"}) {
      Quantization q;
      q.maxDistanceMm = s.seedlingMaxDistanceMm;
      if (which == "value bits") q.valueBits = bits;
      if (which == "illumination bits") q.illuminationBits = bits;
      if (which == "normal bits") q.normalBits = bits;
      if (which == "distance bits") q.distanceBits = bits;
      const bool distance = which == "distance bits";
      Image img;
      const double ms = warmMedianMs(1, [&] {
        img = renderReference(sampler, view, sameStep, s.shading, distance ? distanceMaps : maps, RenderMode::Composite,
                              o.threads, nullptr, q);
      });
      add(which, std::to_string(bits), bits, ms, img, distance ? floatRefSeeded : floatRef, bits == 8);
    }
  }
  {  // Perspective: one eye direction for every ray (the per-code table's, and the reference's)
    // against each ray's own, on this view made perspective (an orthographic session gets the
    // default field of view at its distance).
    CameraPose pose = s.camera;
    pose.projection = Projection::Perspective;
    const ViewGeometry persp(pose, loaded.volume->geometry());
    Quantization perRay;
    perRay.eyePerRay = true;
    const Image one = renderReference(sampler, persp, sameStep, s.shading, maps, RenderMode::Composite, o.threads);
    const Image own =
        renderReference(sampler, persp, sameStep, s.shading, maps, RenderMode::Composite, o.threads, nullptr, perRay);
    const ImageDifference d = compareImages(one, own);
    report.notes.push_back("Perspective shading (" + fmt(pose.fovDeg) +
                           " degree field of view): one eye direction for every ray, as the cache's per-code shading "
                           "table needs, against each ray's own direction to the eye: RMSE " +
                           fmt(d.rmse) + ", max " + fmt(d.maxAbs) + ".");
  }
  {  // The shading table's precision alone: the cache's holds halves (shading_lut.h).
    Quantization q;
    q.halfShading = true;
    Image img;
    const double ms = warmMedianMs(1, [&] {
      img = renderReference(sampler, view, sameStep, s.shading, maps, RenderMode::Composite, o.threads, nullptr, q);
    });
    add("shading table bits", "11 (half)", 11, ms, img, floatRef, true);  // significant bits
  }

  // Cached re-composite vs direct rendering at the session's settings.
  reportProgress(o.progress, 0.75);
  Image direct;
  const double directMs = warmMedianMs(o.repeats, [&] {
    direct = renderReference(sampler, view, s.sampling, s.shading, maps, RenderMode::Composite, o.threads);
  });
  add("cache vs direct", "direct", 0, directMs, direct, truth, false);
  add("cache vs direct", "cache", 1, cachedMs, cached, truth, true);

  // RLE (a-priori transparent range) on and off.
  {
    Sampling off = s.sampling;
    off.transparent.enabled = false;
    auto full = buildCache(off);
    if (!full.ok()) return full.error();
    Image img;
    const double ms = warmMedianMs(o.repeats, [&] { Compositor(*full, s.shading, maps).compositeAll(img, o.threads); });
    add("RLE", "off", 0, ms, img, truth, !s.sampling.transparent.enabled);
    add("RLE", "on", 1, cachedMs, cached, truth, s.sampling.transparent.enabled);
  }

  // Early termination thresholds (compositor only: same cache). Against the fine truth the step's
  // error hides the threshold's, so the choice uses the error against no termination at the same
  // step: the fastest threshold whose own error stays under an 8-bit display's quantum.
  const double displayQuantum = kDisplayQuantumRmse;
  {
    Image never;
    struct Candidate {
      float term;
      double ms, own;
    };
    std::vector<Candidate> invisible;
    std::string choice;
    double choiceMs = 0, choiceRmse = 0;
    for (float term : {1.0f, 0.999f, 0.99f, 0.95f, 0.9f}) {
      Sampling sampling = s.sampling;
      sampling.earlyTermination = term;
      auto c = buildCache(sampling);
      if (!c.ok()) return c.error();
      Image img;
      const double ms = warmMedianMs(o.repeats, [&] { Compositor(*c, s.shading, maps).compositeAll(img, o.threads); });
      add("early termination", fmt(term), term, ms, img, truth, term == s.sampling.earlyTermination);
      if (term == 1.0f) never = img;
      const double own = compareImages(img, never).rmse;
      if (own <= displayQuantum) invisible.push_back({term, ms, own});
    }
    // The fastest invisible threshold; the default keeps its place within 20% of that time (the
    // times are close and noisy, so the choice would otherwise flip from run to run).
    for (const auto& c : invisible)
      if (choice.empty() || c.ms < choiceMs) {
        choice = fmt(c.term);
        choiceMs = c.ms;
        choiceRmse = c.own;
      }
    for (const auto& c : invisible)
      if (c.term == s.sampling.earlyTermination && c.ms <= kDefaultBudgetSlack * choiceMs) {
        choice = fmt(c.term);
        choiceMs = c.ms;
        choiceRmse = c.own;
      }
    report.paretoEarlyTermination = choice;
    report.notes.push_back(
        "Pareto choice for early termination (the fastest threshold, the default within 20%, whose "
        "own RMSE against no termination stays under the 8-bit display quantum " +
        fmt(displayQuantum) + "): " + choice + ", own RMSE " + fmt(choiceRmse) + " at " + fmt(choiceMs) + " ms; " +
        (choice == fmt(s.sampling.earlyTermination) ? "that is the default." : "the default differs."));
  }

  // MIP from the cache against the fine MIP.
  {
    Image mip;
    const double ms = warmMedianMs(
        o.repeats, [&] { Compositor(*cache, s.shading, maps, RenderMode::Mip).compositeAll(mip, o.threads); });
    add("MIP", "cache", 1, ms, mip, truthMip, true);
    Image refMip;
    const double refMs = warmMedianMs(o.repeats, [&] {
      refMip = renderReference(sampler, view, s.sampling, s.shading, maps, RenderMode::Mip, o.threads);
    });
    add("MIP", "direct", 0, refMs, refMip, truthMip, false);
  }

  // Seedling distances: incremental min updates per frame against clearing and re-applying every
  // voxel so far. Both are meant to give the same bytes; the table shows that and what each costs.
  reportProgress(o.progress, 0.9);
  if (!s.seedlings.empty()) {
    const Seedling& sl = s.seedlings.front();
    std::unique_ptr<PriorityField> vesselness;
    if (sl.growth.weights.vesselness > 0)
      vesselness = std::make_unique<PriorityField>(computeVesselness(sampler, VesselnessParams{}));
    auto growth = Growth::create(sampler, vesselness.get(), sl.growth);
    CacheChannels ch = channels;
    ch.seedlings = 1;
    ch.maxDistanceMm = s.seedlingMaxDistanceMm;
    auto inc =
        SampleCache::build(sampler, view, s.sampling, s.shading, ch, cacheBuildOptions(s.memoryBudgetBytes, o.threads));
    auto full =
        SampleCache::build(sampler, view, s.sampling, s.shading, ch, cacheBuildOptions(s.memoryBudgetBytes, o.threads));
    if (growth.ok() && inc.ok() && full.ok()) {
      const std::vector<GrownVoxel> grown = growth->advance(4000);
      std::vector<glm::ivec3> voxels;
      for (const GrownVoxel& g : grown) voxels.push_back(growth->voxelOf(g.index));
      const size_t frame = 100;
      std::vector<double> incMs, fullMs;
      for (size_t b = 0; b < voxels.size(); b += frame) {
        const size_t e = std::min(voxels.size(), b + frame);
        DistanceUpdates up{
            .seedling = 0, .voxels = std::vector<glm::ivec3>(voxels.begin() + b, voxels.begin() + e), .neighbours = {}};
        auto t0 = Clock::now();
        inc->applyDistances(up, o.threads);
        incMs.push_back(msSince(t0));
        if (b % (10 * frame) == 0 || e == voxels.size()) {  // from scratch every 10th frame (it is slow)
          t0 = Clock::now();
          full->clearDistances(0);
          full->applyDistances(DistanceUpdates{.seedling = 0,
                                               .voxels = std::vector<glm::ivec3>(voxels.begin(), voxels.begin() + e),
                                               .neighbours = {}},
                               o.threads);
          fullMs.push_back(msSince(t0));
        }
      }
      const MapSettings sm{maps.transfer, s.seeds, {sl.matte}};
      Image a, b;
      Compositor(*full, s.shading, sm).compositeAll(b, o.threads);
      Compositor(*inc, s.shading, sm).compositeAll(a, o.threads);
      add("seedling distance", "from scratch per frame", 0, median(fullMs), b, b, false);
      add("seedling distance", "incremental per frame", 1, median(incMs), a, b, true);
      report.notes.push_back(
          "Seedling distances over " + std::to_string(voxels.size()) + " voxels in frames of 100: incremental " +
          fmt(median(incMs)) + " ms per frame, from scratch " + fmt(median(fullMs)) +
          " ms (median over the sampled frames); images differ by RMSE " + fmt(report.points.back().rmse) + ".");
    }
  }

  // Pareto front of the step knob for the cache: which settings no other beats on both axes.
  std::string front;
  bool defaultOnFront = false;
  for (size_t i : paretoFront(report.points, "step (cache)")) {
    front += (front.empty() ? "" : ", ") + report.points[i].setting;
    defaultOnFront |= report.points[i].isDefault;
  }
  report.notes.push_back("Pareto-optimal cache steps (voxels): " + front + "; the default " + fmt(step0) +
                         (defaultOnFront ? " is on the front" : " is NOT on the front") +
                         " (times are medians on a shared 2-core machine; close times can swap).");
  if (const int c = paretoChoice(report.points, "step (cache)", o.frameBudgetMs); c >= 0) {
    const AccuracyPoint& p = report.points[size_t(c)];
    report.paretoStep = p.setting;
    std::string frames;
    for (const AccuracyPoint& q : report.points)
      if (q.knob == "step (cache)")
        frames += (frames.empty() ? "" : ", ") + q.setting + ": " + fmt(std::round(q.worstMs * 10) / 10);
    report.notes.push_back("Slowest transfer function's re-composite per cache step (voxels: ms): " + frames + ".");
    report.notes.push_back(
        "Pareto choice for the step (from the fastest on the front, refined while the finer step "
        "fits the " +
        fmt(std::round(o.frameBudgetMs * 10) / 10) +
        " ms frame budget, the image is still visibly wrong and the error falls by a third): " + p.setting +
        " voxels, RMSE " + fmt(p.rmse) + ", slowest re-composite " + fmt(p.worstMs) + " ms; " +
        (p.isDefault ? "that is the default." : "the default differs."));
  }
  // Widths cost memory, not time: the choice is the narrowest whole-byte width whose error stays
  // below the quantum of an 8-bit display (RMSE of rounding to 1/255: 1/(255 sqrt 12)).
  for (const std::string knob : {"value bits", "illumination bits", "normal bits", "distance bits"}) {
    int enough = 0;
    for (const AccuracyPoint& p : report.points)
      if (p.knob == knob && p.rmse <= displayQuantum && (enough == 0 || p.x < enough)) enough = int(p.x);
    // Normal bits are per octahedral axis: 8 of them are the cache's 16-bit code.
    const bool normal = knob == "normal bits";
    const std::string bytes = enough == 0   ? "none of the widths tried"
                              : enough <= 8 ? (normal ? "8 per axis (a 16-bit code)" : "8 (one byte)")
                                            : (normal ? "16 per axis (too wide for the code)" : "16 (two bytes)");
    const std::string stores = knob == "illumination bits" ? "the former layout stored 8 per light; the cache now "
                                                             "stores normals instead."
                               : normal                    ? "the cache stores 8 per axis."
                                                           : "the cache stores 8.";
    report.notes.push_back("Pareto choice for " + knob + ": " + bytes + "; " +
                           (enough
                                ? std::to_string(enough) + " bits already keep RMSE under the 8-bit display quantum " +
                                      fmt(displayQuantum) + "; " + stores
                                : stores));
  }
  report.notes.push_back("Convergence in the step: reference order " + fmt(report.stepOrderReference) +
                         ", cache order " + fmt(report.stepOrderCache) +
                         " (expected 1 for point sampling of sharp boundaries; smooth data converges faster "
                         "until the 8-bit quantization floor).");
  report.notes.push_back(
      "Quantization widths are emulated in the reference renderer at the session's step with "
      "early termination off; the cache itself stores 8 bits of each.");
  reportProgress(o.progress, 1.0);
  return report;
}

Status writeAccuracyReport(const AccuracyReport& r, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir.string(), "", "cannot create folder: " + ec.message()};
  auto writeText = [](const std::filesystem::path& file, const std::string& text) {
    return writeFileAtomic(file, text);
  };
  std::ostringstream csv, md;
  csv << "scene,knob,setting,time_ms,rmse,psnr_db,max_abs,default\n";
  md << "| knob | setting | time (ms) | RMSE | PSNR (dB) | max error | default |\n|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.points) {
    csv << r.scene << "," << p.knob << "," << p.setting << "," << p.timeMs << "," << p.rmse << "," << p.psnrDb << ","
        << p.maxAbs << "," << (p.isDefault ? 1 : 0) << "\n";
    char buf[256];
    std::snprintf(buf, sizeof buf, "| %s | %s | %.2f | %.2e | %.1f | %.2e | %s |\n", p.knob.c_str(), p.setting.c_str(),
                  p.timeMs, p.rmse, p.psnrDb, p.maxAbs, p.isDefault ? "yes" : "");
    md << buf;
  }
  md << "\n";
  for (const auto& n : r.notes) md << "- " << n << "\n";
  if (Status st = writeText(dir / "accuracy.csv", csv.str()); !st.ok()) return st;
  if (Status st = writeText(dir / "accuracy.md", md.str()); !st.ok()) return st;

  // RMSE against time, both on log axes, one curve per timed knob, defaults marked.
  LinePlot timePlot;
  timePlot.title = r.scene + ": error against run time";
  timePlot.xLabel = "run time (log scale)";
  timePlot.yLabel = "RMSE vs fine reference (log scale)";
  timePlot.xAxis = {AxisScale::Log10, TickUnit::Milliseconds};
  timePlot.yAxis = {AxisScale::Log10, TickUnit::Plain};
  LinePlot bitsPlot;
  bitsPlot.title = r.scene + ": error against quantization width";
  bitsPlot.xLabel = "bits";
  bitsPlot.yLabel = "RMSE vs float (log scale)";
  bitsPlot.yAxis = {AxisScale::Log10, TickUnit::Plain};
  PlotSeries defaults{"defaults (ring)", {}, true};
  std::vector<std::string> knobs;
  for (const auto& p : r.points)
    if (std::find(knobs.begin(), knobs.end(), p.knob) == knobs.end()) knobs.push_back(p.knob);
  for (const std::string& k : knobs) {
    PlotSeries series{k, {}};
    const bool bits = k.find("bits") != std::string::npos;
    for (const auto& p : r.points) {
      if (p.knob != k) continue;
      const double y = std::max(p.rmse, 1e-7);
      series.points.push_back(bits ? glm::dvec2(p.x, y) : glm::dvec2(std::max(p.timeMs, 1e-3), y));
      if (p.isDefault && !bits) defaults.points.push_back(series.points.back());
    }
    (bits ? bitsPlot : timePlot).series.push_back(series);
  }
  timePlot.series.push_back(defaults);
  if (Status st = writeLinePlot(timePlot, dir / "error_vs_time.png"); !st.ok()) return st;
  return writeLinePlot(bitsPlot, dir / "error_vs_bits.png");
}

}  // namespace seed
