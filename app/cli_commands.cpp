// SPDX-License-Identifier: MIT
#include "app/cli_commands.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <functional>
#include <map>
#include <optional>
#include <type_traits>

#include <nlohmann/json.hpp>

#include "app/cli_print.h"
#include "engine/base/memory_stage.h"
#include "engine/base/number_text.h"
#include "engine/base/parallel.h"
#include "engine/base/progress_bar.h"
#include "engine/base/timing.h"
#include "engine/io/image.h"
#include "engine/io/world_frame.h"
#include "engine/render/compositor.h"
#include "engine/render/orientation_labels.h"
#include "engine/render/reference_renderer.h"
#include "engine/render/sample_cache.h"
#include "engine/render/sampler.h"
#include "engine/scene/dataset.h"
#include "engine/scene/scene.h"
#include "engine/scene/session.h"
#include "engine/scene/session_json.h"

namespace seed::cli {
namespace {

using json = nlohmann::json;
int fail(const Error& e) { return failWith(e); }

int effectiveThreads(const Session& s) { return s.threads > 0 ? s.threads : defaultThreadCount(); }

Image reference(const Sampler& sampler, const ViewGeometry& view, const Session& s, const MapSettings& maps,
                RenderMode mode) {
  Image image;
  runWithProgressBar("reference", [&](Progress* p) {
    image = renderReference(sampler, view, s.sampling, s.shading, maps, mode, s.threads, p);
  });
  return image;
}

}  // namespace

Result<LoadedSession> openInput(const CommonOptions& o) {
  std::vector<std::string> sets = o.sets;
  if (!o.series.empty()) sets.push_back("/dataset/series=" + json(o.series).dump());
  if (!o.frame.empty()) {
    const bool digits = o.frame.size() <= 9 && o.frame.find_first_not_of("0123456789") == std::string::npos;
    if (o.frame != "mip" && !digits)
      return Error{"--frame", "", "must be a frame index >= 0 (0-based) or mip, got '" + o.frame.substr(0, 40) + "'"};
    sets.push_back("/dataset/frame=" + (digits ? o.frame : json(o.frame).dump()));
  }
  Result<LoadedSession> ls = openSessionOrVolume(o.input, sets);
  if (ls)
    for (const std::string& notice : ls->notices) std::fprintf(stderr, "%s\n", notice.c_str());
  return ls;
}

Result<std::unique_ptr<Scene>> openScene(LoadedSession loaded, const SceneOptions& options) {
  Result<std::unique_ptr<Scene>> scene = Scene::create(std::move(loaded), options);
  if (!scene) return scene;
  std::optional<Result<SceneWork>> done;
  runWithProgressBar("scene", [&](Progress* p) { done.emplace((*scene)->update(p)); });
  if (!*done) return done->error();
  return scene;
}

namespace {

// A 32-bit key in the order of the values: the voxel's bits made monotonic (floats: sign flip).
template <typename T>
uint32_t orderKey(T v) {
  if constexpr (std::is_same_v<T, float>) {
    uint32_t b;
    std::memcpy(&b, &v, 4);
    return (b & 0x80000000u) ? ~b : b | 0x80000000u;
  } else if constexpr (std::is_signed_v<T>) {
    return uint32_t(int32_t(v) + 32768);
  } else {
    return uint32_t(v);
  }
}
template <typename T>
T fromOrderKey(uint32_t k) {
  if constexpr (std::is_same_v<T, float>) {
    const uint32_t b = (k & 0x80000000u) ? k & 0x7fffffffu : ~k;
    float v;
    std::memcpy(&v, &b, 4);
    return v;
  } else if constexpr (std::is_signed_v<T>) {
    return T(int32_t(k) - 32768);
  } else {
    return T(k);
  }
}

// The k-th smallest finite voxel (0-based) of each rank, exactly, without a copy of the volume:
// a radix select on the order key, high 16 bits then low 16 bits (two passes per rank).
template <typename T>
std::vector<double> kthValues(const Volume& v, const std::vector<uint64_t>& ranks) {
  const uint8_t* p = v.bytes().data();
  const int64_t n = v.geometry().voxelCount();
  auto key = [&](int64_t i, uint32_t& out) {
    T x;
    std::memcpy(&x, p + i * int64_t(sizeof(T)), sizeof(T));
    if constexpr (std::is_same_v<T, float>) {
      if (!std::isfinite(x)) return false;
    }
    out = orderKey(x);
    return true;
  };
  std::vector<double> out;
  std::vector<uint64_t> high(65536, 0), low(65536, 0);
  for (int64_t i = 0; i < n; ++i)
    if (uint32_t k; key(i, k)) ++high[k >> 16];
  for (uint64_t rank : ranks) {
    uint64_t below = 0;
    uint32_t h = 0;
    while (below + high[h] <= rank) below += high[h++];
    std::fill(low.begin(), low.end(), 0);
    for (int64_t i = 0; i < n; ++i)
      if (uint32_t k; key(i, k) && (k >> 16) == h) ++low[k & 0xffff];
    uint32_t l = 0;
    while (below + low[l] <= rank) below += low[l++];
    out.push_back(double(fromOrderKey<T>((h << 16) | l)));
  }
  return out;
}

// Exact percentiles over the finite voxels: the value of rank round(p/100 * (count - 1)).
std::vector<double> percentiles(const Volume& v, const std::vector<double>& ps) {
  const uint64_t finite = uint64_t(v.geometry().voxelCount() - v.nonFiniteCount());
  if (finite == 0) return std::vector<double>(ps.size(), 0.0);
  std::vector<uint64_t> ranks;
  for (double p : ps) ranks.push_back(std::min(finite - 1, uint64_t(std::llround(p / 100.0 * double(finite - 1)))));
  switch (v.type()) {
    case ScalarType::U8:
      return kthValues<uint8_t>(v, ranks);
    case ScalarType::I16:
      return kthValues<int16_t>(v, ranks);
    case ScalarType::U16:
      return kthValues<uint16_t>(v, ranks);
    case ScalarType::F32:
      break;
  }
  return kthValues<float>(v, ranks);
}

json cacheStatsJson(const CacheStats& st) {
  return {{"rays", st.rays},
          {"rays_hit", st.raysHit},
          {"samples_total", st.samplesTotal},
          {"samples_kept", st.samplesKept},
          {"samples_skipped", st.samplesTotal - st.samplesKept},
          {"runs", st.runs},
          {"encoded_bytes", st.encodedBytes},
          {"bytes_per_kept_sample", st.samplesKept ? double(st.encodedBytes) / double(st.samplesKept) : 0.0},
          {"raw3_bytes", st.raw3Bytes},
          {"ratio", st.ratio},
          {"kept_per_ray", {{"min", st.minKeptPerRay}, {"mean", st.meanKeptPerRay}, {"max", st.maxKeptPerRay}}},
          {"channels", st.channels}};
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

// A slightly different TF each repeat, so every timed composite really re-bakes its LUTs.
TransferFunction nudged(const TransferFunction& tf, int repeat) {
  TransferFunction out = tf;
  const float scale = 1.0f - 1e-3f * float(repeat + 1);
  for (OpacityPoint& p : out.opacity) p.opacity *= scale;
  return out;
}

}  // namespace

int runInfo(const CommonOptions& o) {
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  const Volume& v = *ls->volume;
  const VolumeGeometry& g = v.geometry();
  const std::vector<double> pct = percentiles(v, {1, 50, 99});
  const Histogram& h = v.histogram();
  const auto peak = std::max_element(h.counts.begin(), h.counts.end());
  const double binWidth = h.counts.empty() ? 0 : (h.maxValue - h.minValue) / double(h.counts.size());
  const double peakValue = h.counts.empty() ? 0 : h.minValue + (double(peak - h.counts.begin()) + 0.5) * binWidth;
  const double voxels = double(g.voxelCount());
  const glm::dmat4 affine = rasFromVoxelAffine(g);
  json affineRows = json::array();
  for (int r = 0; r < 4; ++r) affineRows.push_back({affine[0][r], affine[1][r], affine[2][r], affine[3][r]});
  const std::string codes = axisCodes(g);
  // A DICOM folder: every series in it, and which one was read.
  std::vector<DicomSeries> series;
  std::filesystem::path source = ls->session.dataset.source;
  if (source.is_relative() && !ls->sessionFile.empty()) source = ls->sessionFile.parent_path() / source;
  std::error_code ec;
  if (std::filesystem::is_directory(source, ec)) {
    Result<std::vector<DicomSeries>> listed = listDicomSeries(source);
    if (!listed) return fail(listed.error());
    series = std::move(listed).value();
  }
  const std::string readSeries = !ls->session.dataset.series.empty() ? ls->session.dataset.series
                                 : series.empty()                    ? std::string()
                                                                     : series.front().uid;
  // The fourth axis, and checksums of the values as read (after scaling), x fastest: "sum" and a
  // position-weighted sum (voxel index i + nx*(j + ny*k), weight (index mod 251) + 1), so that a
  // misordered axis or frame changes it. For comparing with other readers (tests/nibabel_corpus.py).
  const FrameAxis& frames = v.frames();
  double sum = 0, weighted = 0;
  for (int64_t i = 0; i < g.voxelCount(); ++i) {
    const double x = v.at(i);
    if (!std::isfinite(x)) continue;
    sum += x;
    weighted += x * double(i % 251 + 1);
  }
  const json framesJson = {{"count", frames.count},
                           {"spacing", frames.spacing},
                           {"units", frames.units},
                           {"read", frames.chosen == kFrameMip ? json("mip") : json(frames.chosen)}};
  if (o.json) {
    json j = {{"name", v.name()},
              {"source", ls->session.dataset.source},
              {"dims", {g.dims.x, g.dims.y, g.dims.z}},
              {"spacing", {g.spacingMm.x, g.spacingMm.y, g.spacingMm.z}},
              {"origin", {g.originMm.x, g.originMm.y, g.originMm.z}},
              {"affine_ras", affineRows},
              {"axcodes", codes},
              {"frame", worldFrameName(g.frame)},
              {"world", "RAS mm; voxel indices 0-based; affine_ras maps (i, j, k, 1) to (R, A, S, 1)"},
              {"type", scalarTypeName(v.type())},
              {"voxels", g.voxelCount()},
              {"bytes", v.bytes().size()},
              {"range", {v.minValue(), v.maxValue()}},
              {"nonfinite", v.nonFiniteCount()},
              {"frames", framesJson},
              {"checksum", {{"sum", sum}, {"weighted_sum", weighted}}},
              {"percentiles", {{"p1", pct[0]}, {"p50", pct[1]}, {"p99", pct[2]}}},
              {"histogram",
               {{"bins", h.counts.size()},
                {"peak_value", peakValue},
                {"peak_fraction", h.counts.empty() ? 0.0 : double(*peak) / voxels}}}};
    if (!series.empty()) {
      json list = json::array();
      for (const DicomSeries& d : series)
        list.push_back({{"uid", d.uid},
                        {"description", d.description},
                        {"modality", d.modality},
                        {"slices", d.slices},
                        {"dims", {d.dims.x, d.dims.y, d.dims.z}}});
      j["series"] = list;
      j["series_read"] = readSeries;
    }
    printJson(j);
    return kExitOk;
  }
  std::printf("name       %s\n", v.name().c_str());
  std::printf("source     %s\n", ls->session.dataset.source.c_str());
  std::printf("dims       %d x %d x %d (%lld voxels)\n", g.dims.x, g.dims.y, g.dims.z,
              static_cast<long long>(g.voxelCount()));
  std::printf("spacing    %s x %s x %s mm\n", numberText(g.spacingMm.x).c_str(), numberText(g.spacingMm.y).c_str(),
              numberText(g.spacingMm.z).c_str());
  const glm::dvec3 last = rasFromVoxel(g, glm::dvec3(g.dims - 1));
  std::printf("world      %s, frame %s; voxel (0,0,0) at RAS (%s, %s, %s) mm, voxel (%d,%d,%d) at (%s, %s, %s) mm\n",
              codes.c_str(), worldFrameName(g.frame), numberText(g.originMm.x).c_str(),
              numberText(g.originMm.y).c_str(), numberText(g.originMm.z).c_str(), g.dims.x - 1, g.dims.y - 1,
              g.dims.z - 1, numberText(last.x).c_str(), numberText(last.y).c_str(), numberText(last.z).c_str());
  if (frames.count > 1)
    std::printf(
        "frames     %d (4th axis, every %s %s); read %s\n", frames.count, numberText(frames.spacing).c_str(),
        frames.units.empty() ? "(units not given)" : frames.units.c_str(),
        frames.chosen == kFrameMip ? "their maximum (mip)" : ("frame " + std::to_string(frames.chosen)).c_str());
  std::printf("type       %s (%zu bytes)\n", scalarTypeName(v.type()), v.bytes().size());
  std::printf("range      [%s, %s]\n", numberText(v.minValue()).c_str(), numberText(v.maxValue()).c_str());
  std::printf("percentile p1 %s, p50 %s, p99 %s\n", numberText(pct[0]).c_str(), numberText(pct[1]).c_str(),
              numberText(pct[2]).c_str());
  if (!h.counts.empty())
    std::printf("histogram  %zu bins, peak at %s holds %s%% of voxels\n", h.counts.size(),
                numberText(peakValue).c_str(), fixedText(100.0 * double(*peak) / voxels, 1).c_str());
  std::printf("nonfinite  %lld\n", static_cast<long long>(v.nonFiniteCount()));
  if (!series.empty()) {
    std::printf("series     %zu in this folder (* = read; --series UID picks one)\n", series.size());
    for (const DicomSeries& d : series)
      std::printf("  %s %s  \"%s\"  %s  %d slices  %d x %d x %d\n", d.uid == readSeries ? "*" : " ", d.uid.c_str(),
                  d.description.c_str(), d.modality.empty() ? "?" : d.modality.c_str(), d.slices, d.dims.x, d.dims.y,
                  d.dims.z);
  }
  return kExitOk;
}

void addMaskSeedlings(LoadedSession& ls, const std::string& fromMask, const std::string& cutMask, int label) {
  namespace fs = std::filesystem;
  Session& s = ls.session;
  auto spec = [&](const std::string& file) {
    return SeedlingImport{fs::absolute(file).lexically_normal().string(), label};
  };
  if (!fromMask.empty()) {
    if (s.seedlings.empty()) s.seedlings.push_back(defaultSeedling(s, *ls.volume));
    s.seedlings[0].fromMask = spec(fromMask);
  }
  if (!cutMask.empty()) {
    Seedling cut = defaultSeedling(s, *ls.volume);
    const glm::dvec3 sp = ls.volume->spacingMm();
    cut.matte.mn = 1;
    cut.matte.mx = 0;
    cut.matte.coreMm = float(0.5 * glm::length(sp) + 1e-3);    // every point inside the set
    cut.matte.radiusMm = float(std::max({sp.x, sp.y, sp.z}));  // a one-voxel soft edge
    cut.matte.tintStrength = 0;
    cut.growth.maxVoxels = 1;  // the imported set only: it is already past the budget
    cut.fromMask = spec(cutMask);
    s.seedlings.push_back(cut);
  }
}

Status applyNamedView(Session& session, const std::string& name, const char* flag) {
  if (name.empty()) return okStatus();
  const std::optional<NamedView> v = namedView(name);
  if (!v) return Error{flag, name, std::string("not a named view; valid: ") + namedViewNames()};
  session.camera.azimuthDeg = v->azimuthDeg;
  session.camera.elevationDeg = v->elevationDeg;
  return okStatus();
}

int runRender(const CommonOptions& o, const RenderOptions& r) {
  // The output's format before any work: a bad extension costs no load and leaves no file.
  if (Result<ImageFormat> format = imageFormatFor(r.output); !format) return fail(format.error());
  Result<std::vector<NamedTransferFunction>> presets = readTfFlag(r.tf);
  if (!presets) return fail(presets.error());
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  usePresets(ls->session, *presets);
  if (Status st = applyNamedView(ls->session, r.view, "--view"); !st) return fail(st.error());
  addMaskSeedlings(*ls, "", r.cutMask, r.label);
  const ViewGeometry shownView(ls->session.camera, ls->volume->geometry());
  const MemoryStage stage("session", ls->session.memoryBudgetBytes);  // the budget an out-of-memory report names
  if (r.mip) ls->session.renderMode = RenderMode::Mip;
  const std::string source = ls->session.dataset.source;
  const RenderMode shownMode = ls->session.renderMode;
  const auto start = Clock::now();
  Image image;
  if (r.reference) {
    // The oracle: seeds and cut-aways, no cache, so no seedling distances.
    const Session& s = ls->session;
    const Sampler sampler(ls->volume, s.threads);
    const ViewGeometry view(s.camera, ls->volume->geometry());
    const MapSettings maps = seedMaps(s);
    const RenderMode mode = s.renderMode == RenderMode::Mip ? RenderMode::Mip : RenderMode::Composite;
    image = reference(sampler, view, s, maps, mode);
  } else {
    Result<std::unique_ptr<Scene>> scene = openScene(std::move(*ls), SceneOptions{.growable = false});
    if (!scene) return fail(scene.error());
    image = (*scene)->image();
  }
  const double ms = msSince(start);
  if (r.labels) drawOrientationLabels(image, orientationLabels(shownView), image.width > shownView.width() ? 2 : 1);
  Status written = writeImage(image, r.output);
  if (!written) return fail(written.error());
  if (o.json) {
    printJson({{"output", r.output},
               {"source", source},
               {"width", image.width},
               {"height", image.height},
               {"mode", renderModeName(shownMode)},
               {"renderer", r.reference ? "reference" : "cache+compositor"},
               {"ms", ms}});
    return kExitOk;
  }
  std::printf("%s: %dx%d, %s, %s ms\n", r.output.c_str(), image.width, image.height,
              r.reference ? "reference" : "cache + compositor", fixedText(ms, 1).c_str());
  return kExitOk;
}

Result<std::vector<NamedTransferFunction>> readTfFlag(const std::string& file) {
  if (file.empty()) return std::vector<NamedTransferFunction>{};
  return readParaViewPresets(file);
}

int runTfExport(const CommonOptions& o, const std::string& name, const std::string& output) {
  if (std::filesystem::path(output).extension() != ".json")
    return fail(Error{output, "", "a ParaView preset is a .json file; accepted: .json"});
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  const Session& s = ls->session;
  auto tf = s.transferFunctions.find(name);
  if (tf == s.transferFunctions.end()) {
    std::string known;
    for (const auto& [key, _] : s.transferFunctions) known += (known.empty() ? "" : ", ") + key;
    return fail(Error{o.input, "/transferFunctions/" + name, "no such transfer function (known: " + known + ")"});
  }
  if (Status st = writeParaViewPreset(name, tf->second, output); !st) return fail(st.error());
  if (o.json) {
    printJson({{"output", output}, {"name", name}, {"points", tf->second.opacity.size()}});
    return kExitOk;
  }
  std::printf("%s: preset \"%s\" (%zu opacity, %zu colour points)\n", output.c_str(), name.c_str(),
              tf->second.opacity.size(), tf->second.color.size());
  return kExitOk;
}

int runCacheStats(const CommonOptions& o) {
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  const MemoryStage stage("session", ls->session.memoryBudgetBytes);  // the budget an out-of-memory report names
  Result<std::unique_ptr<Scene>> scene = openScene(std::move(*ls), SceneOptions{.growable = false});
  if (!scene) return fail(scene.error());
  const Session& s = (*scene)->session();
  const double buildMs = (*scene)->timings().castMs;
  const CacheStats st = (*scene)->cache()->stats();
  if (o.json) {
    json j = cacheStatsJson(st);
    j["build_ms"] = buildMs;
    j["width"] = s.camera.width;
    j["height"] = s.camera.height;
    j["step_voxels"] = s.sampling.stepVoxels;
    printJson(j);
    return kExitOk;
  }
  const double total = std::max<double>(1, double(st.samplesTotal));
  std::printf("image      %dx%d, step %s voxels, %lld rays hit the box\n", s.camera.width, s.camera.height,
              numberText(s.sampling.stepVoxels).c_str(), static_cast<long long>(st.raysHit));
  std::printf("samples    %lld total, %lld kept (%.1f%%), %lld skipped\n", static_cast<long long>(st.samplesTotal),
              static_cast<long long>(st.samplesKept), 100.0 * double(st.samplesKept) / total,
              static_cast<long long>(st.samplesTotal - st.samplesKept));
  std::printf("runs       %lld\n", static_cast<long long>(st.runs));
  std::printf("kept/ray   min %d, mean %.1f, max %d\n", st.minKeptPerRay, st.meanKeptPerRay, st.maxKeptPerRay);
  std::printf("bytes      %llu encoded vs %llu raw (3 B/sample): ratio %.2f\n",
              static_cast<unsigned long long>(st.encodedBytes), static_cast<unsigned long long>(st.raw3Bytes),
              st.ratio);
  std::printf("per kept   %.2f B per stored sample, runs and ray records included\n",
              st.samplesKept ? double(st.encodedBytes) / double(st.samplesKept) : 0.0);
  std::printf("channels   %s\n", joined(st.channels).c_str());
  std::printf("build      %.1f ms\n", buildMs);
  return kExitOk;
}

int runSession(const CommonOptions& o, const std::string& output) {
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  if (output.empty()) {
    printJson(toJson(ls->session));
    return kExitOk;
  }
  Status saved = saveSession(ls->session, output);
  if (!saved) return fail(saved.error());
  return kExitOk;
}

int runBench(const CommonOptions& o, int repeats) {
  repeats = std::max(1, repeats);
  Result<LoadedSession> ls = openInput(o);
  if (!ls) return fail(ls.error());
  const MemoryStage stage("session", ls->session.memoryBudgetBytes);  // the budget an out-of-memory report names
  // What is timed is what a user waits for: the Scene the GUI and `render` open (its sampler,
  // then its cache with the channels the session uses), and its re-composite after a TF edit.
  std::unique_ptr<Scene> scene;
  std::vector<double> samplerRuns, castRuns;
  for (int r = 0; r < std::min(repeats, 3); ++r) {
    scene.reset();
    const auto start = Clock::now();
    Result<std::unique_ptr<Scene>> made = Scene::create(*ls, SceneOptions{.growable = false});
    if (!made) return fail(made.error());
    samplerRuns.push_back(msSince(start));
    scene = std::move(*made);
    Result<SceneWork> built = scene->update();
    if (!built) return fail(built.error());
    castRuns.push_back(scene->timings().castMs);
  }
  const double samplerMs = median(samplerRuns), castMs = median(castRuns);
  const Session& s = ls->session;

  // The measured TFs: the session's opaque and translucent ones and its active one. Switching to
  // one that needs another channel (the gradient) is a rebuild, done once before its timing.
  std::vector<std::string> measured;
  for (const char* name : {"opaque", "translucent"})
    if (s.transferFunctions.count(name)) measured.push_back(name);
  if (std::find(measured.begin(), measured.end(), s.activeTransferFunction) == measured.end())
    measured.push_back(s.activeTransferFunction);
  std::rotate(measured.begin(), std::find(measured.begin(), measured.end(), s.activeTransferFunction),
              measured.end());  // the active one first, on the cache just built
  std::map<std::string, double> recompositeMs;
  std::map<std::string, int64_t> visited;
  json loops = json::object();
  CacheStats st;
  for (const std::string& name : measured) {
    const TransferFunction& tf = s.transferFunctions.at(name);
    Session edit = scene->session();
    edit.activeTransferFunction = name;
    scene->edit(edit);
    if (Result<SceneWork> w = scene->update(); !w) return fail(w.error());
    if (name == s.activeTransferFunction) st = scene->cache()->stats();
    const Compositor counter(*scene->cache(), s.shading, scene->mapSettings());
    Image scratch;
    counter.compositeAll(scratch, s.threads);
    visited[name] = counter.lastSamplesVisited();
    loops[name] = compositorLoops(*scene->cache(), s.shading, scene->mapSettings(), s.threads, repeats);
    int repeat = 0;
    recompositeMs[name] = medianMs(repeats, [&] {
      edit.transferFunctions[name] = nudged(tf, ++repeat);
      scene->edit(edit);
      (void)scene->update();
    });
    edit.transferFunctions[name] = tf;
    scene->edit(edit);
    if (Result<SceneWork> w = scene->update(); !w) return fail(w.error());
  }
  Session back = scene->session();
  back.activeTransferFunction = s.activeTransferFunction;
  scene->edit(back);
  if (Result<SceneWork> w = scene->update(); !w) return fail(w.error());
  const Image& image = scene->image();
  const ViewGeometry view(s.camera, ls->volume->geometry());
  Image ref;
  const double referenceMs = medianMs(3, [&] {
    ref = renderReference(scene->sampler(), view, s.sampling, s.shading, seedMaps(s), RenderMode::Composite, s.threads);
  });
  const ImageDifference diff = compareImages(ref, image);
  const double activeMs = recompositeMs.at(s.activeTransferFunction);
  auto msOrNull = [&](const char* name) -> json {
    auto it = recompositeMs.find(name);
    return it == recompositeMs.end() ? json(nullptr) : json(it->second);
  };
  json nsPerVisited = json::object();  // wall time on the session's threads
  for (const auto& [name, n] : visited) nsPerVisited[name] = n > 0 ? recompositeMs.at(name) * 1e6 / double(n) : 0.0;
  json j = {{"source", s.dataset.source},
            {"width", s.camera.width},
            {"height", s.camera.height},
            {"step_voxels", s.sampling.stepVoxels},
            {"threads", effectiveThreads(s)},
            {"repeats", repeats},
            {"active_transfer_function", s.activeTransferFunction},
            {"sampler_ms", samplerMs},
            {"cache_build_ms", castMs},
            {"recomposite_ms", activeMs},
            {"recomposite_opaque_ms", msOrNull("opaque")},
            {"recomposite_translucent_ms", msOrNull("translucent")},
            {"reference_ms", referenceMs},
            {"visited_samples", visited},
            {"ns_per_visited_sample", nsPerVisited},
            {"compositor_loops", loops},
            {"speedup", activeMs > 0 ? referenceMs / activeMs : 0.0},
            {"cache_bytes", st.encodedBytes},
            {"raw3_bytes", st.raw3Bytes},
            {"ratio", st.ratio},
            {"samples_total", st.samplesTotal},
            {"samples_kept", st.samplesKept},
            {"channels", st.channels},
            {"cache_vs_reference",
             {{"rmse", diff.rmse},
              {"max_abs", diff.maxAbs},
              {"psnr_db", std::isfinite(diff.psnrDb) ? json(diff.psnrDb) : json("inf")}}}};
  if (o.json) {
    printJson(j);
    return kExitOk;
  }
  std::printf("%s, %dx%d, step %s, %d threads, medians of %d\n", s.dataset.source.c_str(), s.camera.width,
              s.camera.height, numberText(s.sampling.stepVoxels).c_str(), effectiveThreads(s), repeats);
  std::printf("sampler                 %9.2f ms\n", samplerMs);
  std::printf("cache build             %9.2f ms\n", castMs);
  for (const auto& [name, ms] : recompositeMs) std::printf("%-24s%9.2f ms\n", ("recomposite " + name).c_str(), ms);
  std::printf("reference               %9.2f ms (speedup %.1fx for \"%s\")\n", referenceMs,
              activeMs > 0 ? referenceMs / activeMs : 0.0, s.activeTransferFunction.c_str());
  std::printf("cache            %llu B (raw3 %llu B, ratio %.2f), %lld of %lld samples kept\n",
              static_cast<unsigned long long>(st.encodedBytes), static_cast<unsigned long long>(st.raw3Bytes), st.ratio,
              static_cast<long long>(st.samplesKept), static_cast<long long>(st.samplesTotal));
  std::printf("cache vs ref     rmse %.4f, max |d| %.4f, psnr %.1f dB\n", diff.rmse, diff.maxAbs, diff.psnrDb);
  return kExitOk;
}

}  // namespace seed::cli
