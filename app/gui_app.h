// SPDX-License-Identifier: MIT
#pragma once
// The workbench window's contents: a tiled layout (left panels | picker and live image, side by
// side or stacked, whichever shows them larger | right panels; the panels dock, app/gui_dock.cpp)
// with draggable splitters, the View menu, confirmations (quit with unsaved changes, overwriting
// a recording), and the scripted-actions runner used by tests and --bench-ui (app/gui_script.cpp). GUI thread only;
// all engine work goes through the Workbench's worker.
#include <array>
#include <chrono>
#include <cstdio>
#include <deque>
#include <filesystem>
#include <future>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <imgui.h>

#include "app/gui_gl.h"
#include "app/gui_picker.h"
#include "app/gui_script.h"
#include "app/gui_slices.h"
#include "app/workbench.h"
#include "engine/scene/edit_history.h"
#include "ui/dock_layout.h"
#include "ui/file_browser.h"
#include "ui/matte_panel.h"
#include "ui/playback_panel.h"
#include "ui/priority_panel.h"
#include "ui/recent_files.h"
#include "ui/seedling_list_panel.h"
#include "ui/session_panel.h"
#include "ui/stats_panel.h"
#include "ui/transfer_function_panel.h"

namespace seed::gui {

// Panels in the left and right columns, then the slice views (a strip beside or below the
// picker and the live image, app/gui_views.cpp); the View menu shows and hides each.
enum Panel {
  kSessionPanel,
  kTfPanel,
  kMattePanel,
  kPriorityPanel,
  kPlaybackPanel,
  kStatsPanel,
  kSlicesPanel,
  kPanelCount
};

Panel panelNamed(const std::string& name);  // kPanelCount when no panel has that title
ui::DockLayout defaultDock();               // Session, TF, Matte left; Priority, playback, statistics right

// Kept between runs in <config>/layout.json (app/gui_dock.cpp). slicesFraction: the slice
// strip's share of the centre. show: every panel's View menu tick; for the docked panels (all
// but the slice views) a mirror of dock, which owns their place and visibility.
struct Layout {
  float leftWidth = 400, rightWidth = 360, pickerFraction = 0.5f, slicesFraction = 0.4f;
  std::array<bool, kPanelCount> show{true, true, true, true, true, true, true};
  ui::DockLayout dock = defaultDock();
};
std::filesystem::path configDir();  // $SEEDLINGS_CONFIG_DIR, else $XDG_CONFIG_HOME or ~/.config /seedlings
// Defaults for what is missing or broken (the whole file when it is not JSON; a bad panel list
// part by part, ui::dockFromJson); a file from before docking keeps its "show" ticks.
Layout loadLayout(const std::filesystem::path& file);
void saveLayout(const Layout& layout, const std::filesystem::path& file);
// Whether `a` and `b` differ by more than rounding (sizes by half a pixel).
bool layoutChanged(const Layout& a, const Layout& b);

// How the live image is magnified to fit its panel.
enum class LiveFilter { Linear, Nearest };

class GuiApp {
 public:
  GuiApp(std::unique_ptr<Workbench> workbench, Layout layout);
  // Opens a session or volume on a loader thread; on success the workbench is replaced, on
  // error the status line says why and the current session stays.
  void open(const std::string& path);
  // Another frame of the 4-D dataset (the frame slider, script "frame"): re-read off the GUI thread.
  void openFrame(int frame);
  ~GuiApp();
  GuiApp(const GuiApp&) = delete;
  void setScript(std::vector<ScriptLine> script, bool bench);
  // Per frame, in this order: injectInput (after the backend's NewFrame, before ImGui's),
  // draw (between NewFrame and Render), afterRender (after the draw data is rendered).
  void injectInput();
  void draw();
  void afterRender(int framebufferWidth, int framebufferHeight);
  // The window's close button or File > Quit: asks first when the session has unsaved changes.
  void requestQuit();
  // Ctrl+O (key 'o'), Ctrl+S ('s'), Ctrl+Shift+S ('S'), as pressed (app/gui_main.cpp's key
  // callback): open, save, save as; ignored while typing or while a dialog is up.
  void shortcutFile(char key);
  // Ctrl+Z (redo false), Ctrl+Shift+Z or Ctrl+Y (redo true), as pressed (app/gui_main.cpp
  // catches them in GLFW's key callback); ignored while a text field has the keyboard.
  void shortcutUndo(bool redo);
  // Test hooks: every few frames the item record (ui/item_record.h) is written to `dumpFile`;
  // each frame's time in ms is appended to `frameLog`, one line per frame.
  void setDumpFiles(const std::filesystem::path& dumpFile, const std::filesystem::path& frameLog);
  // Paths dropped on the window (GLFW's drop callback in app/gui_main.cpp; the script's "drop"):
  // the first opens as open() does (a session, a volume, a folder as a DICOM series).
  void dropFiles(const std::vector<std::string>& paths);
  // "Seedlings - NAME" (the session's save file), with " *" while there are unsaved changes.
  const std::string& windowTitle() const { return title_; }
  bool quit() const { return quit_; }
  int exitCode() const { return exitCode_; }
  const Layout& layout() const { return layout_; }
  // Where the layout is saved whenever it changes (and the drag that changes it has ended).
  void setLayoutFile(const std::filesystem::path& file);

