// SPDX-License-Identifier: MIT
// The scripted-actions runner of the workbench (tests, --bench-ui); the parser is
// app/gui_script_parse.cpp.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <utility>

#include <nlohmann/json.hpp>

#include "app/gui_app.h"
#include "engine/scene/session_json.h"
#include "ui/item_record.h"

namespace seed::gui {
namespace {

double secondsNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, size_t(std::llround(p * double(v.size() - 1))));
  return v[k];
}

}  // namespace

void GuiApp::setScript(std::vector<ScriptLine> script, bool bench) {
  script_ = std::move(script);
  pc_ = 0;
  bench_ = bench;
}

bool GuiApp::scriptIdle() const {
  const WorkerStatus st = wb_->status();
  // The worker publishes before it reports idle, so idle + the newest image uploaded = settled.
  return st.idle && !st.building && uploadedRequest_ >= postedVersion_ && uploadedVersion_ > 0 &&
         wb_->latest().version == uploadedVersion_ && !isoWorker_->busy() && isoWorker_->mesh() != nullptr;
}

void GuiApp::injectInput() {
  if (clickPhase_ < 0) return;
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = clickPos_;
  io.MouseDown[0] = clickPhase_ == 1;
  if (++clickPhase_ > 3) clickPhase_ = -1;
}

bool GuiApp::runBenchFrame() {
  if (benchDragFrames_ > 0) {
    TransferFunction& tf = edit_.transferFunctions[edit_.activeTransferFunction];
    if (!tf.opacity.empty()) {
      OpacityPoint& p = tf.opacity[tf.opacity.size() / 2];
      p.opacity = std::clamp(0.5f + 0.4f * std::sin(0.2f * float(benchDragFrames_)), 0.0f, 1.0f);
    }
    --benchDragFrames_;
    return true;
  }
  if (benchGrowFrames_ > 0) {
    if (--benchGrowFrames_ == 0) wb_->grow(GrowRequest{GrowCommand::Pause});
    return true;
  }
  if (benchScrubFrames_ > 0) {
    GrowRequest g{GrowCommand::Scrub, selectedSeedling_};
    g.scrubStep = int64_t(benchScrubTotal_) * (benchScrubFrames_ % 30) / 30;
    wb_->grow(g);
    --benchScrubFrames_;
    return true;
  }
  if (benchSweepFrames_ > 0) {
    GrowRequest g{GrowCommand::Scrub, selectedSeedling_};
    const double f = double(benchSweepFrames_) / double(std::max(1, benchSweepLength_));  // 1 -> 0
    g.scrubStep = int64_t(double(benchScrubTotal_) * std::abs(2.0 * f - 1.0));
    wb_->grow(g);
    --benchSweepFrames_;
    return true;
  }
  return false;
}

