// SPDX-License-Identifier: MIT
#include "app/gui_app.h"
#include "engine/scene/session_json.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "engine/base/atomic_file.h"
#include "ui/item_record.h"
#include "ui/widgets.h"

namespace seed::gui {

std::filesystem::path configDir() {
  if (const char* d = std::getenv("SEEDLINGS_CONFIG_DIR")) return d;
  if (const char* x = std::getenv("XDG_CONFIG_HOME")) return std::filesystem::path(x) / "seedlings";
  if (const char* h = std::getenv("HOME")) return std::filesystem::path(h) / ".config" / "seedlings";
  return ".seedlings";
}

GuiApp::GuiApp(std::unique_ptr<Workbench> wb, Layout layout) : layout_(layout) {
  adopt(std::move(wb));
  sceneOpened("", false);
}

void GuiApp::adopt(std::unique_ptr<Workbench> wb) {
  isoWorker_.reset();  // its thread reads the old volume
  wb_ = std::move(wb);
  edit_ = wb_->loaded().session;
  isoWorker_ = std::make_unique<IsosurfaceWorker>(wb_->loaded().volume);
  picker_.invalidate();
  slices_.reset(*wb_->loaded().volume);
  uploadedVersion_ = uploadedRequest_ = postedVersion_ = 0;
  live_.clear();  // the old scene's image is not this one's; the new build's rows come soon
  uploadedPreviewRows_ = 0;
  seedlingMarkers_.clear();
  grownWith_.assign(edit_.seedlings.size(), std::nullopt);
  savedJson_ = toJson(edit_).dump();
  history_.reset(edit_);
  rebuildSent_ = false;
  const Volume& v = *wb_->loaded().volume;
  // Default iso value: the lowest value the active TF makes visible, else mid-range.
  float isoValue = float(0.5 * (v.minValue() + v.maxValue()));
  for (const OpacityPoint& p : edit_.activeTf().opacity)
    if (p.opacity > 0.02f) {
      isoValue = p.value;
      break;
    }
  iso_.isoValue = isoValue;
  iso_.resolution = 64;
  isoWorker_->request(iso_);
  sessionPanel_.openPath = wb_->loaded().sessionFile.string();
  frameEdit_ = edit_.dataset.frame;
  selectedSeed_ = edit_.seeds.empty() ? -1 : 0;
  selectedSeedling_ = edit_.seedlings.empty() ? -1 : 0;
}

void GuiApp::open(const std::string& path) {
  if (opening_.valid()) {
    status_ = "still opening " + openingPath_;
    return;
  }
  openingPath_ = path;
  openingFrame_ = false;
  status_ = "opening " + path + "...";
  opening_ = std::async(std::launch::async, [path] { return Workbench::open(path); });
}

void GuiApp::openFrame(int frame) {
  if (opening_.valid() || frame == wb_->loaded().session.dataset.frame) return;
  openingPath_ = "frame " + (frame == kFrameMip ? std::string("mip") : std::to_string(frame));
  openingFrame_ = true;
  status_ = "reading " + openingPath_ + "...";
  opening_ = std::async(std::launch::async, [loaded = wb_->loaded(), session = edit_, frame] {
    return Workbench::reopenFrame(loaded, session, frame);
  });
}

void GuiApp::pollOpen() {
  if (!opening_.valid() || opening_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  Result<std::unique_ptr<Workbench>> r = opening_.get();
  if (!r) {
    const Error& e = r.error();
    status_ = "open failed: " + e.message();
    frameEdit_ = edit_.dataset.frame;  // the slider returns to the frame shown
    return;
  }
  adopt(std::move(*r));
  status_ = "opened " + openingPath_;
  sceneOpened(openingPath_, openingFrame_);
}

Seedling GuiApp::prototypeSeedling() const {
  Seedling s;
  const float lo = wb_->sampler().minValue(), hi = wb_->sampler().maxValue();
  s.growth.material.lo = lo + 0.35f * (hi - lo);
  s.growth.material.hi = hi;
  s.growth.material.softness = 0.05f * (hi - lo);
  s.growth.eligibility = 0.5f;
  const glm::ivec3 dims = wb_->loaded().volume->dims();
  s.growth.seedVoxel = dims / 2;
  if (selectedSeed_ >= 0 && selectedSeed_ < int(edit_.seeds.size()))
    s.growth.seedVoxel =
        glm::clamp(glm::ivec3(glm::round(edit_.seeds[selectedSeed_].positionVoxel)), glm::ivec3(0), dims - 1);
  s.matte.tint = ui::seedlingTint(int(edit_.seedlings.size()));
  s.matte.tintStrength = 0.6f;
  return s;
}

Seedling* GuiApp::selectedSeedling() {
  return selectedSeedling_ >= 0 && selectedSeedling_ < int(edit_.seedlings.size()) ? &edit_.seedlings[selectedSeedling_]
                                                                                   : nullptr;
}

bool GuiApp::setPriority(const std::string& f, float v) {
  Seedling* sl = selectedSeedling();
  if (!sl) return false;
  GrowthSettings& s = sl->growth;
  if (f == "classification")
    s.weights.classification = v;
  else if (f == "gradient")
    s.weights.gradient = v;
  else if (f == "position")
    s.weights.position = v;
  else if (f == "vesselness")
    s.weights.vesselness = v;
  else if (f == "eligibility")
    s.eligibility = v;
  else if (f == "lo")
    s.material.lo = v;
  else if (f == "hi")
    s.material.hi = v;
  else if (f == "softness")
    s.material.softness = v;
  else if (f == "max-voxels")
    s.maxVoxels = int64_t(v);
  else
    return false;
  return true;
}

void GuiApp::seedlingAction(const ui::SeedlingListAction& a) {
  GrowRequest g;
  g.seedling = a.index;
  if (a.kind == ui::SeedlingListAction::Add)
    g.command = GrowCommand::Add;
  else if (a.kind == ui::SeedlingListAction::Remove)
    g.command = GrowCommand::Remove;
  else
    return;
  // The request first: it carries the new matte list the rebuilt cache is checked against.
  postedVersion_ = wb_->post(request());
  wb_->grow(g);
}

GuiApp::~GuiApp() {
  if (frameLog_) std::fclose(frameLog_);
}

RenderRequest GuiApp::request() const {
  // Seeds and seedling mattes at once. A seedling with no shown voxel has no matte yet: its
  // distance channel is empty, and its mn would dim the whole image.
  RenderRequest r{edit_.camera, edit_.sampling, edit_.shading, seedMaps(edit_), edit_.renderMode};
  // An ungrown seedling's matte stays out of the image: the engine's Scene decides that.
  for (const Seedling& sl : edit_.seedlings) r.maps.seedlings.push_back(sl.matte);
  return r;
}

bool GuiApp::dirty() const { return toJson(edit_).dump() != savedJson_; }

bool GuiApp::save(const std::string& file) {
  const Status s = saveSession(wb_->sessionForSave(edit_), file);
  if (!s) {
    status_ = "save failed: " + s.error().message();
    return false;
  }
  savedJson_ = toJson(edit_).dump();
  std::error_code ec;
  status_ = "saved " + ui::displayPath(file);
  noteRecent(file);
  return true;
}

void GuiApp::requestQuit() {
  if (dirty())
    askQuit_ = true;
  else
    quit_ = true;
}

void GuiApp::startRecording(const std::filesystem::path& file) {
  GrowRequest g{GrowCommand::RecordStart};
  std::error_code ec;
  g.videoFile = std::filesystem::absolute(file, ec).string();
  wb_->grow(g);
}

void GuiApp::growSelected(GrowCommand command, int64_t target) {
  Seedling* sl = selectedSeedling();
  if (!sl) return;
  const int i = selectedSeedling_;
  const WorkerStatus st = wb_->status();
  const SeedlingStatus ss = i < int(st.seedlings.size()) ? st.seedlings[i] : SeedlingStatus{};
  grownWith_.resize(edit_.seedlings.size());
  const std::optional<GrowthSettings>& before = grownWith_[i];
  const bool changed = before && !(*before == sl->growth);
  const std::string name = "seedling " + std::to_string(i);
  bool regrow = false;
  if (changed && ss.timelineSteps > 0 && before->seedVoxel != sl->growth.seedVoxel) {
    regrow = true;
    const glm::ivec3 v = sl->growth.seedVoxel;
    status_ = name + ": new seed at voxel (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " +
              std::to_string(v.z) + "): re-growing from it (the old timeline is dropped)";
  } else if (changed && !ss.stop.empty()) {
    regrow = true;
    status_ = name + " had stopped (" + ss.stop + ") and its settings changed: re-growing from its seed";
  } else if (changed) {
    status_ = name + ": growing on from voxel " + std::to_string(ss.shownStep) + " with the new settings";
  } else if (!ss.stop.empty() && ss.shownStep >= ss.timelineSteps) {
    status_ = name + " has stopped (" + ss.stop +
              "): no eligible voxel is left; lower the eligibility or change the weights, then grow re-grows it";
    return;
  }
  if (regrow) wb_->grow(GrowRequest{GrowCommand::Reset, i});
  grownWith_[i] = sl->growth;
  wb_->grow(GrowRequest{command, i, sl->growth, playback_.voxelsPerFrame, target});
}

void GuiApp::autoRebuild() {
  // A change that the cache cannot serve (camera, step, transparent range...) rebuilds by itself
  // once the values have been still for 0.4 s; meanwhile the worker shows a coarse preview.
  const RenderRequest r = request();
  const auto now = Clock::now();
  if (!(r == seenRequest_)) {
    seenRequest_ = r;
    seenSince_ = now;
    rebuildSent_ = false;
  }
  if (rebuildSent_ || std::chrono::duration<double>(now - seenSince_).count() < 0.4) return;
  const WorkerStatus st = wb_->status();
  if (st.building || !wb_->needsRebuild(r)) return;
  wb_->rebuild();
  rebuildSent_ = true;
}

void GuiApp::plantSeed(glm::vec3 voxel) {
  Seed s;
  s.positionVoxel = voxel;
  s.radiusMm = std::min(s.radiusMm, 0.25f * float(glm::length(glm::vec3(wb_->loaded().volume->geometry().dims) *
                                                              wb_->sampler().spacingMm())));
  edit_.seeds.push_back(s);
  selectedSeed_ = int(edit_.seeds.size()) - 1;
  // The model: a planted seed is the selected seedling's seed (grow re-grows it from there).
  const glm::ivec3 v = glm::clamp(glm::ivec3(glm::round(voxel)), glm::ivec3(0), wb_->loaded().volume->dims() - 1);
  const std::string at =
      "voxel (" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
  if (Seedling* sl = selectedSeedling()) {
    sl->growth.seedVoxel = v;
    status_ =
        "seed planted at " + at + ": seedling " + std::to_string(selectedSeedling_) + " grows from it (press grow)";
  } else {
    status_ = "seed planted at " + at + ": add seedling to grow from it";
  }
}

void GuiApp::fail(const std::string& message) {
  std::fprintf(stderr, "seedlings: script: %s\n", message.c_str());
  exitCode_ = 2;
  quit_ = true;
}

void GuiApp::drawPanel(Panel p) {
  const WorkerStatus st = wb_->status();
  const Volume& vol = *wb_->loaded().volume;
  const float lo = float(vol.minValue()), hi = float(vol.maxValue());
  switch (p) {
    case kSessionPanel: {
      ui::SessionPanelView view;
      view.rebuildNeeded = wb_->needsRebuild(request());
      view.building = st.building;
      view.buildFraction = float(st.buildFraction);
      view.status = st.building ? st.task : !st.error.empty() ? st.error : status_;
      if (vol.frames().count > 1 && !opening_.valid()) {
        if (ui::editFrame("frame", frameEdit_, vol.frames().count)) openFrame(frameEdit_);
      }
      bool cameraChanged = false;
      switch (ui::editSession("session", sessionPanel_, edit_.camera, cameraChanged, view)) {
        case ui::SessionAction::Save:
          save(sessionPanel_.savePath);
          break;
        case ui::SessionAction::Open:
          open(sessionPanel_.openPath);
          break;
        case ui::SessionAction::Rebuild:
          wb_->rebuild();
          rebuildSent_ = true;
          break;
        case ui::SessionAction::CancelBuild:
          wb_->cancelBuild();
          rebuildSent_ = true;  // no automatic restart of a cancelled build
          break;
        case ui::SessionAction::None:
          break;
      }
      break;
    }
    case kTfPanel: {
      ui::chooseTransferFunction("active", edit_.transferFunctions, edit_.activeTransferFunction);
      TransferFunction& tf = edit_.transferFunctions[edit_.activeTransferFunction];
      ui::chooseTfPreset("presets", tf, lo, hi);
      ui::editTransferFunction("tf", tf, vol.histogram(), tfState_);
      tfPreset(ui::editTfPresetFile("preset file", tfPresetFile_));
      if (ui::editTransparentRange("transparent", edit_.sampling.transparent, lo, hi) || wb_->needsRebuild(request()))
        ImGui::TextColored(ImVec4(1, 0.7f, 0.2f, 1), "the cache is rebuilt when you stop editing");
      break;
    }
    case kMattePanel: {
      Seedling* sl = selectedSeedling();
      const ui::CutPlaneFrame frame{&wb_->loaded().volume->geometry(),
                                    st.view ? st.view->towardEyeMm() : glm::vec3(0, 0, 1)};
      ui::editMattes(edit_.seeds, selectedSeed_, 0.5f * float(st.view ? st.view->boundingRadiusMm() * 2 : 100),
                     sl ? &sl->matte : nullptr, selectedSeedling_, edit_.seedlingMaxDistanceMm, st.maxDistanceMm,
                     frame);
      break;
    }
    case kPriorityPanel:
      if (Seedling* sl = selectedSeedling()) {
        ImGui::Text("seedling %d%s", selectedSeedling_,
                    st.hasVesselness ? "" : "  (vesselness computed when weighted)");
        ui::editGrowthSettings("priority", sl->growth, lo, hi, true, wb_->loaded().volume.get());
      } else {
        ImGui::TextDisabled("no seedling selected (Seedling playback > add seedling)");
      }
      break;
    case kPlaybackPanel:
      drawPlayback(st);
      break;
    case kStatsPanel:
      drawStats(st);
      break;
    case kSlicesPanel:  // not a column panel: the centre strip (drawCenter)
    case kPanelCount:
      break;
  }
}

void GuiApp::drawPlayback(const WorkerStatus& st) {
  const int sel = selectedSeedling_;
  // The seed-versus-seedling model, said where growing happens.
  if (const Seedling* sl = selectedSeedling()) {
    const glm::ivec3 v = sl->growth.seedVoxel;
    ImGui::TextWrapped(
        "seedling %d grows from voxel (%d, %d, %d). Clicking the slice plants a seed there and makes it this "
        "seedling's seed: grow then re-grows from it. add seedling keeps this one and starts another.",
        sel, v.x, v.y, v.z);
  } else {
    ImGui::TextWrapped("no seedling: plant a seed on the slice, then add seedling grows from it.");
  }
  ui::PlaybackView v;
  const bool known = sel >= 0 && sel < int(st.seedlings.size());
  v.timelineSteps = known ? st.seedlings[sel].timelineSteps : 0;
  v.shownStep = known ? st.seedlings[sel].shownStep : 0;
  v.growing = st.growing && st.growingSeedling == sel;
  v.canGrow = known;
  v.recording = st.recording;
  v.status = st.growthStatus;
  v.recordStatus = st.recordStatus;
  std::error_code ec;
  v.videoPath = std::filesystem::absolute(playback_.videoFile, ec).string();
  switch (ui::editPlayback("playback", playback_, v)) {
    case ui::PlaybackAction::Grow:
      growSelected(GrowCommand::Grow, 0);
      break;
    case ui::PlaybackAction::Step:
      growSelected(GrowCommand::Step, 0);
      break;
    case ui::PlaybackAction::Pause:
      wb_->grow(GrowRequest{GrowCommand::Pause, sel});
      break;
    case ui::PlaybackAction::Reset:
      wb_->grow(GrowRequest{GrowCommand::Reset, sel});
      if (sel >= 0 && sel < int(grownWith_.size())) grownWith_[sel].reset();
      break;
    case ui::PlaybackAction::Scrub: {
      GrowRequest g{GrowCommand::Scrub, sel};
      g.scrubStep = playback_.scrubStep;
      wb_->grow(g);
      break;
    }
    case ui::PlaybackAction::RecordStart:
      if (std::filesystem::exists(v.videoPath, ec)) {
        overwriteFile_ = v.videoPath;
        askOverwrite_ = true;
      } else {
        startRecording(v.videoPath);
      }
      break;
    case ui::PlaybackAction::RecordStop:
      wb_->grow(GrowRequest{GrowCommand::RecordStop});
      break;
    case ui::PlaybackAction::None:
      break;
  }
  ImGui::Separator();
  std::vector<int64_t> voxels;
  for (const SeedlingStatus& s : st.seedlings) voxels.push_back(s.shownStep);
  const ui::SeedlingListAction a =
      ui::editSeedlingList("seedlings", edit_.seedlings, selectedSeedling_, voxels, prototypeSeedling());
  if (a.kind == ui::SeedlingListAction::Add) grownWith_.resize(edit_.seedlings.size());
  if (a.kind == ui::SeedlingListAction::Remove && a.index < int(grownWith_.size()))
    grownWith_.erase(grownWith_.begin() + a.index);
  seedlingAction(a);
}

void GuiApp::setDumpFiles(const std::filesystem::path& dumpFile, const std::filesystem::path& frameLog) {
  dumpFile_ = dumpFile;
  if (!frameLog.empty()) frameLog_ = std::fopen(frameLog.c_str(), "w");
}

void GuiApp::writeDumps() {
  // Every third frame, replaced atomically so a reader never sees half a file.
  if (dumpFile_.empty() || frameIndex_ % 3 != 0) return;
  const std::filesystem::path tmp = dumpFile_.string() + ".tmp";
  {
    std::ofstream out(tmp);
    out << ui::lastFrameJson(frameIndex_);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, dumpFile_, ec);
}

void GuiApp::afterRender(int width, int height) {
  writeDumps();
  if (pendingScreenshot_.empty()) return;
  Status s = writeFramebufferImage(width, height, pendingScreenshot_);
  if (!s) fail(s.error().message());
  pendingScreenshot_.clear();
}

void GuiApp::draw() {
  const auto now = Clock::now();
  const double frameMs = std::chrono::duration<double, std::milli>(now - lastFrame_).count();
  lastFrame_ = now;
  if (frameIndex_++ > 0) {
    frameMs_.push_back(frameMs);
    if (frameMs_.size() > 240) frameMs_.pop_front();
    if (!benchPhases_.empty() && benchPhases_.back().endS == 0) benchPhases_.back().frameMs.push_back(frameMs);
    if (frameLog_) std::fprintf(frameLog_, "%d %.2f\n", frameIndex_, frameMs);
    if (frameLog_ && frameIndex_ % 30 == 0) std::fflush(frameLog_);
  }
  pollOpen();
  pollFiles();
  runScript();

  postedVersion_ = wb_->post(request());
  autoRebuild();
  const PublishedImage img = wb_->latest();
  if (img.version != uploadedVersion_) {  // at most one upload a frame, of the newest image
    if (img.image)
      live_.upload(*img.image);
    else
      live_.clear();  // a cancelled first build: no image, as before it
    uploadedVersion_ = img.version;
    uploadedRequest_ = img.requestVersion;
    uploadedPreviewRows_ = img.preview ? img.previewRows : 0;
    if (!benchPhases_.empty() && benchPhases_.back().endS == 0)
      benchPhases_.back().imageTimes.push_back(std::chrono::duration<double>(Clock::now().time_since_epoch()).count());
    seedlingMarkers_ = wb_->seedlingVoxels(3000);
  }

  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(vp->Pos);
  ImGui::SetNextWindowSize(vp->Size);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowRounding, 0);
  ImGui::Begin("Seedlings", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoMove | ImGuiWindowFlags_MenuBar |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings);
  ImGui::PopStyleVar();
  if (ImGui::BeginMenuBar()) {
    drawFileMenu();
    if (ImGui::BeginMenu("Edit")) {
      if (ImGui::MenuItem("Undo", "Ctrl+Z", false, history_.canUndo())) undoRedo(false);
      if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z", false, history_.canRedo())) undoRedo(true);
      ImGui::EndMenu();
    }
    drawViewMenu();
    ImGui::TextDisabled("  %s  %dx%dx%d", wb_->loaded().volume->name().c_str(), wb_->loaded().volume->dims().x,
                        wb_->loaded().volume->dims().y, wb_->loaded().volume->dims().z);
    ImGui::EndMenuBar();
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  drawDocked(avail.x, avail.y);
  drawModals();
  drawFileDialogs();
  ImGui::End();
  // Edits rest when no widget is held: a drag becomes one undo step when it ends.
  if (!ImGui::IsAnyItemActive()) history_.commit(edit_);
  saveLayoutIfChanged();
}

void GuiApp::shortcutUndo(bool redo) {
  if (!ImGui::GetIO().WantTextInput) undoRedo(redo);  // a text field keeps Ctrl+Z for its own text
}

void GuiApp::undoRedo(bool redo) {
  std::optional<Session> s = redo ? history_.redo(edit_) : history_.undo(edit_);
  if (!s) {
    status_ = redo ? "nothing to redo" : "nothing to undo (adding or removing a seedling starts the history anew)";
    return;
  }
  edit_ = *s;
  grownWith_.resize(edit_.seedlings.size());
  status_ = std::string(redo ? "redo" : "undo") + ": step " + std::to_string(history_.position() + 1) + " of " +
            std::to_string(history_.steps());
}

}  // namespace seed::gui
