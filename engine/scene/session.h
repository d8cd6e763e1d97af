// SPDX-License-Identifier: MIT
#pragma once
// Sessions: everything needed to reproduce a view, as JSON (nlohmann-json). Round-trips exactly
// (toJson(fromJson(j)) == j for a saved session); a bad field is reported with its JSON pointer.
// The GUI and the CLI read and write the same files.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/base/result.h"
#include "engine/grow/growth.h"
#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/render/camera.h"
#include "engine/render/matte.h"
#include "engine/render/render_settings.h"
#include "engine/render/transfer_function.h"

namespace seed {

struct DatasetSpec {
  // "phantom" (the vessel phantom), "slab", "sphere", an alias ("ch2", "brainsmall") or a path
  // (relative paths resolve against the session file's folder).
  std::string source = "phantom";
  VesselPhantomParams phantom;  // for "phantom"
  std::optional<RawSpec> raw;   // for headerless raw files
  bool operator==(const DatasetSpec&) const = default;
};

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
  float seedlingMaxDistanceMm = 12.0f;      // > 0
  uint64_t memoryBudgetBytes = 4ull << 30;  // volume and cache budgets
  int threads = 0;                          // 0 = all cores
  bool operator==(const Session&) const = default;

  const TransferFunction& activeTf() const;  // SEED_CHECKs that the key exists
};

nlohmann::json toJson(const Session& session);
// One seedling as in a session's "seedlings" array; `pointer` prefixes error fields.
nlohmann::json toJson(const Seedling& seedling);
Result<Seedling> seedlingFromJson(const nlohmann::json& j, const std::string& file = "",
                                  const std::string& pointer = "");
// `file` only labels errors. Missing fields take defaults; unknown fields are errors (typos).
Result<Session> sessionFromJson(const nlohmann::json& j, const std::string& file = "");
Result<Session> loadSession(const std::filesystem::path& file);
Status saveSession(const Session& session, const std::filesystem::path& file);  // tmp + rename

// Applies "--set /json/pointer=VALUE" overrides (VALUE is JSON; a bare word is taken as a
// string) to a session's JSON before it is parsed.
Status applyOverride(nlohmann::json& sessionJson, const std::string& assignment);

// A session with defaults suited to `volume`: TF presets "opaque" and "translucent" scaled to its
// value range, a transparent range below the background level, a camera framing it.
Session defaultSessionFor(const Volume& volume, const std::string& source);

// A loaded session with its volume. `baseDir` resolves relative dataset paths.
struct LoadedSession {
  Session session;
  std::shared_ptr<const Volume> volume;
  std::filesystem::path sessionFile;  // empty when opened from a volume path or alias
};
Result<std::shared_ptr<const Volume>> loadDataset(const DatasetSpec& spec, const std::filesystem::path& baseDir,
                                                  const ReadOptions& options = {});
// SESSION.json, a volume path, or an alias/phantom name: what every CLI command and the GUI
// accept. `overrides` are applied to the session JSON first.
Result<LoadedSession> openSessionOrVolume(const std::string& arg, const std::vector<std::string>& overrides = {});

}  // namespace seed
