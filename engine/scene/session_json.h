// SPDX-License-Identifier: MIT
#pragma once
// The session schema as nlohmann::json values, for code that edits session JSON (overrides,
// tuning grids, the GUI script). Everything else uses engine/scene/session.h.
#include <string>

#include <nlohmann/json.hpp>

#include "engine/scene/session.h"

namespace seed {

nlohmann::json toJson(const Session& session);
// `file` only labels errors. Missing fields take defaults; unknown fields are errors (typos).
// requireTf false lets openSessionOrVolume fill transfer functions from the volume's presets.
Result<Session> sessionFromJson(const nlohmann::json& j, const std::string& file = "", bool requireTf = true);
// One seedling as in a session's "seedlings" array; `pointer` prefixes error fields.
nlohmann::json toJson(const Seedling& seedling);
Result<Seedling> seedlingFromJson(const nlohmann::json& j, const std::string& file = "",
                                  const std::string& pointer = "");

// Applies "--set /json/pointer=VALUE" (VALUE is JSON; a bare word is taken as a string) to a
// session's JSON before it is parsed.
Status applyOverride(nlohmann::json& sessionJson, const std::string& assignment);

}  // namespace seed
