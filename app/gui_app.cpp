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

namespace seed::gui {
namespace {

const char* kPanelNames[kPanelCount] = {"Session",  "Transfer function", "Matte",
                                        "Priority", "Seedling playback", "Cache statistics"};

double secondsNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const size_t k = std::min(v.size() - 1, size_t(std::llround(p * double(v.size() - 1))));
  return v[k];
}

// A vertical splitter between two columns: drag to change `width` (sign = +1 grows to the right).
void splitter(const char* id, float height, float& width, float sign, float lo, float hi) {
  ImGui::SameLine(0, 0);
  ImGui::InvisibleButton(id, ImVec2(6, height));
  if (ImGui::IsItemActive()) width = std::clamp(width + sign * ImGui::GetIO().MouseDelta.x, lo, hi);
  const ImU32 col =
      ImGui::IsItemHovered() || ImGui::IsItemActive() ? IM_COL32(120, 120, 160, 255) : IM_COL32(50, 50, 60, 255);
  ImGui::GetWindowDrawList()->AddRectFilled(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(), col);
  if (ImGui::IsItemHovered()) ImGui::SetMouseCursor(ImGuiMouseCursor_ResizeEW);
  ImGui::SameLine(0, 0);
}

}  // namespace

std::filesystem::path configDir() {
  if (const char* d = std::getenv("SEEDLINGS_CONFIG_DIR")) return d;
  if (const char* x = std::getenv("XDG_CONFIG_HOME")) return std::filesystem::path(x) / "seedlings";
  if (const char* h = std::getenv("HOME")) return std::filesystem::path(h) / ".config" / "seedlings";
  return ".seedlings";
}

Layout loadLayout(const std::filesystem::path& file) {
  Layout l;
  std::ifstream in(file);
  if (!in) return l;
  try {
    const nlohmann::json j = nlohmann::json::parse(in);
    l.leftWidth = j.value("leftWidth", l.leftWidth);
    l.rightWidth = j.value("rightWidth", l.rightWidth);
    l.pickerFraction = std::clamp(j.value("pickerFraction", l.pickerFraction), 0.1f, 0.9f);
    if (j.contains("show"))
      for (int p = 0; p < kPanelCount; ++p) l.show[p] = j["show"].value(kPanelNames[p], true);
  } catch (const std::exception&) {
    return Layout{};
  }
  return l;
}

void saveLayout(const Layout& l, const std::filesystem::path& file) {
  nlohmann::json j = {{"leftWidth", l.leftWidth}, {"rightWidth", l.rightWidth}, {"pickerFraction", l.pickerFraction}};
  for (int p = 0; p < kPanelCount; ++p) j["show"][kPanelNames[p]] = l.show[p];
  std::error_code ec;
  std::filesystem::create_directories(file.parent_path(), ec);
  std::ofstream(file) << j.dump(2) << "\n";
}

Result<std::vector<ScriptLine>> readScript(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Error{file.string(), "", "cannot open script"};
  std::vector<ScriptLine> out;
  std::string line;
  for (int n = 1; std::getline(in, line); ++n) {
    std::istringstream ss(line);
    ScriptLine s{n, {}};
    for (std::string w; ss >> w;) {
      if (w[0] == '#') break;
      s.words.push_back(w);
    }
    if (!s.words.empty()) out.push_back(std::move(s));
  }
  return out;
}

GuiApp::GuiApp(std::unique_ptr<Workbench> wb, Layout layout) : layout_(layout) { adopt(std::move(wb)); }

void GuiApp::adopt(std::unique_ptr<Workbench> wb) {
  isoWorker_.reset();  // its thread reads the old volume
  wb_ = std::move(wb);
  edit_ = wb_->loaded().session;
  isoWorker_ = std::make_unique<IsosurfaceWorker>(wb_->loaded().volume);
  picker_.invalidate();
  uploadedVersion_ = uploadedRequest_ = postedVersion_ = 0;
  seedlingMarkers_.clear();
  matteKind_ = ui::MatteKind::SeedSphere;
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
  selectedSeed_ = edit_.seeds.empty() ? -1 : 0;
  selectedSeedling_ = edit_.seedlings.empty() ? -1 : 0;
}

