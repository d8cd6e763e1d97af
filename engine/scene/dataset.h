// SPDX-License-Identifier: MIT
#pragma once
// What an argument opens: SESSION.json, a volume file or folder, a Debian-packaged alias ("ch2",
// "brainsmall") or a built-in scene ("phantom" is the shipped assets/sessions/phantom.json,
// compiled in; "slab", "sphere"). The one place for defaults, so the GUI and every CLI command
// open the same scene from the same argument.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/scene/session.h"

namespace seed {

// A session with defaults suited to `volume`: TF presets "opaque" and "translucent" scaled to
// its value range, a transparent range below the background level, a camera framing it, and
// one ungrown default seedling (defaultSeedling).
Session defaultSessionFor(const Volume& volume, const std::string& source);
// The seedling a volume gets when its session has none: at the volume's centre (voxel index,
// 0-based), classified by the active opacity map, eligibility 0.5, tinted.
Seedling defaultSeedling(const Session& session, const Volume& volume);

// `baseDir` resolves relative dataset paths. A DICOM folder reads spec.series, else its largest
// series; when it holds several, `notices` (if given) gets a line naming the one read.
Result<std::shared_ptr<const Volume>> loadDataset(const DatasetSpec& spec, const std::filesystem::path& baseDir,
                                                  const ReadOptions& options = {},
                                                  std::vector<std::string>* notices = nullptr);
// SESSION.json, a volume path, or an alias/built-in name: what every CLI command and the GUI
// accept. `overrides` ("/json/pointer=VALUE") are applied to the session JSON first.
Result<LoadedSession> openSessionOrVolume(const std::string& arg, const std::vector<std::string>& overrides = {});

// The shipped phantom session (assets/sessions/phantom.json, compiled in).
const std::string& builtinPhantomSessionText();

}  // namespace seed
