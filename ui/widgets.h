// SPDX-License-Identifier: MIT
#pragma once
// Small reusable widgets of the workbench: column splitters, the active-TF combo, the picker's
// slider row, and label columns sized to their text (so labels are never cut at the panel's
// width). Each edits app-owned values in place and returns true when it changed them.
#include <initializer_list>
#include <map>
#include <string>

#include <imgui.h>

#include "engine/render/isosurface.h"
#include "engine/render/transfer_function.h"

namespace seed::ui {

// A vertical splitter between two columns, `height` px tall: dragging changes `width` by the
// mouse's x motion times `sign` (+1: the column left of it grows), kept in [lo, hi].
bool splitter(const char* id, float height, float& width, float sign, float lo, float hi);
// The same between two stacked rows, `width` px wide: dragging changes `height` (down grows it).
bool splitterRow(const char* id, float width, float& height, float lo, float hi);

// Combo over the session's named transfer functions; sets `active` to the chosen name.
bool chooseTransferFunction(const char* id, const std::map<std::string, TransferFunction>& tfs, std::string& active);

// The picker's row: isosurface value in [valueLo, valueHi], mesh resolution and slice depth in
// [0, 1], sharing `width` px so every label stays whole. isoChanged is set when the mesh must be
// re-extracted.
bool editPickerControls(const char* id, float width, IsosurfaceSettings& iso, float valueLo, float valueHi,
                        float& sliceDepth, bool& isoChanged);

// Pushes an item width that leaves room for the widest of `labels` right of the widget
// (ImGui draws labels there); pair with ImGui::PopItemWidth().
void pushLabelColumn(std::initializer_list<const char*> labels);
// The same width (negative: room kept right of the widget) for ImGui::SetNextItemWidth.
float labelColumnWidth(std::initializer_list<const char*> labels);

// A path as the workbench shows it: relative ("./growth.mp4") when it lies in the folder the
// workbench runs in, "~/..." under $HOME, else absolute; made absolute first. Text only: files
// are always opened by their full path.
std::string displayPath(const std::string& path);

}  // namespace seed::ui