void GuiApp::open(const std::string& path) {
  if (opening_.valid()) {
    status_ = "still opening " + openingPath_;
    return;
  }
  openingPath_ = path;
  status_ = "opening " + path + "...";
  opening_ = std::async(std::launch::async, [path] { return Workbench::open(path); });
}

void GuiApp::pollOpen() {
  if (!opening_.valid() || opening_.wait_for(std::chrono::seconds(0)) != std::future_status::ready) return;
  Result<std::unique_ptr<Workbench>> r = opening_.get();
  if (!r) {
    const Error& e = r.error();
    status_ = "open failed: " + e.message();
    return;
  }
  adopt(std::move(*r));
  status_ = "opened " + openingPath_;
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

GuiApp::~GuiApp() = default;

RenderRequest GuiApp::request() const {
  RenderRequest r{edit_.camera, edit_.sampling, edit_.shading, MapSettings{edit_.activeTf(), {}, {}}};
  if (matteKind_ == ui::MatteKind::SeedSphere)
    r.maps.seeds = edit_.seeds;
  else
    for (const Seedling& s : edit_.seedlings) r.maps.seedlings.push_back(s.matte);
  return r;
}

void GuiApp::plantSeed(glm::vec3 voxel) {
  Seed s;
  s.positionVoxel = voxel;
  s.radiusMm = std::min(s.radiusMm, 0.25f * float(glm::length(glm::vec3(wb_->loaded().volume->geometry().dims) *
                                                              wb_->sampler().spacingMm())));
  edit_.seeds.push_back(s);
  selectedSeed_ = int(edit_.seeds.size()) - 1;
  status_ = "seed planted (Seedling playback > add seedling grows from it)";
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
      bool cameraChanged = false;
      switch (ui::editSession("session", sessionPanel_, edit_.camera, cameraChanged, view)) {
        case ui::SessionAction::Save: {
          Status s = saveSession(wb_->sessionForSave(edit_), sessionPanel_.savePath);
          status_ = s ? "saved " + sessionPanel_.savePath : s.error().message();
          break;
        }
        case ui::SessionAction::Open:
          open(sessionPanel_.openPath);
          break;
        case ui::SessionAction::Rebuild:
          wb_->rebuild();
          break;
        case ui::SessionAction::CancelBuild:
          wb_->cancelBuild();
          break;
        case ui::SessionAction::None:
          break;
      }
      break;
    }
    case kTfPanel: {
      if (ImGui::BeginCombo("active", edit_.activeTransferFunction.c_str())) {
        for (const auto& [name, tf] : edit_.transferFunctions)
          if (ImGui::Selectable(name.c_str(), name == edit_.activeTransferFunction))
            edit_.activeTransferFunction = name;
        ImGui::EndCombo();
      }
      TransferFunction& tf = edit_.transferFunctions[edit_.activeTransferFunction];
      ui::chooseTfPreset("presets", tf, lo, hi);
      ui::editTransferFunction("tf", tf, vol.histogram(), tfState_);
      if (ui::editTransparentRange("transparent", edit_.sampling.transparent, lo, hi) || wb_->needsRebuild(request()))
        ImGui::TextColored(ImVec4(1, 0.7f, 0.2f, 1), "the cache will be rebuilt (Session > rebuild cache)");
      break;
    }
    case kMattePanel: {
      SeedlingMatte none;
      Seedling* sl = selectedSeedling();
      ui::editMattes(matteKind_, edit_.seeds, selectedSeed_,
                     0.5f * float(st.view ? st.view->boundingRadiusMm() * 2 : 100), sl ? sl->matte : none,
                     st.maxDistanceMm > 0 ? st.maxDistanceMm : edit_.seedlingMaxDistanceMm);
      if (matteKind_ == ui::MatteKind::Seedling)
        ImGui::TextDisabled(sl ? "(seedling %d)" : "(no seedling selected)", selectedSeedling_);
      break;
    }
    case kPriorityPanel:
      if (Seedling* sl = selectedSeedling()) {
        ImGui::Text("seedling %d%s", selectedSeedling_,
                    st.hasVesselness ? "" : "  (vesselness computed when weighted)");
        ui::editGrowthSettings("priority", sl->growth, lo, hi, true);
      } else {
        ImGui::TextDisabled("no seedling selected (Seedling playback > add seedling)");
      }
      break;
    case kPlaybackPanel: {
      ui::PlaybackView v;
      const int sel = selectedSeedling_;
      const bool known = sel >= 0 && sel < int(st.seedlings.size());
      v.timelineSteps = known ? st.seedlings[sel].timelineSteps : 0;
      v.shownStep = known ? st.seedlings[sel].shownStep : 0;
      v.growing = st.growing && st.growingSeedling == sel;
      v.canGrow = known;
      v.recording = st.recording;
      v.status = st.growthStatus;
      v.recordStatus = st.recordStatus;
      GrowRequest g;
      g.seedling = sel;
      if (Seedling* sl = selectedSeedling()) g.settings = sl->growth;
      g.voxelsPerStep = playback_.voxelsPerFrame;
      switch (ui::editPlayback("playback", playback_, v)) {
        case ui::PlaybackAction::Grow:
          g.command = GrowCommand::Grow;
          matteKind_ = ui::MatteKind::Seedling;
          break;
        case ui::PlaybackAction::Pause:
          g.command = GrowCommand::Pause;
          break;
        case ui::PlaybackAction::Step:
          g.command = GrowCommand::Step;
          matteKind_ = ui::MatteKind::Seedling;
          break;
        case ui::PlaybackAction::Reset:
          g.command = GrowCommand::Reset;
          break;
        case ui::PlaybackAction::Scrub:
          g.command = GrowCommand::Scrub;
          g.scrubStep = playback_.scrubStep;
          break;
        case ui::PlaybackAction::RecordStart:
          g.command = GrowCommand::RecordStart;
          g.videoFile = playback_.videoFile;
          break;
        case ui::PlaybackAction::RecordStop:
          g.command = GrowCommand::RecordStop;
          break;
        case ui::PlaybackAction::None:
          break;
      }
      if (g.command != GrowCommand::None) wb_->grow(g);
      ImGui::Separator();
      std::vector<int64_t> voxels;
      for (const SeedlingStatus& s : st.seedlings) voxels.push_back(s.shownStep);
      seedlingAction(
          ui::editSeedlingList("seedlings", edit_.seedlings, selectedSeedling_, voxels, prototypeSeedling()));
      break;
    }
    case kStatsPanel: {
      ui::StageTimings t;
      t.castMs = st.castMs;
      t.distanceMs = st.distanceMs;
      t.compositeMs = st.compositeMs;
      t.raysTouched = st.raysTouched;
      const std::vector<double> recent(frameMs_.begin(), frameMs_.end());
      t.frameMs = recent.empty() ? 0 : recent.back();
      t.frameMedianMs = percentile(recent, 0.5);
      t.frameP95Ms = percentile(recent, 0.95);
      ui::showCacheStats(st.stats ? &*st.stats : nullptr, t);
      uint64_t mv = 0;
      double ms = 0;
      auto mesh = isoWorker_->mesh(&mv, &ms);
      ImGui::Text("isosurface %zu triangles, %.1f ms%s", mesh ? mesh->triangleCount() : size_t(0), ms,
                  isoWorker_->busy() ? " (extracting)" : "");
      break;
    }
    case kPanelCount:
      break;
  }
}

