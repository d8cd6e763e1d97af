// SPDX-License-Identifier: MIT
// The TF panel's ParaView preset import and export (the file work the panel only asks for).
#include <filesystem>

#include "app/gui_app.h"
#include "engine/scene/tf_preset.h"
#include "ui/widgets.h"

namespace seed::gui {

bool GuiApp::tfPreset(ui::TfPresetAction action) {
  ui::TfPresetFileState& f = tfPresetFile_;
  std::error_code ec;
  const std::string shown = ui::displayPath(f.path);
  switch (action) {
    case ui::TfPresetAction::None:
      return true;
    case ui::TfPresetAction::Import: {
      Result<std::vector<NamedTransferFunction>> presets = readParaViewPresets(f.path);
      if (!presets) {
        f.status = "import failed: " + presets.error().message();
        return false;
      }
      usePresets(edit_, *presets);  // posted with the next request like any TF edit
      tfState_.selected = tfState_.dragging = -1;
      f.status = "imported \"" + presets->front().name + "\"" +
                 (presets->size() > 1 ? " and " + std::to_string(presets->size() - 1) + " more" : "") + " from " +
                 shown;
      return true;
    }
    case ui::TfPresetAction::Export: {
      Status st = writeParaViewPreset(edit_.activeTransferFunction, edit_.activeTf(), f.path);
      f.status = st ? "exported \"" + edit_.activeTransferFunction + "\" to " + shown
                    : "export failed: " + st.error().message();
      return st.ok();
    }
  }
  return false;
}

}  // namespace seed::gui