void GuiApp::runScript() {
  if (runBenchFrame() || clickPhase_ >= 0) return;
  if (waitFrames_ > 0) {
    --waitFrames_;
    return;
  }
  while (pc_ < script_.size()) {
    const ScriptLine& line = script_[pc_];
    const std::vector<std::string>& w = line.words;
    const std::string& cmd = w[0];
    auto arg = [&](size_t i) -> std::string { return i < w.size() ? w[i] : std::string(); };
    auto num = [&](size_t i) { return std::strtod(arg(i).c_str(), nullptr); };
    const std::string where = "line " + std::to_string(line.line) + ": " + cmd;
    if (cmd == "wait-idle" || cmd == "wait-growth") {
      if (!waiting_) {
        // Never in the frame of the commands before it: their edits are posted after this call.
        waiting_ = true;
        waitStart_ = Clock::now();
        return;
      }
      const double timeout = w.size() > 1 ? num(1) : 60.0;
      const WorkerStatus st = wb_->status();
      const bool done = cmd == "wait-idle" ? scriptIdle() : (!st.growing && scriptIdle());
      if (!done) {
        if (std::chrono::duration<double>(Clock::now() - waitStart_).count() > timeout) fail(where + ": timed out");
        return;
      }
      waiting_ = false;
      ++pc_;
      continue;
    }
    if (cmd == "wait-preview") {  // FRACTION [TIMEOUT]: the live image is a building cache's, that far along
      if (!waiting_) {
        waiting_ = true;
        waitStart_ = Clock::now();
        return;
      }
      const WorkerStatus st = wb_->status();
      if (!(uploadedPreviewRows_ > 0 && st.building && st.buildFraction >= num(1))) {
        if (std::chrono::duration<double>(Clock::now() - waitStart_).count() > (w.size() > 2 ? num(2) : 60.0))
          fail(where + ": timed out");
        return;
      }
      waiting_ = false;
      ++pc_;
      continue;
    }
    ++pc_;
    if (cmd == "wait-frames") {
      waitFrames_ = int(num(1));
      return;
    } else if (cmd == "set") {
      nlohmann::json j = toJson(edit_);
      Status s = applyOverride(j, arg(1) + "=" + arg(2));
      if (!s) return fail(where + ": " + s.error().message());
      Result<Session> parsed = sessionFromJson(j, "script");
      if (!parsed) return fail(where + ": " + parsed.error().message());
      edit_ = std::move(*parsed);
    } else if (cmd == "rebuild") {
      postedVersion_ = wb_->post(request());
      wb_->rebuild();
      waitFrames_ = 1;
      return;
    } else if (cmd == "click-slice") {
      const ImVec2 m = picker_.lastMin(), s = picker_.lastSize();
      clickPos_ = ImVec2(m.x + float(num(1)) * s.x, m.y + float(num(2)) * s.y);
      clickPhase_ = 0;
      return;
    } else if (cmd == "slice-depth") {
      picker_.slice.depth = float(num(1));
    } else if (cmd == "slice-crosshair") {  // I J K: the slice views' crosshair voxel (clamped)
      slices_.crosshair = glm::clamp(glm::ivec3(int(num(1)), int(num(2)), int(num(3))), glm::ivec3(0),
                                     wb_->loaded().volume->dims() - 1);
    } else if (cmd == "slice-window") {  // WINDOW LEVEL in value units (the window > 0)
      if (!(num(1) > 0)) return fail(where + ": the window must be > 0");
      slices_.wl = WindowLevel{num(1), num(2)};
    } else if (cmd == "picker-rotate") {
      picker_.azimuthDeg = float(num(1));
      picker_.elevationDeg = float(num(2));
    } else if (cmd == "mode") {
      edit_.renderMode = arg(1) == "mip"            ? RenderMode::Mip
                         : arg(1) == "side-by-side" ? RenderMode::SideBySide
                                                    : RenderMode::Composite;
    } else if (cmd == "reset-growth") {
      for (int i = 0; i < int(edit_.seedlings.size()); ++i) wb_->grow(GrowRequest{GrowCommand::Reset, i});
      grownWith_.assign(edit_.seedlings.size(), std::nullopt);
      waitFrames_ = 1;
      return;
    } else if (cmd == "wait-file") {  // until FILE exists (a test driver's signal), then go on
      if (!waiting_) {
        waiting_ = true;
        waitStart_ = Clock::now();
      }
      std::error_code ec;
      if (!std::filesystem::exists(arg(1), ec)) {
        if (std::chrono::duration<double>(Clock::now() - waitStart_).count() > (w.size() > 2 ? num(2) : 600.0))
          return fail(where + ": timed out");
        --pc_;
        return;
      }
      waiting_ = false;
    } else if (cmd == "dump-widgets") {
      std::ofstream(arg(1)) << ui::lastFrameJson(frameIndex_);
    } else if (cmd == "seedling-matte") {
      const float v = float(num(2));
      Seedling* sl = selectedSeedling();
      if (!sl) return fail(where + ": no seedling selected");
      if (arg(1) == "mn")
        sl->matte.mn = v;
      else if (arg(1) == "mx")
        sl->matte.mx = v;
      else if (arg(1) == "r")
        sl->matte.radiusMm = v;
      else if (arg(1) == "tint-strength")
        sl->matte.tintStrength = v;
      else
        return fail(where + ": unknown field " + arg(1));
    } else if (cmd == "priority") {
      if (!setPriority(arg(1), float(num(2)))) return fail(where + ": no seedling selected or unknown field " + arg(1));
    } else if (cmd == "seedling-add") {
      Seedling proto = prototypeSeedling();
      edit_.seedlings.push_back(proto);
      selectedSeedling_ = int(edit_.seedlings.size()) - 1;
      seedlingAction({ui::SeedlingListAction::Add, selectedSeedling_});
    } else if (cmd == "seedling-remove") {
      const int i = int(num(1));
      if (i < 0 || i >= int(edit_.seedlings.size())) return fail(where + ": no seedling " + arg(1));
      edit_.seedlings.erase(edit_.seedlings.begin() + i);
      selectedSeedling_ = edit_.seedlings.empty() ? -1 : std::min(selectedSeedling_, int(edit_.seedlings.size()) - 1);
      seedlingAction({ui::SeedlingListAction::Remove, i});
    } else if (cmd == "seedling-select") {
      const int i = int(num(1));
      if (i < 0 || i >= int(edit_.seedlings.size())) return fail(where + ": no seedling " + arg(1));
      selectedSeedling_ = i;
    } else if (cmd == "record-start") {
      startRecording(arg(1));  // a script overwrites without asking
      waitFrames_ = 1;
      return;
    } else if (cmd == "record-stop") {
      wb_->grow(GrowRequest{GrowCommand::RecordStop});
      waitFrames_ = 1;
      return;
    } else if (cmd == "open") {
      open(arg(1));
    } else if (cmd == "frame") {  // N or mip: as the frame slider does
      if (arg(1) != "mip" && arg(1).find_first_not_of("0123456789") != std::string::npos)
        return fail(where + ": frame must be N or mip, got " + arg(1));
      openFrame(arg(1) == "mip" ? kFrameMip : std::atoi(arg(1).c_str()));
    } else if (cmd == "wait-open") {
      if (opening_.valid()) {
        --pc_;  // poll again next frame
        return;
      }
    } else if (cmd == "grow") {  // grow to N voxels in total (one step), then wait-idle
      if (!selectedSeedling()) return fail(where + ": no seedling selected");
      growSelected(GrowCommand::Step, int64_t(num(1)));
      waitFrames_ = 1;
      return;
    } else if (cmd == "grow-start") {
      if (!selectedSeedling()) return fail(where + ": no seedling selected");
      if (w.size() > 1) playback_.voxelsPerFrame = int(num(1));
      growSelected(GrowCommand::Grow, 0);
    } else if (cmd == "grow-pause") {
      wb_->grow(GrowRequest{GrowCommand::Pause});
    } else if (cmd == "scrub") {
      GrowRequest g{GrowCommand::Scrub, selectedSeedling_};
      g.scrubStep = int64_t(num(1));
      wb_->grow(g);
      waitFrames_ = 1;
      return;
    } else if (cmd == "save-live-image") {
      Status s = writeImage(live_.read(), arg(1));
      if (!s) return fail(where + ": " + s.error().message());
    } else if (cmd == "tf-import" || cmd == "tf-export") {
      tfPresetFile_.path = arg(1);  // as if typed into the TF panel's preset field, then its button
      if (!tfPreset(cmd == "tf-import" ? ui::TfPresetAction::Import : ui::TfPresetAction::Export))
        return fail(where + ": " + tfPresetFile_.status);
    } else if (cmd == "screenshot") {
      if (Result<ImageFormat> f = imageFormatFor(arg(1)); !f) return fail(where + ": " + f.error().message());
      pendingScreenshot_ = arg(1);
      return;
    } else if (cmd == "press-save") {  // as File > Save: a failure shows in the status line, the script goes on
      save(arg(1));
    } else if (cmd == "save-session") {
      if (!save(arg(1))) return fail(where + ": " + status_);
    } else if (cmd == "print-status") {
      const WorkerStatus st = wb_->status();
      const int sel = selectedSeedling_;
      const bool known = sel >= 0 && sel < int(st.seedlings.size());
      nlohmann::json j = {{"timeline", known ? st.seedlings[sel].timelineSteps : 0},
                          {"shown", known ? st.seedlings[sel].shownStep : 0},
                          {"seeds", edit_.seeds.size()},
                          {"seedlings", edit_.seedlings.size()},
                          {"selectedSeedling", sel},
                          {"framesRecorded", st.framesRecorded},
                          {"recordStatus", st.recordStatus},
                          {"volume", wb_->loaded().volume->name()},
                          {"frame", wb_->loaded().volume->frames().chosen},
                          {"mode", renderModeName(edit_.renderMode)},
                          {"dirty", dirty()},
                          {"status", status_},
                          {"error", st.error},
                          {"building", st.building},
                          {"buildFraction", st.buildFraction},
                          {"livePreviewRows", uploadedPreviewRows_}};
      const glm::ivec3 c = slices_.crosshair;  // the slice views (0-based voxel; -1: not drawn yet)
      const Volume& vol = *wb_->loaded().volume;
      j["slices"] = {{"window", slices_.wl.window},
                     {"valueRange", vol.maxValue() - vol.minValue()},
                     {"level", slices_.wl.level},
                     {"crosshair", {c.x, c.y, c.z}},
                     {"axial", slices_.sliceOf(SliceAxis::Axial)},
                     {"coronal", slices_.sliceOf(SliceAxis::Coronal)},
                     {"sagittal", slices_.sliceOf(SliceAxis::Sagittal)},
                     {"axialZoom", slices_.zoomOf(SliceAxis::Axial)},
                     {"axialCentre", {slices_.centreOf(SliceAxis::Axial).x, slices_.centreOf(SliceAxis::Axial).y}}};
      nlohmann::json memory = nlohmann::json::array();
      for (const NamedBytes& r : shownMemory_) memory.push_back({{"name", r.name}, {"bytes", r.bytes}});
      j["memory"] = memory;
      j["memoryBudget"] = edit_.memoryBudgetBytes;
      if (hover_)
        j["hover"] = {{"pixel", {hover_->pixel.x, hover_->pixel.y}},
                      {"voxel", {hover_->voxel.x, hover_->voxel.y, hover_->voxel.z}},
                      {"ras", {hover_->rasMm.x, hover_->rasMm.y, hover_->rasMm.z}},
                      {"value", hover_->value},
                      {"depthMm", hover_->depthMm},
                      {"opacity", hover_->opacity},
                      {"seedlings", hover_->seedlings}};
      std::printf("%s\n", j.dump().c_str());
      std::fflush(stdout);
    } else if (cmd == "bench-phase") {
      if (!benchPhases_.empty() && benchPhases_.back().endS == 0) benchPhases_.back().endS = secondsNow();
      benchPhases_.push_back(BenchPhase{arg(1), {}, {}, secondsNow(), 0});
    } else if (cmd == "bench-end") {
      if (!benchPhases_.empty()) benchPhases_.back().endS = secondsNow();
    } else if (cmd == "bench-drag") {
      benchDragFrames_ = int(num(1));
      return;
    } else if (cmd == "bench-grow") {
      Seedling* sl = selectedSeedling();
      if (!sl) return fail(where + ": no seedling selected");
      wb_->grow(GrowRequest{GrowCommand::Grow, selectedSeedling_, sl->growth, int(num(2))});
      benchGrowFrames_ = int(num(1));
      return;
    } else if (cmd == "bench-scrub") {
      benchScrubFrames_ = int(num(1));
      const WorkerStatus st = wb_->status();
      benchScrubTotal_ = selectedSeedling_ >= 0 && selectedSeedling_ < int(st.seedlings.size())
                             ? int(st.seedlings[selectedSeedling_].timelineSteps)
                             : 0;
      return;
    } else if (cmd == "bench-sweep") {
      benchSweepFrames_ = benchSweepLength_ = int(num(1));
      const WorkerStatus st = wb_->status();
      benchScrubTotal_ = selectedSeedling_ >= 0 && selectedSeedling_ < int(st.seedlings.size())
                             ? int(st.seedlings[selectedSeedling_].timelineSteps)
                             : 0;
      return;
    } else if (cmd == "bench-print") {
      nlohmann::json j;
      j["image"] = {edit_.camera.width, edit_.camera.height};
      for (const BenchPhase& p : benchPhases_) {
        std::vector<double> intervals;
        for (size_t i = 1; i < p.imageTimes.size(); ++i)
          intervals.push_back(1000.0 * (p.imageTimes[i] - p.imageTimes[i - 1]));
        j[p.name] = {{"frames", p.frameMs.size()},
                     {"frame_ms_median", percentile(p.frameMs, 0.5)},
                     {"frame_ms_p95", percentile(p.frameMs, 0.95)},
                     {"image_updates", p.imageTimes.size()},
                     {"image_interval_ms_median", percentile(intervals, 0.5)},
                     {"image_interval_ms_p95", percentile(intervals, 0.95)},
                     {"seconds", p.endS - p.startS}};
      }
      const WorkerStatus st = wb_->status();
      j["grown_voxels"] = selectedSeedling_ >= 0 && selectedSeedling_ < int(st.seedlings.size())
                              ? st.seedlings[selectedSeedling_].timelineSteps
                              : 0;
      std::printf("%s\n", j.dump(2).c_str());
      std::fflush(stdout);
    } else if (cmd == "press-quit") {  // as File > Quit: asks when there are unsaved changes
      requestQuit();
    } else if (cmd == "press-record") {  // as the record button: asks before overwriting FILE
      playback_.videoFile = arg(1);
      std::error_code ec;
      const std::filesystem::path file = std::filesystem::absolute(arg(1), ec);
      if (std::filesystem::exists(file, ec)) {
        overwriteFile_ = file;
        askOverwrite_ = true;
      } else {
        startRecording(file);
      }
    } else if (cmd == "quit") {
      quit_ = true;
      return;
    } else if (const ScriptStep f = runFileCommand(w); f == ScriptStep::Again) {
      --pc_;
      return;
    } else if (f == ScriptStep::NotMine) {
      return fail(where + ": unknown command");
    }
  }
}

}  // namespace seed::gui