void GuiApp::drawPanels(Panel first, Panel last) {
  for (int p = first; p <= last; ++p) {
    if (!layout_.show[p]) continue;
    ImGui::PushID(p);
    if (ImGui::CollapsingHeader(kPanelNames[p], ImGuiTreeNodeFlags_DefaultOpen)) drawPanel(Panel(p));
    ImGui::PopID();
  }
}

void GuiApp::drawPicker(ImVec2 size) {
  ImGui::SetNextItemWidth(std::min(200.0f, size.x * 0.3f));
  const Volume& vol = *wb_->loaded().volume;
  bool isoChanged = ImGui::SliderFloat("iso", &iso_.isoValue, float(vol.minValue()), float(vol.maxValue()), "%.4g");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::min(120.0f, size.x * 0.2f));
  isoChanged |= ImGui::SliderInt("res", &iso_.resolution, 16, 192);
  if (isoChanged) isoWorker_->request(iso_);
  ImGui::SameLine();
  ImGui::SetNextItemWidth(std::min(160.0f, size.x * 0.25f));
  ImGui::SliderFloat("slice depth", &picker_.slice.depth, 0.0f, 1.0f, "%.3f");
  const WorkerStatus st = wb_->status();
  uint64_t meshVersion = 0;
  const std::shared_ptr<const Mesh> mesh = isoWorker_->mesh(&meshVersion);
  PickerInput in;
  in.sampler = &wb_->sampler();
  in.renderView = st.view ? &*st.view : nullptr;
  in.seeds = &edit_.seeds;
  in.seedlingVoxels = &seedlingMarkers_;
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const std::optional<SlicePick> pick =
      picker_.draw("picker", ImVec2(avail.x, avail.y - 4), in, mesh.get(), meshVersion);
  if (pick) plantSeed(pick->voxel);
}

