// SPDX-License-Identifier: MIT
#pragma once
// ParaView transfer-function presets: the JSON that ParaView's "Choose Preset > Export" writes
// and "Import" reads, a list of objects {"Name", "ColorSpace", "RGBPoints": [x, r, g, b, ...],
// "Points": [x, opacity, midpoint, sharpness, ...]}. x values are data values, opacity is per
// unit distance as in Seedlings (one voxel: see docs/user-guide.md, "ParaView presets").
#include <filesystem>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/render/transfer_function.h"
#include "engine/scene/session.h"

namespace seed {

struct NamedTransferFunction {
  std::string name;
  TransferFunction tf;
  bool operator==(const NamedTransferFunction&) const = default;
};

// Every preset in `file`, in file order. ParaView's piecewise-function semantics are applied
// exactly: a midpoint m moves the segment's half-way value to x0 + m (x1 - x0) (an extra point),
// sharpness < 0.01 is linear and > 0.99 a step at the midpoint; sharpness in between, colour
// spaces other than "RGB", indexed colours, unknown fields, NaN, unsorted x and empty lists are
// refused as Error{file, "/0/Points/5", reason}. Reads through the house JSON limits.
Result<std::vector<NamedTransferFunction>> readParaViewPresets(const std::filesystem::path& file);
// The same from JSON text; `file` only labels errors.
Result<std::vector<NamedTransferFunction>> paraViewPresetsFromText(const std::string& text, const std::string& file);

// A preset file holding `tf` as `name`: "RGB" colour space, midpoints 0.5 and sharpness 0, so
// reading it back gives `tf` exactly (an empty colour list is written as white, an empty opacity
// list as 0, which render the same). Error for a gradient-opacity TF (presets have no field for it).
Result<std::string> paraViewPresetText(const std::string& name, const TransferFunction& tf);
// paraViewPresetText written atomically (engine/base/atomic_file.h).
Status writeParaViewPreset(const std::string& name, const TransferFunction& tf, const std::filesystem::path& file);

// Adds (or replaces) each preset under its Name and makes the first one active.
void usePresets(Session& session, const std::vector<NamedTransferFunction>& presets);

}  // namespace seed
