// SPDX-License-Identifier: MIT
#pragma once
// The slice views' window/level row: a preset combo and the window and level in value units
// (the engine's WindowLevel, engine/render/window_level.h); the right-drag on a view edits the
// same value (app/gui_slices.cpp).
#include <vector>

#include "engine/render/window_level.h"

namespace seed::ui {

// Within `width` px: "W/L" preset combo (choosing one sets `wl` to it), then "window" and
// "level" drags (valueRange / 400 per pixel; the window stays >= kMinWindowFraction *
// valueRange). Returns true when `wl` changed.
bool editWindowLevel(const char* id, WindowLevel& wl, const std::vector<NamedWindow>& presets, double valueRange,
                     float width);

}  // namespace seed::ui