void GuiApp::drawLive(ImVec2 size) {
  const WorkerStatus st = wb_->status();
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  if (!live_.id()) {
    ImGui::Text(st.building ? "%s... %.0f%%" : "no image yet", st.task.c_str(), 100.0 * st.buildFraction);
    return;
  }
  const float aspect = float(live_.width()) / float(std::max(1, live_.height()));
  ImVec2 s(avail.x, avail.x / aspect);
  if (s.y > avail.y - 20) s = ImVec2((avail.y - 20) * aspect, avail.y - 20);
  liveMin_ = ImGui::GetCursorScreenPos();
  liveSize_ = s;
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(live_.id())), s);
  ImDrawList* dl = ImGui::GetWindowDrawList();
  const glm::vec3 spacing = wb_->sampler().spacingMm();
  const float scale = s.x / float(std::max(1, live_.width()));
  const bool preview = wb_->latest().preview;
  if (!st.view || preview) {
    ImGui::Text("%dx%d  preview: %s... %.0f%%", live_.width(), live_.height(), st.task.c_str(),
                100.0 * st.buildFraction);
    return;
  }
  auto screen = [&](glm::vec3 voxel) {
    const glm::vec3 q = st.view->project(voxel * spacing);
    return ImVec2(liveMin_.x + q.x * scale, liveMin_.y + q.y * scale);
  };
  for (const Seed& seed : edit_.seeds)
    dl->AddCircle(screen(seed.positionVoxel), 7.0f, IM_COL32(60, 255, 120, 255), 16, 2.0f);
  if (ImGui::IsItemHovered()) {
    const ImVec2 m = ImGui::GetIO().MousePos;
    const int x = int((m.x - liveMin_.x) / scale), y = int((m.y - liveMin_.y) / scale);
    const Workbench::Probe p = wb_->probe(*st.view, edit_.sampling, edit_.activeTf(), x, y);
    if (p.hit)
      ImGui::SetTooltip("pixel (%d, %d)\nvalue %.4g\ndepth %.1f mm\nvoxel (%.1f, %.1f, %.1f)", x, y, p.value, p.depthMm,
                        p.voxel.x, p.voxel.y, p.voxel.z);
  }
  ImGui::Text("%dx%d  %s", live_.width(), live_.height(), st.building ? "rebuilding..." : "");
}

