// SPDX-License-Identifier: MIT
#pragma once
// Transfer-function editor: opacity curve (coloured by the colour map) over the data histogram,
// add (click), drag, delete (right click or Delete) control points, numeric entry, presets, and
// the a-priori transparent range. Edits the engine's TransferFunction in place.
#include <string>

#include <imgui.h>

#include "engine/io/volume.h"
#include "engine/render/render_settings.h"
#include "engine/render/transfer_function.h"

namespace seed::ui {

// Editor state that is not part of the TF. The canvas rectangle and value range are written by
// each draw so hit tests (and tests) can map values to pixels.
struct TfEditorState {
  bool logOpacity = false;  // opacity axis log10 over [kMinLogOpacity, 1]: fine control near 0
  bool logHistogram = true;
  int selected = -1;  // index into tf.opacity
  int dragging = -1;
  ImVec2 canvasMin{0, 0}, canvasMax{0, 0};
  float valueLo = 0, valueHi = 1;
};
constexpr float kMinLogOpacity = 1e-4f;

// Screen position of (value, opacity) on the last drawn canvas, and back.
ImVec2 tfCanvasPos(const TfEditorState& state, float value, float opacity);
void tfCanvasValue(const TfEditorState& state, ImVec2 pos, float& value, float& opacity);

// Draws the editor (canvas height `canvasHeight` px) for values in the histogram's range.
// Returns true if `tf` changed this frame.
bool editTransferFunction(const char* id, TransferFunction& tf, const Histogram& hist, TfEditorState& state,
                          float canvasHeight = 150.0f);

// Preset combo; on choice replaces `tf` by the preset spanning [lo, hi]. True if replaced.
bool chooseTfPreset(const char* id, TransferFunction& tf, float lo, float hi);

// ParaView preset files (engine/scene/tf_preset.h): a path field with import and export buttons.
// The panel only reports the request; the app reads or writes the file and sets `status`.
struct TfPresetFileState {
  std::string path = "preset.json";
  std::string status;  // the last import/export result, shown under the buttons
};
enum class TfPresetAction { None, Import, Export };
TfPresetAction editTfPresetFile(const char* id, TfPresetFileState& state);

// Transparent range (values never stored in the cache): editing it invalidates the cache.
bool editTransparentRange(const char* id, TransparentRange& range, float lo, float hi);

}  // namespace seed::ui
