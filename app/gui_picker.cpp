// SPDX-License-Identifier: MIT
#include "app/gui_picker.h"
#include "app/gui_slices.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace seed::gui {
namespace {

const char* kMeshVs = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
uniform mat4 clipFromMm;
out vec3 vPos;
out vec3 vNormal;
void main() { gl_Position = clipFromMm * vec4(position, 1.0); vPos = position; vNormal = normal; }
)";
// White away from the slice, red where it cuts the surface (paper section 3).
const char* kMeshFs = R"(#version 330 core
in vec3 vPos;
in vec3 vNormal;
uniform vec3 sliceCenter, sliceNormal, towardEye;
uniform float bandMm;
out vec4 color;
void main() {
  float d = abs(dot(vPos - sliceCenter, sliceNormal));
  float t = smoothstep(0.0, bandMm, d);
  vec3 base = mix(vec3(1.0, 0.12, 0.08), vec3(0.92), t);
  float light = 0.25 + 0.75 * abs(dot(normalize(vNormal), towardEye));
  color = vec4(base * light, 1.0);
}
)";
const char* kSliceVs = R"(#version 330 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec2 st;
uniform mat4 clipFromMm;
out vec2 vSt;
void main() { gl_Position = clipFromMm * vec4(position, 1.0); vSt = st; }
)";
// Screen door: every other pixel is left out so the isosurface behind stays visible.
const char* kSliceFs = R"(#version 330 core
in vec2 vSt;
uniform sampler2D data;
out vec4 color;
void main() {
  vec4 d = texture(data, vSt);
  if (d.a < 0.5) discard;
  if (((int(gl_FragCoord.x) + int(gl_FragCoord.y)) & 1) == 0) discard;
  color = vec4(d.r * 0.95 + 0.05, d.r * 0.95 + 0.05, d.r + 0.1, 1.0);
}
)";

// The picker view's affine map from volume mm to GL clip space, built from ViewGeometry::project
// so GL drawing, markers and picking agree exactly.
void clipFromMm(const ViewGeometry& v, float out[16]) {
  const glm::vec3 o = v.project(glm::vec3(0.0f));
  const float w = float(v.width()), h = float(v.height());
  const float dc = v.project(v.centerMm()).z, range = 1.5f * v.boundingRadiusMm();
  auto toClip = [&](glm::vec3 p, float wCoord) {
    // p is a projected point (px, py, depth) or a difference of two (wCoord 0).
    return glm::vec4(2.0f * p.x / w - wCoord, wCoord - 2.0f * p.y / h, (p.z - wCoord * dc) / range, wCoord);
  };
  const glm::vec4 cols[4] = {toClip(v.project(glm::vec3(1, 0, 0)) - o, 0), toClip(v.project(glm::vec3(0, 1, 0)) - o, 0),
                             toClip(v.project(glm::vec3(0, 0, 1)) - o, 0), toClip(o, 1)};
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out[c * 4 + r] = cols[c][r];
}

}  // namespace

IsosurfaceWorker::IsosurfaceWorker(std::shared_ptr<const Volume> volume) : volume_(std::move(volume)) {
  thread_ = std::thread([this] { run(); });
}

IsosurfaceWorker::~IsosurfaceWorker() {
  {
    std::lock_guard lk(m_);
    quit_ = true;
    progress_.cancel = true;
  }
  cv_.notify_all();
  thread_.join();
}

void IsosurfaceWorker::request(const IsosurfaceSettings& s) {
  std::lock_guard lk(m_);
  pending_ = s;
  progress_.cancel = true;  // the newest request wins
  cv_.notify_all();
}

std::shared_ptr<const Mesh> IsosurfaceWorker::mesh(uint64_t* version, double* ms) const {
  std::lock_guard lk(m_);
  if (version) *version = version_;
  if (ms) *ms = ms_;
  return mesh_;
}

void IsosurfaceWorker::run() {
  for (;;) {
    IsosurfaceSettings s;
    {
      std::unique_lock lk(m_);
      cv_.wait(lk, [&] { return quit_ || pending_; });
      if (quit_) return;
      s = *pending_;
      pending_.reset();
      progress_.cancel = false;
      busy_ = true;
    }
    const auto start = std::chrono::steady_clock::now();
    auto mesh = std::make_shared<Mesh>(extractIsosurface(*volume_, s, 1, &progress_));
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    std::lock_guard lk(m_);
    busy_ = false;
    if (!progress_.cancel) {
      mesh_ = std::move(mesh);
      ++version_;
      ms_ = ms;
    }
  }
}