void GuiApp::draw() {
  const auto now = Clock::now();
  const double frameMs = std::chrono::duration<double, std::milli>(now - lastFrame_).count();
  lastFrame_ = now;
  if (frameIndex_++ > 0) {
    frameMs_.push_back(frameMs);
    if (frameMs_.size() > 240) frameMs_.pop_front();
    if (!benchPhases_.empty() && benchPhases_.back().endS == 0) benchPhases_.back().frameMs.push_back(frameMs);
  }
  pollOpen();
  runScript();

  postedVersion_ = wb_->post(request());
  const PublishedImage img = wb_->latest();
  if (img.image && img.version != uploadedVersion_) {
    live_.upload(*img.image);
    uploadedVersion_ = img.version;
    uploadedRequest_ = img.requestVersion;
    if (!benchPhases_.empty() && benchPhases_.back().endS == 0) benchPhases_.back().imageTimes.push_back(secondsNow());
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
    if (ImGui::BeginMenu("File")) {
      if (ImGui::MenuItem("Save session")) {
        Status s = saveSession(wb_->sessionForSave(edit_), sessionPanel_.savePath);
        status_ = s ? "saved " + sessionPanel_.savePath : s.error().message();
      }
      if (ImGui::MenuItem("Quit")) quit_ = true;
      ImGui::EndMenu();
    }
    if (ImGui::BeginMenu("View")) {
      for (int p = 0; p < kPanelCount; ++p) ImGui::MenuItem(kPanelNames[p], nullptr, &layout_.show[p]);
      if (ImGui::MenuItem("Reset layout")) layout_ = Layout{};
      ImGui::EndMenu();
    }
    ImGui::TextDisabled("  %s  %dx%dx%d", wb_->loaded().volume->name().c_str(), wb_->loaded().volume->dims().x,
                        wb_->loaded().volume->dims().y, wb_->loaded().volume->dims().z);
    ImGui::EndMenuBar();
  }
  const ImVec2 avail = ImGui::GetContentRegionAvail();
  const float h = avail.y;
  const bool anyLeft = layout_.show[kSessionPanel] || layout_.show[kTfPanel] || layout_.show[kMattePanel];
  const bool anyRight = layout_.show[kPriorityPanel] || layout_.show[kPlaybackPanel] || layout_.show[kStatsPanel];
  if (anyLeft) {
    ImGui::BeginChild("left", ImVec2(layout_.leftWidth, h), true);
    drawPanels(kSessionPanel, kMattePanel);
    ImGui::EndChild();
    splitter("##split-left", h, layout_.leftWidth, +1, 200, avail.x * 0.5f);
  }
  const float rightW = anyRight ? layout_.rightWidth + 6 : 0;
  const float centerW = std::max(100.0f, ImGui::GetContentRegionAvail().x - rightW);
  const float pickerW = std::max(50.0f, (centerW - 6) * layout_.pickerFraction);
  ImGui::BeginChild("picker", ImVec2(pickerW, h), true,
                    ImGuiWindowFlags_NoScrollbar | ImGuiWindowFlags_NoScrollWithMouse);
  drawPicker(ImVec2(pickerW, h));
  ImGui::EndChild();
  float pw = pickerW;
  splitter("##split-center", h, pw, +1, 50, centerW - 50);
  layout_.pickerFraction = std::clamp(pw / std::max(1.0f, centerW - 6), 0.1f, 0.9f);
  ImGui::BeginChild("live", ImVec2(centerW - 6 - pickerW, h), true, ImGuiWindowFlags_NoScrollbar);
  drawLive(ImVec2(centerW - 6 - pickerW, h));
  ImGui::EndChild();
  if (anyRight) {
    splitter("##split-right", h, layout_.rightWidth, -1, 200, avail.x * 0.5f);
    ImGui::BeginChild("right", ImVec2(0, h), true);
    drawPanels(kPriorityPanel, kStatsPanel);
    ImGui::EndChild();
  }
  ImGui::End();
}

// ---- Scripted actions (tests, --bench-ui) ----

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

void GuiApp::afterRender(int width, int height) {
  if (pendingScreenshot_.empty()) return;
  Status s = writeFramebufferPng(width, height, pendingScreenshot_);
  if (!s) fail(s.error().message());
  pendingScreenshot_.clear();
}