 private:
  void adopt(std::unique_ptr<Workbench> workbench);
  void pollOpen();
  RenderRequest request() const;
  Seedling prototypeSeedling() const;
  Seedling* selectedSeedling();
  bool setPriority(const std::string& field, float value);
  void seedlingAction(const ui::SeedlingListAction& action);
  // Grow or Step the selected seedling; re-grows from its seed when the seed moved, or when it
  // had stopped and its settings changed since; says in the status line what it did and why.
  void growSelected(GrowCommand command, int64_t target);
  void startRecording(const std::filesystem::path& file);
  bool save(const std::string& file);
  // The TF panel's preset file: Import adds its presets to the session (the first active), Export
  // writes the active TF (app/gui_tf_preset.cpp). False (and a status line) on an error.
  bool tfPreset(ui::TfPresetAction action);
  bool dirty() const;
  void autoRebuild();
  void drawPanel(Panel p);
  // The columns around the centre and their docking (app/gui_dock.cpp, ui/dock_view.h).
  void drawDocked(float width, float height);
  void drawViewMenu();
  void saveLayoutIfChanged();
  void drawPlayback(const WorkerStatus& st);
  void drawStats(const WorkerStatus& st);  // cache statistics, timings, memory by stage
  // The hover readout's membership: "in seedling 0, 2" (list indices), "in no seedling".
  std::string seedlingsHolding(glm::ivec3 voxel) const;
  void drawPicker(ImVec2 size);
  void drawLive(ImVec2 size);
  void drawCenter(float width, float height);  // the 3-D views and the slice strip
  void drawViews(float width, float height);   // the picker and the live image
  void drawSlices(ImVec2 size);                // app/gui_slices.cpp
  void drawModals();
  void writeDumps();
  void plantSeed(glm::vec3 voxel);
  // A slice view's click: moves the selected seed there (plants one when none is selected or
  // `newSeed`), and the selected seedling's seed with it.
  void placeSeed(glm::ivec3 voxel, bool newSeed);
  void runScript();
  bool runBenchFrame();
  bool scriptIdle() const;
  void fail(const std::string& message);
  // Edit > Undo/Redo and the shortcuts: the session one edit back or forward.
  void undoRedo(bool redo);
  // The File menu, its dialogs and jobs (app/gui_files.cpp).
  enum class FileDialog { None, Open, SaveAs, ExportMask, Screenshot };
  void drawFileMenu();
  void startFileDialog(FileDialog dialog);
  void drawFileDialogs();
  void pollFiles();  // mask export and screenshot answers -> status line; the title
  void exportMask(const std::filesystem::path& file);
  void screenshotLive(const std::filesystem::path& file);
  void noteRecent(const std::string& path);  // existing files and folders only
  // After a scene was adopted: Save's file becomes the session file it came from ("session.json"
  // for a volume), kept for another frame of the same scene; `path` goes to the recent list.
  void sceneOpened(const std::string& path, bool frame);
  enum class ScriptStep { NotMine, Done, Again };                    // Again: run the line again next frame
  ScriptStep runFileCommand(const std::vector<std::string>& words);  // drop, export-mask, ...

