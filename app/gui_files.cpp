// SPDX-License-Identifier: MIT
// The workbench's File menu: Open (the file browser, ui/file_browser.h), Open recent, drops,
// Save and Save as, the seedling mask export (written by the worker, which owns the scene) and
// the live image's screenshot (written off the GUI thread). Every failure goes to the status
// line and leaves the scene as it was.
#include <cstdlib>
#include <system_error>

#include <imgui.h>
#include <imgui_internal.h>  // GetTopMostPopupModal

#include "app/gui_app.h"
#include "engine/io/file_kinds.h"
#include "engine/io/image.h"
#include "ui/widgets.h"

namespace seed::gui {
namespace {

namespace fs = std::filesystem;

fs::path absoluteOf(const fs::path& p) {
  std::error_code ec;
  const fs::path a = fs::absolute(p, ec);
  return (ec ? p : a).lexically_normal();
}

// The browser's start folder: where `file` is, when that folder exists; else where it was last.
fs::path folderOf(const fs::path& file) {
  std::error_code ec;
  const fs::path dir = absoluteOf(file).parent_path();
  return fs::is_directory(dir, ec) ? dir : fs::path();
}

}  // namespace

void GuiApp::dropFiles(const std::vector<std::string>& paths) {
  if (paths.empty()) return;
  open(paths.front());
  if (paths.size() > 1)
    status_ += " (" + std::to_string(paths.size() - 1) + " more dropped file(s) ignored: one scene at a time)";
}

void GuiApp::noteRecent(const std::string& path) {
  std::error_code ec;
  if (path.empty() || !fs::exists(path, ec)) return;  // aliases and frames are not files
  ui::addRecentFile(recent_, path);
  ui::saveRecentFiles(recent_, recentFile_);  // a preference: a failed write is not worth a message
}

void GuiApp::sceneOpened(const std::string& path, bool frame) {
  noteRecent(path);
  if (frame) return;  // a Save as's choice stays for the same scene
  const fs::path& file = wb_->loaded().sessionFile;
  sessionPanel_.savePath = file.empty() ? "session.json" : file.string();
}

void GuiApp::exportMask(const fs::path& file) {
  if (maskPending_) {
    status_ = "still exporting the last mask";
    return;
  }
  GrowRequest g{GrowCommand::ExportMask};
  g.maskFile = absoluteOf(file).string();
  maskExportsSeen_ = wb_->status().maskExports;  // each workbench counts from 0
  maskWorkbench_ = wb_.get();
  wb_->grow(g);
  maskPending_ = true;
  status_ = "exporting " + g.maskFile + "...";
}

void GuiApp::screenshotLive(const fs::path& file) {
  const PublishedImage img = wb_->latest();
  if (!img.image) {
    status_ = "screenshot: no image yet";
    return;
  }
  if (screenshotJob_.valid()) {
    status_ = "still writing " + screenshotFile_;
    return;
  }
  if (Result<ImageFormat> f = imageFormatFor(file); !f) {
    status_ = "screenshot failed: " + f.error().message();
    return;
  }
  screenshotFile_ = absoluteOf(file).string();
  status_ = "writing " + screenshotFile_ + (img.preview ? " (a preview: the cache is still building)" : "") + "...";
  // The published image is immutable and shared: the writer thread keeps it alive.
  screenshotJob_ = std::async(std::launch::async,
                              [image = img.image, f = fs::path(screenshotFile_)] { return writeImage(*image, f); });
}

void GuiApp::pollFiles() {
  if (maskPending_ && maskWorkbench_ != wb_.get()) {
    maskPending_ = false;  // another scene was opened meanwhile: its worker never got the request
    status_ += " (the mask export was dropped: another scene was opened)";
  }
  if (maskPending_) {
    const WorkerStatus st = wb_->status();
    if (st.maskExports != maskExportsSeen_) {
      maskExportsSeen_ = st.maskExports;
      maskPending_ = false;
      status_ = st.maskStatus;
    }
  }
  if (screenshotJob_.valid() && screenshotJob_.wait_for(std::chrono::seconds(0)) == std::future_status::ready) {
    const Status s = screenshotJob_.get();
    const PublishedImage img = wb_->latest();
    status_ = s ? "wrote " + ui::displayPath(screenshotFile_) + " (" +
                      std::to_string(img.image ? img.image->width : 0) + "x" +
                      std::to_string(img.image ? img.image->height : 0) + ", the live image)"
                : "screenshot failed: " + s.error().message();
  }
  if (frameIndex_ % 10 == 0) {  // dirty() serialises the session: not every frame
    const std::string name = fs::path(sessionPanel_.savePath).filename().string();
    title_ = "Seedlings - " + ui::displayName(name) + (dirty() ? " *" : "");
  }
}

void GuiApp::startFileDialog(FileDialog d) {
  const char* root = std::getenv("SEEDLINGS_FILE_ROOT");
  browser_.root = root ? fs::path(root) : fs::path();
  fileDialog_ = d;
  using ui::BrowserMode;
  using ui::FileFilter;
  switch (d) {
    case FileDialog::Open:
      ui::openFileBrowser(browser_, BrowserMode::Open, "Open a volume, DICOM folder or session",
                          {FileFilter::Openable, FileFilter::Volumes, FileFilter::Sessions, FileFilter::All},
                          browser_.dir.empty() ? folderOf(sessionPanel_.savePath) : fs::path());
      break;
    case FileDialog::SaveAs:
      ui::openFileBrowser(browser_, BrowserMode::Save, "Save the session as", {FileFilter::Sessions, FileFilter::All},
                          folderOf(sessionPanel_.savePath), fs::path(sessionPanel_.savePath).filename().string(),
                          ".json");
      break;
    case FileDialog::ExportMask:
      ui::openFileBrowser(browser_, BrowserMode::Save, "Export the seedlings as a label map (one label each)",
                          {FileFilter::Masks, FileFilter::All}, {}, "seedlings.nii.gz", ".nii.gz");
      break;
    case FileDialog::Screenshot:
      ui::openFileBrowser(browser_, BrowserMode::Save, "Save the live image (at its resolution)",
                          {FileFilter::Images, FileFilter::All}, {}, "live.png", ".png");
      break;
    case FileDialog::None:
      break;
  }
}

void GuiApp::shortcutFile(char key) {
  // Not while typing (Ctrl+S is no text edit, but the field's text would be saved half typed)
  // or while a dialog or a modal question is up.
  if (ImGui::GetIO().WantTextInput || fileDialog_ != FileDialog::None || ImGui::GetTopMostPopupModal()) return;
  if (key == 'o') startFileDialog(FileDialog::Open);
  if (key == 's') save(sessionPanel_.savePath);
  if (key == 'S') startFileDialog(FileDialog::SaveAs);
}

void GuiApp::drawFileMenu() {
  if (!ImGui::BeginMenu("File")) return;
  if (ImGui::MenuItem("Open...", "Ctrl+O")) startFileDialog(FileDialog::Open);
  if (ImGui::BeginMenu("Open recent")) {
    const ui::RecentAction a = ui::drawRecentFilesMenu(recent_);
    if (a.kind == ui::RecentAction::Open) open(recent_.paths[size_t(a.index)]);
    if (a.kind == ui::RecentAction::Remove && a.index >= 0) ui::removeRecentFile(recent_, a.index);
    if (a.kind == ui::RecentAction::Remove && a.index < 0) ui::removeMissingRecentFiles(recent_);
    if (a.kind == ui::RecentAction::Clear) recent_ = {};
    if (a.kind == ui::RecentAction::Remove || a.kind == ui::RecentAction::Clear)
      ui::saveRecentFiles(recent_, recentFile_);
    ImGui::EndMenu();
  }
  ImGui::Separator();
  const std::string saveLabel = "Save (" + ui::displayName(sessionPanel_.savePath) + ")";
  if (ImGui::MenuItem(saveLabel.c_str(), "Ctrl+S")) save(sessionPanel_.savePath);
  if (ImGui::MenuItem("Save as...", "Ctrl+Shift+S")) startFileDialog(FileDialog::SaveAs);
  ImGui::Separator();
  if (ImGui::MenuItem("Export seedling mask...")) startFileDialog(FileDialog::ExportMask);
  if (ImGui::MenuItem("Screenshot of the live image...")) startFileDialog(FileDialog::Screenshot);
  ImGui::Separator();
  if (ImGui::MenuItem("Quit")) requestQuit();
  ImGui::EndMenu();
}

void GuiApp::drawFileDialogs() {
  if (fileDialog_ == FileDialog::None) return;
  const ui::BrowserAction a = ui::drawFileBrowser("files", browser_);
  if (a == ui::BrowserAction::None) return;
  const FileDialog d = fileDialog_;
  fileDialog_ = FileDialog::None;
  if (a == ui::BrowserAction::Cancelled) return;
  const fs::path& file = browser_.chosen;
  switch (d) {
    case FileDialog::Open:
      open(file.string());
      break;
    case FileDialog::SaveAs:
      if (save(file.string())) sessionPanel_.savePath = file.string();
      break;
    case FileDialog::ExportMask:
      exportMask(file);
      break;
    case FileDialog::Screenshot:
      screenshotLive(file);
      break;
    case FileDialog::None:
      break;
  }
}

GuiApp::ScriptStep GuiApp::runFileCommand(const std::vector<std::string>& w) {
  const std::string& cmd = w[0];
  if (cmd == "drop") {  // the test hook for a drop: what GLFW's drop callback does
    dropFiles(std::vector<std::string>(w.begin() + 1, w.end()));
  } else if (cmd == "export-mask") {  // as File > Export seedling mask's chosen file
    exportMask(w[1]);
  } else if (cmd == "screenshot-live") {  // as File > Screenshot's chosen file
    screenshotLive(w[1]);
  } else if (cmd == "save-as") {  // as File > Save as's chosen file (no overwrite question)
    if (save(w[1])) sessionPanel_.savePath = w[1];
  } else if (cmd == "wait-files") {  // until no export or screenshot is pending
    return maskPending_ || screenshotJob_.valid() ? ScriptStep::Again : ScriptStep::Done;
  } else {
    return ScriptStep::NotMine;
  }
  return ScriptStep::Done;
}

}  // namespace seed::gui