void GuiApp::runScript() {
  // Per-frame bench actions.
  if (benchDragFrames_ > 0) {
    TransferFunction& tf = edit_.transferFunctions[edit_.activeTransferFunction];
    if (!tf.opacity.empty()) {
      OpacityPoint& p = tf.opacity[tf.opacity.size() / 2];
      p.opacity = std::clamp(0.5f + 0.4f * std::sin(0.2f * float(benchDragFrames_)), 0.0f, 1.0f);
    }
    --benchDragFrames_;
    return;
  }
  if (benchGrowFrames_ > 0) {
    if (--benchGrowFrames_ == 0) wb_->grow(GrowRequest{GrowCommand::Pause});
    return;
  }
  if (benchScrubFrames_ > 0) {
    GrowRequest g{GrowCommand::Scrub, selectedSeedling_};
    g.scrubStep = int64_t(benchScrubTotal_) * (benchScrubFrames_ % 30) / 30;
    wb_->grow(g);
    --benchScrubFrames_;
    return;
  }
  if (benchSweepFrames_ > 0) {
    GrowRequest g{GrowCommand::Scrub, selectedSeedling_};
    const double f = double(benchSweepFrames_) / double(std::max(1, benchSweepLength_));  // 1 -> 0
    g.scrubStep = int64_t(double(benchScrubTotal_) * std::abs(2.0 * f - 1.0));
    wb_->grow(g);
    --benchSweepFrames_;
    return;
  }
  if (clickPhase_ >= 0) return;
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
        waiting_ = true;
        waitStart_ = Clock::now();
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
    } else if (cmd == "picker-rotate") {
      picker_.azimuthDeg = float(num(1));
      picker_.elevationDeg = float(num(2));
    } else if (cmd == "matte") {
      matteKind_ = arg(1) == "seedling" ? ui::MatteKind::Seedling : ui::MatteKind::SeedSphere;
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
      GrowRequest g{GrowCommand::RecordStart};
      g.videoFile = arg(1);
      wb_->grow(g);
      waitFrames_ = 1;
      return;
    } else if (cmd == "record-stop") {
      wb_->grow(GrowRequest{GrowCommand::RecordStop});
      waitFrames_ = 1;
      return;
    } else if (cmd == "open") {
      open(arg(1));
    } else if (cmd == "wait-open") {
      if (opening_.valid()) {
        --pc_;  // poll again next frame
        return;
      }
    } else if (cmd == "grow") {  // grow to N voxels in total (one step), then wait-idle
      Seedling* sl = selectedSeedling();
      if (!sl) return fail(where + ": no seedling selected");
      matteKind_ = ui::MatteKind::Seedling;
      GrowRequest g{GrowCommand::Step, selectedSeedling_, sl->growth, playback_.voxelsPerFrame, int64_t(num(1))};
      wb_->grow(g);
      waitFrames_ = 1;
      return;
    } else if (cmd == "grow-start") {
      matteKind_ = ui::MatteKind::Seedling;
      Seedling* sl = selectedSeedling();
      if (!sl) return fail(where + ": no seedling selected");
      wb_->grow(GrowRequest{GrowCommand::Grow, selectedSeedling_, sl->growth,
                            w.size() > 1 ? int(num(1)) : playback_.voxelsPerFrame});
    } else if (cmd == "grow-pause") {
      wb_->grow(GrowRequest{GrowCommand::Pause});
    } else if (cmd == "scrub") {
      GrowRequest g{GrowCommand::Scrub, selectedSeedling_};
      g.scrubStep = int64_t(num(1));
      wb_->grow(g);
      waitFrames_ = 1;
      return;
    } else if (cmd == "save-live-image") {
      Status s = writePng(live_.read(), arg(1));
      if (!s) return fail(where + ": " + s.error().message());
    } else if (cmd == "screenshot") {
      pendingScreenshot_ = arg(1);
      return;
    } else if (cmd == "save-session") {
      Status s = saveSession(wb_->sessionForSave(edit_), arg(1));
      if (!s) return fail(where + ": " + s.error().message());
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
                          {"status", status_},
                          {"error", st.error}};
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
      matteKind_ = ui::MatteKind::Seedling;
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
    } else if (cmd == "quit") {
      quit_ = true;
      return;
    } else {
      return fail(where + ": unknown command");
    }
  }
}

}  // namespace seed::gui
