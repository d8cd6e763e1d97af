// SPDX-License-Identifier: MIT
#pragma once
// Sessions: everything on screen, as JSON files that round-trip exactly (a saved session loads
// to an equal Session); a bad field is reported with its JSON pointer. The GUI and the CLI read
// and write the same files. The JSON binding is engine/scene/session_json.h; datasets and
// defaults are engine/scene/dataset.h.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/grow/growth.h"
#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/render/camera.h"
#include "engine/render/matte.h"
#include "engine/render/render_settings.h"
#include "engine/render/transfer_function.h"
#include "engine/render/window_level.h"

namespace seed {

struct DatasetSpec {
  // "phantom" (the vessel phantom), "slab", "sphere", an alias ("ch2", "brainsmall") or a path
  // (relative paths resolve against the session file's folder).
  std::string source = "phantom";
  VesselPhantomParams phantom;  // for "phantom"
  std::optional<RawSpec> raw;   // for headerless raw files
  // A DICOM folder's series (its UID as `seedlings-cli info DIR` lists it); empty = the largest.
  std::string series;
  // A 4-D file's frame (0-based), or kFrameMip (JSON "mip"): the maximum over all frames.
  int frame = 0;
  bool operator==(const DatasetSpec&) const = default;
};

// The schema written by this build. Files without "schemaVersion" are version 1 (before render
// modes and seedling timelines) and load unchanged; a newer version is refused.
inline constexpr int kSessionSchemaVersion = 2;

struct Session {
  DatasetSpec dataset;
  CameraPose camera;
  Sampling sampling;
  Shading shading;
  std::map<std::string, TransferFunction> transferFunctions;  // by name; at least one
  std::string activeTransferFunction = "opaque";              // a key of transferFunctions
  std::vector<Seed> seeds;
  // Grown seedlings, each with its own distance channel in the cache. JSON "seedlingCache":
  // {"maxDistanceMm"} is that channel's quantization range (CacheChannels::maxDistanceMm): matte
  // radii up to it need no cache rebuild.
  std::vector<Seedling> seedlings;
  float seedlingMaxDistanceMm = 12.0f;            // > 0
  RenderMode renderMode = RenderMode::Composite;  // JSON "renderMode": composite, mip, side-by-side
  // The slice views' and picker slice's grey mapping (value units); absent: the volume's 1-99%
  // percentiles at load (autoWindow). Never changes the rendering.
  std::optional<WindowLevel> sliceWindow;
  uint64_t memoryBudgetBytes = 4ull << 30;  // volume and cache budgets
  int threads = 0;                          // 0 = all cores
  bool operator==(const Session&) const = default;

  const TransferFunction& activeTf() const;  // SEED_CHECKs that the key exists
};

Result<Session> loadSession(const std::filesystem::path& file);
// Written atomically (a temporary file renamed over `file`); the earlier file survives a failure.
Status saveSession(const Session& session, const std::filesystem::path& file);
std::string sessionText(const Session& session);  // what saveSession writes

// Turns the session's RAS positions ("positionRas" of seeds, "seedRas" of seedlings' growth and
// their history) into voxel indices of `geometry` and clears them: a matte seed keeps its
// continuous position, a growth seed is rounded to the nearest voxel and must lie inside the grid
// (an Error naming `file` and the field otherwise). openSessionOrVolume calls it after loading.
Status resolveRasPositions(Session& session, const VolumeGeometry& geometry, const std::string& file);

// A loaded session with its volume.
struct LoadedSession {
  Session session;
  std::shared_ptr<const Volume> volume;
  std::filesystem::path sessionFile;  // empty when opened from a volume path or alias
  // What the user should be told while it opened, one line each ("DIR: 3 DICOM series; reading
  // the largest: ..."): the CLI prints them to stderr, the GUI in its status line.
  std::vector<std::string> notices;
};

}  // namespace seed