  std::unique_ptr<Workbench> wb_;
  Session edit_;
  EditHistory history_;  // committed each frame no widget is active, so a drag is one step
  Layout layout_;
  std::filesystem::path layoutFile_;  // empty: not saved (scripted runs)
  Layout savedLayout_;                // as last saved
  ui::TfEditorState tfState_;
  ui::TfPresetFileState tfPresetFile_;
  LiveFilter liveFilter_ = LiveFilter::Linear;
  bool orientationLetters_ = true;                        // R/L/A/P/S/I at the live image's edges
  std::vector<std::optional<GrowthSettings>> grownWith_;  // per seedling: settings of its last grow
  std::string savedJson_;                                 // the session as last opened or saved
  bool askQuit_ = false, askOverwrite_ = false;
  std::filesystem::path overwriteFile_;
  // Automatic rebuilds: the request as last seen, when it last changed, and whether this
  // version was already sent to rebuild().
  RenderRequest seenRequest_;
  std::chrono::steady_clock::time_point seenSince_ = std::chrono::steady_clock::now();
  bool rebuildSent_ = false;
  std::filesystem::path dumpFile_;
  std::FILE* frameLog_ = nullptr;
  int selectedSeed_ = -1;
  int selectedSeedling_ = -1;
  std::future<Result<std::unique_ptr<Workbench>>> opening_;
  std::string openingPath_;
  bool openingFrame_ = false;  // opening_ reads another frame of the current scene
  int frameEdit_ = 0;          // the frame slider's value while it is dragged (read on release)
  ui::PlaybackControls playback_;
  ui::SessionPanelState sessionPanel_;
  std::string status_;
  // Files (app/gui_files.cpp).
  FileDialog fileDialog_ = FileDialog::None;
  ui::FileBrowserState browser_;
  std::filesystem::path recentFile_ = configDir() / "recent.json";
  ui::RecentFiles recent_ = ui::loadRecentFiles(recentFile_);
  std::future<Status> screenshotJob_;
  std::string screenshotFile_;
  uint64_t maskExportsSeen_ = 0;              // the worker's count when the pending export was asked for
  const Workbench* maskWorkbench_ = nullptr;  // the worker asked (identity only)
  bool maskPending_ = false;
  std::string title_ = "Seedlings";
  IsosurfaceSettings iso_;
  std::unique_ptr<IsosurfaceWorker> isoWorker_;
  PickerView picker_;
  SliceViews slices_;  // the crosshair and window/level, shared with the picker and live image
  Texture live_;
  uint64_t uploadedVersion_ = 0, uploadedRequest_ = 0, postedVersion_ = 0;
  int uploadedPreviewRows_ = 0;  // finished rows of the building cache's image the live texture holds; 0: final
  ImVec2 liveMin_{0, 0}, liveSize_{0, 0};
  std::vector<glm::ivec3> seedlingMarkers_;
  // The live image's hover readout of the last frame (none when the mouse is off the image or
  // its ray meets nothing): what the tooltip shows, for print-status and the Xvfb test.
  struct HoverReadout {
    glm::ivec2 pixel{0};
    glm::vec3 voxel{0.0f};  // continuous 0-based index
    glm::dvec3 rasMm{0.0};
    float value = 0, depthMm = 0, opacity = 0;
    std::string seedlings;
  };
  std::optional<HoverReadout> hover_;
  std::vector<NamedBytes> shownMemory_;  // the memory panel's rows as last drawn (print-status)
  int frameIndex_ = 0;

  // Frame timing.
  using Clock = std::chrono::steady_clock;
  Clock::time_point lastFrame_ = Clock::now();
  std::deque<double> frameMs_;
  std::vector<double> imageUpdateTimes_;

  // Script.
  std::vector<ScriptLine> script_;
  size_t pc_ = 0;
  int waitFrames_ = 0;
  int clickPhase_ = -1;
  ImVec2 clickPos_{0, 0};
  std::string pendingScreenshot_;
  Clock::time_point waitStart_;
  bool waiting_ = false;
  bool bench_ = false;
  struct BenchPhase {
    std::string name;
    std::vector<double> frameMs;
    std::vector<double> imageTimes;  // seconds, image uploads
    double startS = 0, endS = 0;
  };
  std::vector<BenchPhase> benchPhases_;
  int benchDragFrames_ = 0, benchScrubFrames_ = 0, benchGrowFrames_ = 0, benchScrubTotal_ = 0;
  int benchSweepFrames_ = 0, benchSweepLength_ = 0;  // slider drag: end -> 0 -> end
  bool quit_ = false;
  int exitCode_ = 0;
};

}  // namespace seed::gui