void PickerView::ensureGl() {
  if (meshProgram_) return;
  meshProgram_ = buildProgram(kMeshVs, kMeshFs);
  sliceProgram_ = buildProgram(kSliceVs, kSliceFs);
  glGenVertexArrays(1, &meshVao_);
  glGenBuffers(1, &meshVbo_);
  glGenBuffers(1, &meshIbo_);
  glGenVertexArrays(1, &sliceVao_);
  glGenBuffers(1, &sliceVbo_);
  glGenTextures(1, &sliceTex_);
  glBindTexture(GL_TEXTURE_2D, sliceTex_);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

void PickerView::render(const ViewGeometry& pv, const PickerInput& in, const Mesh* mesh, uint64_t meshVersion) {
  ensureGl();
  const SliceGeometry sg = sliceGeometry(*in.renderView, slice);
  constexpr int kTex = kSliceTexels;
  const bool resample = !(slice == sampledSlice_) || !(in.renderView->pose() == sampledPose_);
  if (resample) {
    sampled_ = sampleSlice(*in.sampler, sg, kTex, kTex);
    sampledSlice_ = slice;
    sampledPose_ = in.renderView->pose();
  }
  // The slice views' window/level (the full range without one); re-coloured, not re-sampled.
  const float lo = in.sampler->minValue(), range = in.sampler->maxValue() - lo;
  const WindowLevel wl = in.window ? *in.window : WindowLevel{std::max(double(range), 1e-6), lo + 0.5 * range};
  if (resample || shownWindow_ != wl) {
    std::vector<uint8_t> rgba(size_t(kTex) * kTex * 4);
    for (size_t i = 0; i < sampled_.size(); ++i) {
      const uint8_t g = windowedGrey(double(lo) + double(sampled_[i].x) * range, wl);
      rgba[4 * i] = rgba[4 * i + 1] = rgba[4 * i + 2] = g;
      rgba[4 * i + 3] = sampled_[i].y > 0.5f ? 255 : 0;
    }
    glBindTexture(GL_TEXTURE_2D, sliceTex_);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, kTex, kTex, 0, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
    shownWindow_ = wl;
  }
  if (mesh && meshVersion != uploadedMesh_) {
    std::vector<float> interleaved(mesh->positionsMm.size() * 6);
    for (size_t i = 0; i < mesh->positionsMm.size(); ++i) {
      const glm::vec3 n = i < mesh->normals.size() ? mesh->normals[i] : glm::vec3(0, 0, 1);
      const float v[6] = {mesh->positionsMm[i].x, mesh->positionsMm[i].y, mesh->positionsMm[i].z, n.x, n.y, n.z};
      std::copy(v, v + 6, &interleaved[6 * i]);
    }
    glBindVertexArray(meshVao_);
    glBindBuffer(GL_ARRAY_BUFFER, meshVbo_);
    glBufferData(GL_ARRAY_BUFFER, GLsizeiptr(interleaved.size() * sizeof(float)), interleaved.data(), GL_STATIC_DRAW);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, meshIbo_);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER, GLsizeiptr(mesh->indices.size() * 4), mesh->indices.data(), GL_STATIC_DRAW);
    meshBytes_ = interleaved.size() * sizeof(float) + mesh->indices.size() * 4;
    glEnableVertexAttribArray(0);
    glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 24, nullptr);
    glEnableVertexAttribArray(1);
    glVertexAttribPointer(1, 3, GL_FLOAT, GL_FALSE, 24, reinterpret_cast<void*>(12));
    glBindVertexArray(0);
    meshIndices_ = GLsizei(mesh->indices.size());
    uploadedMesh_ = meshVersion;
  }
  float m[16];
  clipFromMm(pv, m);
  fbo_.bind();
  glClearColor(0.08f, 0.08f, 0.1f, 1.0f);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glDisable(GL_CULL_FACE);
  glDisable(GL_BLEND);
  glDisable(GL_SCISSOR_TEST);
  if (meshIndices_ > 0) {
    glUseProgram(meshProgram_);
    glUniformMatrix4fv(glGetUniformLocation(meshProgram_, "clipFromMm"), 1, GL_FALSE, m);
    glUniform3fv(glGetUniformLocation(meshProgram_, "sliceCenter"), 1, &sg.centerMm.x);
    glUniform3fv(glGetUniformLocation(meshProgram_, "sliceNormal"), 1, &sg.normalMm.x);
    const glm::vec3 eye = pv.towardEyeMm();
    glUniform3fv(glGetUniformLocation(meshProgram_, "towardEye"), 1, &eye.x);
    glUniform1f(glGetUniformLocation(meshProgram_, "bandMm"), 0.03f * pv.boundingRadiusMm());
    glBindVertexArray(meshVao_);
    glDrawElements(GL_TRIANGLES, meshIndices_, GL_UNSIGNED_INT, nullptr);
  }
  const glm::vec3 corner[4] = {sg.centerMm - sg.halfExtentMm * sg.uMm + sg.halfExtentMm * sg.vMm,
                               sg.centerMm + sg.halfExtentMm * sg.uMm + sg.halfExtentMm * sg.vMm,
                               sg.centerMm - sg.halfExtentMm * sg.uMm - sg.halfExtentMm * sg.vMm,
                               sg.centerMm + sg.halfExtentMm * sg.uMm - sg.halfExtentMm * sg.vMm};
  const glm::vec2 st[4] = {{0, 0}, {1, 0}, {0, 1}, {1, 1}};
  float quad[4 * 5];
  for (int i = 0; i < 4; ++i) {
    quad[5 * i] = corner[i].x, quad[5 * i + 1] = corner[i].y, quad[5 * i + 2] = corner[i].z;
    quad[5 * i + 3] = st[i].x, quad[5 * i + 4] = st[i].y;
  }
  glUseProgram(sliceProgram_);
  glUniformMatrix4fv(glGetUniformLocation(sliceProgram_, "clipFromMm"), 1, GL_FALSE, m);
  glUniform1i(glGetUniformLocation(sliceProgram_, "data"), 0);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, sliceTex_);
  glBindVertexArray(sliceVao_);
  glBindBuffer(GL_ARRAY_BUFFER, sliceVbo_);
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STREAM_DRAW);
  glEnableVertexAttribArray(0);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 20, nullptr);
  glEnableVertexAttribArray(1);
  glVertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, 20, reinterpret_cast<void*>(12));
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
  glBindVertexArray(0);
  glUseProgram(0);
  glDisable(GL_DEPTH_TEST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

std::optional<SlicePick> PickerView::pickAt(ImVec2 f, const PickerInput& in) const {
  if (!in.renderView || lastSize_.x < 1 || lastSize_.y < 1) return std::nullopt;
  CameraPose p = in.renderView->pose();
  p.projection = Projection::Orthographic;
  p.azimuthDeg += azimuthDeg;
  p.elevationDeg = std::clamp(p.elevationDeg + elevationDeg, -90.0f, 90.0f);
  p.zoom = zoom;
  p.width = int(lastSize_.x);
  p.height = int(lastSize_.y);
  const ViewGeometry pv(p, in.sampler->volume().geometry());
  const SliceGeometry sg = sliceGeometry(*in.renderView, slice);
  // Solve project(c + a u + b v) = mouse for (a, b): the projection is affine.
  const glm::vec3 c = pv.project(sg.centerMm);
  const glm::vec3 du = pv.project(sg.centerMm + sg.uMm) - c, dv = pv.project(sg.centerMm + sg.vMm) - c;
  const glm::vec2 rhs(f.x * lastSize_.x - c.x, f.y * lastSize_.y - c.y);
  const float det = du.x * dv.y - du.y * dv.x;
  if (std::abs(det) < 1e-9f) return std::nullopt;  // slice seen edge-on
  const float a = (rhs.x * dv.y - rhs.y * dv.x) / det, b = (du.x * rhs.y - du.y * rhs.x) / det;
  const glm::vec2 stPick(0.5f + a / (2.0f * sg.halfExtentMm), 0.5f - b / (2.0f * sg.halfExtentMm));
  if (stPick.x < 0 || stPick.x > 1 || stPick.y < 0 || stPick.y > 1) return std::nullopt;
  SlicePick pick = pickOnSlice(sg, in.sampler->volume().geometry(), stPick);
  if (!pick.inside) return std::nullopt;
  return pick;
}

std::optional<SlicePick> PickerView::draw(const char* id, ImVec2 size, const PickerInput& in, const Mesh* mesh,
                                          uint64_t meshVersion) {
  size.x = std::max(16.0f, size.x);
  size.y = std::max(16.0f, size.y);
  lastMin_ = ImGui::GetCursorScreenPos();
  lastSize_ = size;
  std::optional<SlicePick> result;
  if (!in.renderView || !in.sampler) {
    ImGui::Dummy(size);
    return result;
  }
  CameraPose p = in.renderView->pose();
  p.projection = Projection::Orthographic;
  p.azimuthDeg += azimuthDeg;
  p.elevationDeg = std::clamp(p.elevationDeg + elevationDeg, -90.0f, 90.0f);
  p.zoom = zoom;
  p.width = int(size.x);
  p.height = int(size.y);
  const ViewGeometry pv(p, in.sampler->volume().geometry());
  const RenderKey key{p, in.renderView->pose(), slice, mesh ? meshVersion : 0,
                      in.window ? std::optional<WindowLevel>(*in.window) : std::nullopt};
  if (fbo_.width() != p.width || fbo_.height() != p.height || !rendered_ || !(*rendered_ == key)) {
    fbo_.resize(p.width, p.height);
    render(pv, in, mesh, meshVersion);
    rendered_ = key;
  }
  ImGui::Image(reinterpret_cast<ImTextureID>(static_cast<intptr_t>(fbo_.colorTexture())), size, ImVec2(0, 1),
               ImVec2(1, 0));
  ImGui::SetItemAllowOverlap();
  const bool hovered = ImGui::IsItemHovered();
  ImGuiIO& io = ImGui::GetIO();
  if (hovered && io.MouseWheel != 0) slice.depth = std::clamp(slice.depth - 0.02f * io.MouseWheel, 0.0f, 1.0f);
  // The cut-plane handle takes a press on it before the view does (drawn below, with the markers).
  const bool pressedNow = hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left);
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) normalDrag_ = false;
  if (pressedNow && !normalDrag_) {
    pressed_ = true;
    dragged_ = false;
    pressPos_ = io.MousePos;
  }
  if (pressed_ && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const ImVec2 d(io.MousePos.x - pressPos_.x, io.MousePos.y - pressPos_.y);
    if (std::abs(d.x) + std::abs(d.y) > 3.0f) dragged_ = true;
    if (dragged_) {
      azimuthDeg -= 0.4f * io.MouseDelta.x;
      elevationDeg = std::clamp(elevationDeg + 0.4f * io.MouseDelta.y, -90.0f, 90.0f);
    }
  }
  if (pressed_ && ImGui::IsMouseReleased(ImGuiMouseButton_Left)) {
    pressed_ = false;
    if (!dragged_)
      result = pickAt(ImVec2((io.MousePos.x - lastMin_.x) / size.x, (io.MousePos.y - lastMin_.y) / size.y), in);
  }
  // Markers: seeds (rings), seedling voxels (dots), the volume box.
  ImDrawList* dl = ImGui::GetWindowDrawList();
  auto screen = [&](glm::vec3 mm) {
    const glm::vec3 q = pv.project(mm);
    return ImVec2(lastMin_.x + q.x, lastMin_.y + q.y);
  };
  const glm::vec3 lo = pv.boxMinMm(), hi = pv.boxMaxMm();
  for (int e = 0; e < 12; ++e) {
    const int axis = e / 4, a = (e & 1), b = (e >> 1) & 1;
    glm::vec3 p0, p1;
    p0 = p1 = lo;
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    p0[u] = p1[u] = a ? hi[u] : lo[u];
    p0[v] = p1[v] = b ? hi[v] : lo[v];
    p0[axis] = lo[axis];
    p1[axis] = hi[axis];
    dl->AddLine(screen(p0), screen(p1), IM_COL32(120, 120, 140, 160));
  }
  const glm::vec3 spacing = in.sampler->spacingMm();
  if (in.seedlingVoxels)
    for (const glm::ivec3& v : *in.seedlingVoxels)
      dl->AddCircleFilled(screen(glm::vec3(v) * spacing), 1.5f, IM_COL32(255, 170, 40, 200));
  if (in.seeds)
    for (const Seed& s : *in.seeds) {
      const ImVec2 c = screen(s.positionVoxel * spacing);
      dl->AddCircle(c, 7.0f, IM_COL32(60, 255, 120, 255), 16, 2.0f);
      dl->AddCircleFilled(c, 2.0f, IM_COL32(60, 255, 120, 255));
    }
  if (in.crosshair) crosshairMarker(dl, screen(glm::vec3(*in.crosshair) * spacing));
  drawCutPlane(dl, pv, in, pressedNow);
  return result;
}

