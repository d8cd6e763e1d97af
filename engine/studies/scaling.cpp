// SPDX-License-Identifier: MIT
#include "engine/studies/scaling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sstream>

#include "engine/base/atomic_file.h"
#include "engine/base/timing.h"
#include "engine/grow/growth.h"
#include "engine/io/phantom.h"
#include "engine/render/compositor.h"
#include "engine/render/sample_cache.h"
#include "engine/scene/dataset.h"
#include "engine/scene/session.h"
#include "engine/studies/plot.h"

namespace seed {
namespace {

// Resets the kernel's peak-RSS mark; false where that is not supported.
bool resetPeak() {
  std::ofstream f("/proc/self/clear_refs");
  f << "5";
  return bool(f);
}

double peakMiB() {
  std::ifstream f("/proc/self/status");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  return -1;
}

double fitExponent(const std::vector<ScalingPoint>& pts, const std::string& sweep, double ScalingPoint::*y) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& p : pts) {
    if (p.sweep != sweep || !(p.*y > 0) || !(p.x > 0)) continue;
    const double a = std::log(p.x), b = std::log(p.*y);
    sx += a;
    sy += b;
    sxx += a * a;
    sxy += a * b;
    ++n;
  }
  return n < 2 ? NAN : (n * sxy - sx * sy) / (n * sxx - sx * sx);
}

std::string fmt(double v, int digits = 2) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

}  // namespace

Result<ScalingReport> measureScaling(const ScalingOptions& o) {
  ScalingReport r;
  // Sessions come from the phantom defaults (opaque TF scaled to the volume's range, transparent
  // range), not the shipped phantom session, whose TF is fixed for the 128^3 phantom.
  auto sessionFor = [&](int volumeSize, int image) -> Result<LoadedSession> {
    DatasetSpec spec;
    spec.phantom.size = volumeSize;
    auto volume = loadDataset(spec, {});
    if (!volume) return volume.error();
    LoadedSession ls;
    ls.volume = *volume;
    ls.session = defaultSessionFor(*ls.volume, "phantom");
    ls.session.dataset = spec;
    ls.session.camera.width = ls.session.camera.height = image;
    return ls;
  };
  const size_t configurations = o.imageSizes.size() + o.volumeSizes.size() + o.seedlingSizes.size();
  size_t configurationsDone = 0;
  auto configurationDone = [&] { reportProgress(o.progress, double(++configurationsDone) / double(configurations)); };
  auto renderCosts = [&](const std::string& sweep, double x, int volumeSize, int image) -> Status {
    ScalingPoint p;
    p.sweep = sweep;
    p.x = x;
    const bool peakOk = resetPeak();
    Result<LoadedSession> ls = Error{};
    p.loadMs = medianMs(1, [&] { ls = sessionFor(volumeSize, image); });
    if (!ls.ok()) return ls.error();
    const Session& s = ls->session;
    auto stagePeak = [&] {  // the peak since the last call, then reset
      const double m = peakOk ? peakMiB() : -1;
      resetPeak();
      return m;
    };
    p.peakLoadMiB = stagePeak();
    std::unique_ptr<SampleCache> cache;
    std::unique_ptr<Sampler> sampler;
    p.buildMs = medianMs(1, [&] {
      sampler = std::make_unique<Sampler>(ls->volume, o.threads);
      auto c = SampleCache::build(*sampler, ViewGeometry(s.camera, ls->volume->geometry()), s.sampling, s.shading, {},
                                  cacheBuildOptions(s.memoryBudgetBytes, o.threads));
      if (c.ok()) cache = std::make_unique<SampleCache>(std::move(c.value()));
    });
    if (!cache) return Error{"", "scaling", "cache build failed at " + sweep + " " + fmt(x, 0)};
    p.peakBuildMiB = stagePeak();
    Image img;
    const Compositor comp(*cache, s.shading, MapSettings{s.activeTf(), {}, {}});
    comp.compositeAll(img, o.threads);
    p.recomposeMs = medianMs(o.repeats, [&] { comp.compositeAll(img, o.threads); });
    p.samplesKept = cache->stats().samplesKept;
    p.peakCompositeMiB = stagePeak();
    p.peakMiB = peakOk ? std::max(p.peakBuildMiB, p.peakCompositeMiB) : -1;
    r.points.push_back(p);
    configurationDone();
    return okStatus();
  };
  for (int image : o.imageSizes)
    if (Status st = renderCosts("image", image, o.volumeSize, image); !st.ok()) return st.error();
  for (int vol : o.volumeSizes)
    if (Status st = renderCosts("volume", vol, vol, o.imageSize); !st.ok()) return st.error();

  // Seedling size: a position-only ball from the volume centre (every voxel eligible), so the
  // size is exactly what was asked for; distances updated in frames of 100 voxels.
  auto ls = sessionFor(o.volumeSize, o.imageSize);
  if (!ls.ok()) return ls.error();
  const Session& s = ls->session;
  const Sampler sampler(ls->volume, o.threads);
  for (int64_t n : o.seedlingSizes) {
    const bool peakOk = resetPeak();
    CacheChannels ch;
    ch.seedlings = 1;
    ch.maxDistanceMm = s.seedlingMaxDistanceMm;
    auto cache = SampleCache::build(sampler, ViewGeometry(s.camera, ls->volume->geometry()), s.sampling, s.shading, ch,
                                    cacheBuildOptions(s.memoryBudgetBytes, o.threads));
    if (!cache.ok()) return cache.error();
    GrowthSettings gs;
    gs.seedVoxel = ls->volume->dims() / 2;
    gs.weights = PriorityWeights{0, 0, 1, 0};
    gs.positionFalloffMm = 1e6f;
    gs.eligibility = 0;
    auto growth = Growth::create(sampler, nullptr, gs);
    if (!growth.ok()) return growth.error();
    ScalingPoint p;
    p.sweep = "seedling";
    p.x = double(n);
    std::vector<GrownVoxel> grown;
    p.growMs = medianMs(1, [&] { grown = growth->advance(n); });
    p.distanceMs = medianMs(1, [&] {
      for (size_t b = 0; b < grown.size(); b += 100) {
        DistanceUpdates up;
        for (size_t i = b; i < std::min(grown.size(), b + 100); ++i)
          up.voxels.push_back(growth->voxelOf(grown[i].index));
        cache->applyDistances(up, o.threads);
      }
    });
    p.samplesKept = cache->stats().samplesKept;
    p.peakMiB = peakOk ? peakMiB() : -1;
    r.points.push_back(p);
    configurationDone();
  }

  auto fit = [&](const std::string& what, const std::string& sweep, double ScalingPoint::*y) {
    r.fits.push_back(what + " ~ " + sweep + "^" + fmt(fitExponent(r.points, sweep, y)));
  };
  fit("cache build", "image", &ScalingPoint::buildMs);
  fit("re-composite", "image", &ScalingPoint::recomposeMs);
  fit("cache build", "volume", &ScalingPoint::buildMs);
  fit("re-composite", "volume", &ScalingPoint::recomposeMs);
  fit("growth", "seedling", &ScalingPoint::growMs);
  fit("distance updates", "seedling", &ScalingPoint::distanceMs);
  // Re-composite per kept sample over both rendering sweeps: linear in kept samples?
  double sum = 0;
  int n = 0;
  for (const auto& p : r.points)
    if (p.sweep != "seedling" && p.samplesKept > 0) {
      sum += p.recomposeMs * 1e6 / p.samplesKept;
      ++n;
    }
  if (n) r.fits.push_back("re-composite per kept sample: " + fmt(sum / n, 1) + " ns on average over both sweeps");
  return r;
}

