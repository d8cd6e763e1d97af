// SPDX-License-Identifier: MIT
// Datasets and defaults: what a volume, an alias or a session file opens as. The one place for
// defaults, so the GUI and the CLI open the same scene from the same argument.
#include "engine/scene/dataset.h"

#include <algorithm>
#include <cctype>

#include "engine/base/check.h"
#include "engine/scene/builtin_sessions.h"
#include "engine/scene/json_reader.h"
#include "engine/scene/session_json.h"

namespace seed {

using namespace detail;

namespace {

bool isJsonPath(const std::string& arg) {
  std::string ext = std::filesystem::path(arg).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".json";
}

bool isBuiltinSource(const std::string& s) { return s == "phantom" || s == "slab" || s == "sphere"; }

constexpr int kAnalyticSize = 64;

}  // namespace

Session defaultSessionFor(const Volume& volume, const std::string& source) {
  Session s;
  s.dataset.source = source;
  float lo = float(volume.minValue()), hi = float(volume.maxValue());
  if (!(hi > lo)) hi = lo + 1;
  if (source == "slab" || source == "sphere") {
    // Signed distances in mm: an opaque (or faint) medium inside, nothing beyond 1 mm outside.
    const float edge = std::min(1.0f, hi);
    auto medium = [&](float opacity) {
      TransferFunction tf;
      tf.opacity = {{lo, opacity}, {0.0f, opacity}, {edge, 0.0f}, {hi, 0.0f}};
      if (edge >= hi) tf.opacity.pop_back();
      tf.color = {{lo, glm::vec3(0.9f, 0.8f, 0.7f)}, {hi, glm::vec3(0.9f, 0.8f, 0.7f)}};
      return tf;
    };
    s.transferFunctions["opaque"] = medium(1.0f);
    s.transferFunctions["translucent"] = medium(0.05f);
    s.sampling.transparent = {edge < hi, edge, hi};
  } else {
    const std::string preset = source == "phantom" ? "mra-vessels" : "mri-brain";
    TransferFunction opaque, translucent;
    const bool found = presetTransferFunction(preset, lo, hi, opaque) &&
                       presetTransferFunction(preset + "-translucent", lo, hi, translucent);
    SEED_CHECK(found);
    s.transferFunctions["opaque"] = opaque;
    s.transferFunctions["translucent"] = translucent;
    s.sampling.transparent = {true, lo, lo + 0.15f * (hi - lo)};
  }
  s.activeTransferFunction = "opaque";
  s.camera = CameraPose{};
  s.camera.width = s.camera.height = 512;
  s.camera.projection = Projection::Orthographic;
  // The Pareto choices of docs/accuracy.md for the built-in scenes. A volume opened without a
  // session gets ch2's (a whole-head 1 mm MRI): the 1-voxel step keeps its translucent
  // re-composite within 30 frames/s, and early termination at 0.999 is invisible on every volume
  // measured.
  const bool slab = source == "slab", sphere = source == "sphere", phantom = source == "phantom";
  s.sampling.stepVoxels = slab ? 2.0f : phantom ? 0.25f : 1.0f;
  s.sampling.earlyTermination = slab || sphere || phantom ? 0.99f : 0.999f;
  s.shading = Shading{};  // one headlight
  s.seedlings.push_back(defaultSeedling(s, volume));
  return s;
}

Seedling defaultSeedling(const Session& session, const Volume& volume) {
  Seedling sl;
  sl.growth.seedVoxel = volume.dims() / 2;
  sl.growth.material.source = MaterialSource::OpacityMap;
  sl.growth.material.opacityMap = session.activeTf();
  sl.growth.eligibility = 0.5f;
  sl.matte.tintStrength = 0.6f;
  return sl;
}

const std::string& builtinPhantomSessionText() {
  static const std::string text = kBuiltinPhantomSession;
  return text;
}

namespace {

// The ReadOptions for a DICOM folder: the series asked for, else the largest, named in `notices`
// when there are several to choose from.
Result<ReadOptions> seriesOptions(const DatasetSpec& spec, const std::filesystem::path& dir, ReadOptions options,
                                  std::vector<std::string>* notices) {
  if (!spec.series.empty()) {
    options.dicomSeries = spec.series;
    return options;
  }
  Result<std::vector<DicomSeries>> all = listDicomSeries(dir, options);
  if (!all) return all.error();
  if (all->size() < 2) return options;
  const DicomSeries& d = all->front();
  options.dicomSeries = d.uid;
  if (notices)
    notices->push_back(dir.string() + ": " + std::to_string(all->size()) + " DICOM series; reading the largest, " +
                       d.uid + " (\"" + d.description + "\", " + (d.modality.empty() ? "?" : d.modality) + ", " +
                       std::to_string(d.slices) +
                       " slices); --series UID or /dataset/series picks another "
                       "(seedlings-cli info " +
                       dir.string() + " lists them)");
  return options;
}

}  // namespace

Result<std::shared_ptr<const Volume>> loadDataset(const DatasetSpec& spec, const std::filesystem::path& baseDir,
                                                  const ReadOptions& options, std::vector<std::string>* notices) {
  try {
    if (spec.source == "phantom")
      return std::shared_ptr<const Volume>(std::make_shared<Volume>(makeVesselPhantom(spec.phantom).volume));
    if (spec.source == "slab")
      return std::shared_ptr<const Volume>(
          std::make_shared<Volume>(makeSlabVolume(glm::ivec3(kAnalyticSize), glm::dvec3(1.0), 10.0f)));
    if (spec.source == "sphere")
      return std::shared_ptr<const Volume>(
          std::make_shared<Volume>(makeSphereVolume(glm::ivec3(kAnalyticSize), glm::dvec3(1.0), 20.0f)));
    std::filesystem::path file = resolveAlias(spec.source);
    if (file.empty()) {
      file = spec.source;
      if (file.is_relative()) file = baseDir / file;
    }
    std::error_code ec;
    ReadOptions framed = options;
    framed.frame = spec.frame;
    if (!spec.raw && std::filesystem::is_directory(file, ec)) {
      Result<ReadOptions> dicom = seriesOptions(spec, file, framed, notices);
      if (!dicom) return dicom.error();
      Result<Volume> v = readVolume(file, *dicom);
      if (!v) return v.error();
      return std::shared_ptr<const Volume>(std::make_shared<Volume>(std::move(v).value()));
    }
    const bool dicomDir = detail::isDicomDir(file);
    if (!spec.series.empty() && !dicomDir)
      return Error{spec.source, "series", "only a DICOM folder or DICOMDIR has series; this is a file"};
    if (dicomDir) framed.dicomSeries = spec.series;
    if (spec.raw && spec.frame != 0) return Error{spec.source, "frame", "a raw volume has one frame"};
    Result<Volume> v = spec.raw ? readRawVolume(file, *spec.raw, framed) : readVolume(file, framed);
    if (!v) return v.error();
    if (notices && !spec.raw && detail::lowerExtension(file) == ".dcm")
      notices->push_back(file.string() + ": one DICOM file; " +
                         (v->dims().z > 1 ? "read the series that holds it from its folder (" +
                                                std::to_string(v->dims().z) + " slices)"
                                          : std::string("no other slice of its series in its folder: read it alone")));
    if (notices && v->frames().count > 1)
      notices->push_back(file.string() + ": " + std::to_string(v->frames().count) + " frames; read " +
                         (v->frames().chosen == kFrameMip ? std::string("their maximum (time MIP)")
                                                          : "frame " + std::to_string(v->frames().chosen)) +
                         "; --frame N|mip or /dataset/frame picks another");
    return std::shared_ptr<const Volume>(std::make_shared<Volume>(std::move(v).value()));
  } catch (const std::bad_alloc&) {
    return Error{spec.source, "", "out of memory while loading the volume"};
  }
}

Result<LoadedSession> openSessionOrVolume(const std::string& arg, const std::vector<std::string>& overrides) {
  namespace fs = std::filesystem;
  LoadedSession out;
  if (isJsonPath(arg)) {
    Result<json> j = readJsonFile(arg);
    if (!j) return j.error();
    for (const std::string& o : overrides) {
      Status st = applyOverride(*j, o);
      if (!st) return st.error();
    }
    Result<Session> s = sessionFromJson(*j, arg, false);
    if (!s) return s.error();
    out.session = std::move(s).value();
    out.sessionFile = arg;
    auto volume = loadDataset(out.session.dataset, fs::path(arg).parent_path(),
                              ReadOptions{out.session.memoryBudgetBytes}, &out.notices);
    if (!volume) return volume.error();
    out.volume = std::move(volume).value();
    if (Status st = resolveRasPositions(out.session, out.volume->geometry(), arg); !st) return st.error();
    if (out.session.transferFunctions.empty()) {
      out.session.transferFunctions = defaultSessionFor(*out.volume, out.session.dataset.source).transferFunctions;
      if (!out.session.transferFunctions.count(out.session.activeTransferFunction))
        return Error{
            arg, "/activeTransferFunction",
            "no transfer function named \"" + out.session.activeTransferFunction + "\" (have: opaque, translucent)"};
    }
    return out;
  }

  if (arg == "phantom") {
    // The alias is the shipped session, so `grow phantom` grows what the session file grows.
    json j = json::parse(builtinPhantomSessionText());
    for (const std::string& o : overrides)
      if (Status st = applyOverride(j, o); !st) return st.error();
    Result<Session> s = sessionFromJson(j, "phantom");
    if (!s) return s.error();
    out.session = std::move(s).value();
    auto volume = loadDataset(out.session.dataset, fs::current_path(), ReadOptions{out.session.memoryBudgetBytes});
    if (!volume) return volume.error();
    out.volume = std::move(volume).value();
    if (Status st = resolveRasPositions(out.session, out.volume->geometry(), arg); !st) return st.error();
    return out;
  }
  DatasetSpec spec;
  if (isBuiltinSource(arg) || !resolveAlias(arg).empty()) {
    spec.source = arg;
  } else {
    std::error_code ec;
    fs::path abs = fs::absolute(arg, ec);
    spec.source = (ec ? fs::path(arg) : abs.lexically_normal()).string();
  }
  // A series chosen by override is read at once (not the default first, then again).
  for (const std::string& o : overrides)
    if (o.rfind("/dataset/series=", 0) == 0) {
      json value = json::parse(o.substr(16), nullptr, false);
      spec.series = value.is_string() ? value.get<std::string>() : o.substr(16);
    }
  // So is a frame (a bad one is reported when the overrides are read as a session).
  for (const std::string& o : overrides)
    if (o.rfind("/dataset/frame=", 0) == 0) {
      json value = json::parse(o.substr(15), nullptr, false);
      if (value.is_string() && value.get<std::string>() == "mip") spec.frame = kFrameMip;
      if (value.is_number_integer() && value.get<int64_t>() >= 0 && value.get<int64_t>() <= (int64_t(1) << 30))
        spec.frame = int(value.get<int64_t>());
    }
  auto volume = loadDataset(spec, fs::current_path(), ReadOptions{}, &out.notices);
  if (!volume) return volume.error();
  out.volume = std::move(volume).value();
  out.session = defaultSessionFor(*out.volume, spec.source);
  out.session.dataset.series = spec.series;
  out.session.dataset.frame = spec.frame;
  if (!overrides.empty()) {
    json j = toJson(out.session);
    for (const std::string& o : overrides) {
      Status st = applyOverride(j, o);
      if (!st) return st.error();
    }
    Result<Session> s = sessionFromJson(j, arg);
    if (!s) return s.error();
    out.session = std::move(s).value();
    if (!(out.session.dataset == spec) || out.session.memoryBudgetBytes != Session{}.memoryBudgetBytes) {
      out.notices.clear();
      auto again = loadDataset(out.session.dataset, fs::current_path(), ReadOptions{out.session.memoryBudgetBytes},
                               &out.notices);
      if (!again) return again.error();
      out.volume = std::move(again).value();
    }
    if (Status st = resolveRasPositions(out.session, out.volume->geometry(), arg); !st) return st.error();
  }
  return out;
}

}  // namespace seed