void PickerView::drawCutPlane(ImDrawList* dl, const ViewGeometry& pv, const PickerInput& in, bool pressedNow) {
  if (!in.seeds || in.cutSeed < 0 || in.cutSeed >= int(in.seeds->size())) return;
  const Seed& seed = (*in.seeds)[in.cutSeed];
  if (seed.cut == CutSide::None) return;
  const ViewGeometry& rv = *in.renderView;
  const glm::vec3 c = seed.positionVoxel * in.sampler->spacingMm();
  const glm::vec3 n = cutPlaneNormal(seed, rv.towardEyeMm());
  const float len = 0.35f * pv.boundingRadiusMm();
  auto screen = [&](glm::vec3 mm) {
    const glm::vec3 q = pv.project(mm);
    return ImVec2(lastMin_.x + q.x, lastMin_.y + q.y);
  };
  // The plane as a square about the seed, and its normal toward the side KeepBehind removes.
  const glm::vec3 a =
      glm::normalize(glm::abs(n.x) < 0.9f ? glm::cross(n, glm::vec3(1, 0, 0)) : glm::cross(n, glm::vec3(0, 1, 0)));
  const glm::vec3 b = glm::cross(n, a);
  const ImVec2 q[4] = {screen(c + len * (a + b)), screen(c + len * (a - b)), screen(c - len * (a + b)),
                       screen(c - len * (a - b))};
  const ImU32 colour = IM_COL32(255, 220, 60, 255);
  dl->AddQuad(q[0], q[1], q[2], q[3], IM_COL32(255, 220, 60, 150), 1.5f);
  const ImVec2 c2 = screen(c), tip = screen(c + len * n);
  dl->AddLine(c2, tip, colour, 2.0f);
  // A widget at the tip, so the handle is found like any control (widget dump, monkey).
  const ImVec2 cursor = ImGui::GetCursorScreenPos();
  ImGui::SetCursorScreenPos(ImVec2(tip.x - 8, tip.y - 8));
  ImGui::InvisibleButton("cut plane normal", ImVec2(16, 16));
  const bool onHandle = ImGui::IsItemHovered() || ImGui::IsItemActive();
  ImGui::SetCursorScreenPos(cursor);
  if (pressedNow && onHandle) {
    normalDrag_ = true;
    pressed_ = false;  // not a pick, not a view turn
  }
  dl->AddCircleFilled(tip, normalDrag_ || onHandle ? 7.0f : 5.0f, colour);
  if (!normalDrag_) return;
  // The tip follows the mouse on the sphere of radius len about the seed: the screen offset
  // gives the right and up parts (the picker's projection is affine), the depth part keeps its
  // sign (at the rim the normal lies in the screen plane).
  const glm::vec3 o = pv.project(c), pr = pv.project(c + pv.rightMm()) - o, pu = pv.project(c + pv.upMm()) - o;
  const ImVec2 m = ImGui::GetIO().MousePos;
  const glm::vec2 rhs(m.x - lastMin_.x - o.x, m.y - lastMin_.y - o.y);
  const float det = pr.x * pu.y - pr.y * pu.x;
  if (std::abs(det) < 1e-9f) return;
  float x = (rhs.x * pu.y - rhs.y * pu.x) / det / len, y = (pr.x * rhs.y - pr.y * rhs.x) / det / len;
  const float r2 = x * x + y * y;
  if (r2 > 1.0f) {
    x /= std::sqrt(r2);
    y /= std::sqrt(r2);
  }
  const float z = std::copysign(std::sqrt(std::max(0.0f, 1.0f - x * x - y * y)), glm::dot(n, pv.towardEyeMm()));
  const glm::vec3 next = glm::normalize(x * pv.rightMm() + y * pv.upMm() + z * pv.towardEyeMm());
  if (std::isfinite(next.x) && std::isfinite(next.y) && std::isfinite(next.z)) cutNormal_ = next;
}

}  // namespace seed::gui