Status writeScalingReport(const ScalingReport& r, const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir.string(), "", "cannot create folder: " + ec.message()};
  std::ostringstream csv, md;
  csv << "sweep,x,samples_kept,build_ms,recompose_ms,grow_ms,distance_ms,peak_mib,load_ms,peak_load_mib,peak_build_"
         "mib,peak_composite_mib\n";
  md << "| sweep | size | samples kept | build (ms) | re-composite (ms) | grow (ms) | distances (ms) | peak RSS (MiB) "
        "| phantom made (ms) | peak RSS: phantom / build / composite (MiB) |\n"
        "|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : r.points) {
    const bool render = p.sweep != "seedling";
    csv << p.sweep << "," << p.x << "," << p.samplesKept << "," << p.buildMs << "," << p.recomposeMs << "," << p.growMs
        << "," << p.distanceMs << "," << p.peakMiB << "," << p.loadMs << "," << p.peakLoadMiB << "," << p.peakBuildMiB
        << "," << p.peakCompositeMiB << "\n";
    md << "| " << p.sweep << " | " << fmt(p.x, 0) << " | " << p.samplesKept << " | " << fmt(p.buildMs, 1) << " | "
       << fmt(p.recomposeMs, 2) << " | " << fmt(p.growMs, 1) << " | " << fmt(p.distanceMs, 1) << " | "
       << fmt(p.peakMiB, 0) << " | " << (render ? fmt(p.loadMs, 0) : "") << " | "
       << (render ? fmt(p.peakLoadMiB, 0) + " / " + fmt(p.peakBuildMiB, 0) + " / " + fmt(p.peakCompositeMiB, 0) : "")
       << " |\n";
  }
  md << "\n";
  for (const auto& f : r.fits) md << "- " << f << "\n";
  for (const auto& [name, text] :
       {std::pair<std::string, std::string>{"scaling.csv", csv.str()}, {"scaling.md", md.str()}}) {
    if (Status st = writeFileAtomic(dir / name, text); !st) return st;
  }
  struct Axis {
    const char* sweep;
    const char* label;
  };
  for (const Axis& a : {Axis{"image", "image edge (px, log scale)"}, Axis{"volume", "volume edge (voxels, log scale)"},
                        Axis{"seedling", "seedling voxels (log scale)"}}) {
    LinePlot plot;
    plot.title = std::string("cost against ") + a.sweep + " size";
    plot.xLabel = a.label;
    plot.yLabel = "ms, and MiB for peak RSS (log scale)";
    plot.xAxis = {AxisScale::Log10, TickUnit::Plain};
    plot.yAxis = {AxisScale::Log10, TickUnit::Plain};
    const bool seedling = std::string(a.sweep) == "seedling";
    PlotSeries s1{seedling ? "growth (ms)" : "sampler + cache build (ms)", {}},
        s2{seedling ? "distance updates (ms)" : "re-composite (ms)", {}}, s3{"peak RSS (MiB)", {}};
    for (const auto& p : r.points) {
      if (p.sweep != a.sweep) continue;
      s1.points.push_back({p.x, std::max(1e-3, seedling ? p.growMs : p.buildMs)});
      s2.points.push_back({p.x, std::max(1e-3, seedling ? p.distanceMs : p.recomposeMs)});
      if (p.peakMiB > 0) s3.points.push_back({p.x, p.peakMiB});
    }
    plot.series = {s1, s2, s3};
    if (Status st = writeLinePlot(plot, dir / (std::string("scaling_") + a.sweep + ".png")); !st.ok()) return st;
  }
  return okStatus();
}

}  // namespace seed
