// SPDX-License-Identifier: MIT
#include "ui/transfer_function_panel.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <imgui_stdlib.h>

#include "ui/widgets.h"

namespace seed::ui {
namespace {

constexpr float kPickRadiusPx = 7.0f;

float opacityToUnit(const TfEditorState& s, float a) {
  if (!s.logOpacity) return a;
  const float l = std::log10(std::max(a, kMinLogOpacity));
  return (l - std::log10(kMinLogOpacity)) / -std::log10(kMinLogOpacity);
}
float unitToOpacity(const TfEditorState& s, float u) {
  u = std::clamp(u, 0.0f, 1.0f);
  if (!s.logOpacity) return u;
  if (u <= 0.0f) return 0.0f;
  return std::pow(10.0f, std::log10(kMinLogOpacity) * (1.0f - u));
}
ImU32 colorU32(glm::vec3 c, float alpha = 1.0f) { return ImGui::ColorConvertFloat4ToU32(ImVec4(c.r, c.g, c.b, alpha)); }
int nearestPoint(const TransferFunction& tf, const TfEditorState& s, ImVec2 mouse) {
  int best = -1;
  float bestD = kPickRadiusPx * kPickRadiusPx;
  for (int i = 0; i < int(tf.opacity.size()); ++i) {
    const ImVec2 p = tfCanvasPos(s, tf.opacity[i].value, tf.opacity[i].opacity);
    const float d = (p.x - mouse.x) * (p.x - mouse.x) + (p.y - mouse.y) * (p.y - mouse.y);
    if (d <= bestD) best = i, bestD = d;
  }
  return best;
}
// Keeps the points sorted: a point's value stays between its neighbours.
void clampBetweenNeighbours(TransferFunction& tf, int i, float lo, float hi) {
  const float left = i > 0 ? tf.opacity[i - 1].value : lo;
  const float right = i + 1 < int(tf.opacity.size()) ? tf.opacity[i + 1].value : hi;
  tf.opacity[i].value = std::clamp(tf.opacity[i].value, left, right);
  tf.opacity[i].opacity = std::clamp(tf.opacity[i].opacity, 0.0f, 1.0f);
}

}  // namespace

ImVec2 tfCanvasPos(const TfEditorState& s, float value, float opacity) {
  const float w = s.canvasMax.x - s.canvasMin.x, h = s.canvasMax.y - s.canvasMin.y;
  const float range = s.valueHi > s.valueLo ? s.valueHi - s.valueLo : 1.0f;
  return ImVec2(s.canvasMin.x + (value - s.valueLo) / range * w, s.canvasMax.y - opacityToUnit(s, opacity) * h);
}

void tfCanvasValue(const TfEditorState& s, ImVec2 pos, float& value, float& opacity) {
  const float w = std::max(1.0f, s.canvasMax.x - s.canvasMin.x);
  const float h = std::max(1.0f, s.canvasMax.y - s.canvasMin.y);
  const float u = std::clamp((pos.x - s.canvasMin.x) / w, 0.0f, 1.0f);
  value = s.valueLo + u * (s.valueHi - s.valueLo);
  opacity = unitToOpacity(s, (s.canvasMax.y - pos.y) / h);
}

bool editTransferFunction(const char* id, TransferFunction& tf, const Histogram& hist, TfEditorState& s,
                          float canvasHeight) {
  bool changed = false;
  ImGui::PushID(id);
  s.valueLo = float(hist.minValue);
  s.valueHi = hist.maxValue > hist.minValue ? float(hist.maxValue) : s.valueLo + 1.0f;
  ImGui::Checkbox("log opacity", &s.logOpacity);
  ImGui::SameLine();
  ImGui::Checkbox("log histogram", &s.logHistogram);

  const float width = std::max(50.0f, ImGui::GetContentRegionAvail().x);
  s.canvasMin = ImGui::GetCursorScreenPos();
  s.canvasMax = ImVec2(s.canvasMin.x + width, s.canvasMin.y + canvasHeight);
  ImGui::InvisibleButton("canvas", ImVec2(width, canvasHeight),
                         ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const bool hovered = ImGui::IsItemHovered();
  ImDrawList* dl = ImGui::GetWindowDrawList();
  dl->AddRectFilled(s.canvasMin, s.canvasMax, IM_COL32(25, 25, 30, 255));

  // Histogram behind the curves.
  if (!hist.counts.empty()) {
    uint64_t peak = 1;
    for (uint64_t c : hist.counts) peak = std::max(peak, c);
    const float n = float(hist.counts.size());
    for (size_t b = 0; b < hist.counts.size(); ++b) {
      const double c = double(hist.counts[b]);
      const float f = s.logHistogram ? float(std::log1p(c) / std::log1p(double(peak))) : float(c / double(peak));
      const float x0 = s.canvasMin.x + float(b) / n * width, x1 = s.canvasMin.x + float(b + 1) / n * width;
      dl->AddRectFilled(ImVec2(x0, s.canvasMax.y - f * canvasHeight), ImVec2(x1, s.canvasMax.y),
                        IM_COL32(80, 80, 95, 255));
    }
  }

  // Mouse: pick, drag, add, delete.
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) {
    const int hit = nearestPoint(tf, s, mouse);
    if (hit >= 0) {
      s.selected = s.dragging = hit;
    } else {
      OpacityPoint p;
      tfCanvasValue(s, mouse, p.value, p.opacity);
      const auto it = std::upper_bound(tf.opacity.begin(), tf.opacity.end(), p.value,
                                       [](float v, const OpacityPoint& q) { return v < q.value; });
      s.selected = s.dragging = int(it - tf.opacity.begin());
      tf.opacity.insert(it, p);
      changed = true;
    }
  }
  if (s.dragging >= 0 && s.dragging < int(tf.opacity.size())) {
    if (ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
      OpacityPoint p;
      tfCanvasValue(s, mouse, p.value, p.opacity);
      OpacityPoint& q = tf.opacity[s.dragging];
      if (!(p == q)) {
        q = p;
        clampBetweenNeighbours(tf, s.dragging, s.valueLo, s.valueHi);
        changed = true;
      }
    } else {
      s.dragging = -1;
    }
  } else {
    s.dragging = -1;
  }
  if (hovered && ImGui::IsMouseClicked(ImGuiMouseButton_Right)) {
    const int hit = nearestPoint(tf, s, mouse);
    if (hit >= 0) {
      tf.opacity.erase(tf.opacity.begin() + hit);
      s.selected = s.dragging = -1;
      changed = true;
    }
  }
  if (s.selected >= 0 && s.selected < int(tf.opacity.size()) && ImGui::IsWindowFocused() &&
      ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Delete))) {
    tf.opacity.erase(tf.opacity.begin() + s.selected);
    s.selected = s.dragging = -1;
    changed = true;
  }

  // The opacity curve, each segment in the colour map's colour; then the points.
  constexpr int kSegments = 128;
  ImVec2 prev;
  for (int i = 0; i <= kSegments; ++i) {
    const float v = s.valueLo + (s.valueHi - s.valueLo) * float(i) / kSegments;
    const ImVec2 p = tfCanvasPos(s, v, evalOpacity(tf, v));
    if (i > 0) dl->AddLine(prev, p, colorU32(glm::max(evalColor(tf, v), glm::vec3(0.25f))), 2.0f);
    prev = p;
  }
  for (int i = 0; i < int(tf.opacity.size()); ++i) {
    const ImVec2 p = tfCanvasPos(s, tf.opacity[i].value, tf.opacity[i].opacity);
    dl->AddCircleFilled(p, i == s.selected ? 6.0f : 4.5f,
                        i == s.selected ? IM_COL32(255, 220, 60, 255) : IM_COL32(240, 240, 240, 255));
  }
  // Colour strip under the canvas.
  const float stripH = 10.0f;
  const ImVec2 stripMin = ImGui::GetCursorScreenPos();
  for (int i = 0; i < kSegments; ++i) {
    const float v = s.valueLo + (s.valueHi - s.valueLo) * (float(i) + 0.5f) / kSegments;
    dl->AddRectFilled(ImVec2(stripMin.x + width * float(i) / kSegments, stripMin.y),
                      ImVec2(stripMin.x + width * float(i + 1) / kSegments, stripMin.y + stripH),
                      colorU32(evalColor(tf, v)));
  }
  ImGui::Dummy(ImVec2(width, stripH));
  if (hovered) {
    float v, a;
    tfCanvasValue(s, mouse, v, a);
    ImGui::SetTooltip("value %.4g  opacity %.4g\nclick: add/drag, right click: delete", v, a);
  }

  // Numeric entry for the selected point.
  if (s.selected >= 0 && s.selected < int(tf.opacity.size())) {
    OpacityPoint& q = tf.opacity[s.selected];
    const ImGuiStyle& style = ImGui::GetStyle();
    const float labels = ImGui::CalcTextSize("valueopacity").x + 2 * style.ItemInnerSpacing.x + style.ItemSpacing.x;
    const float field = std::max(40.0f, 0.5f * (ImGui::GetContentRegionAvail().x - labels) - 1.0f);
    ImGui::SetNextItemWidth(field);
    if (ImGui::InputFloat("value##sel", &q.value, 0, 0, "%.4g")) changed = true;
    ImGui::SameLine();
    ImGui::SetNextItemWidth(field);
    if (ImGui::InputFloat("opacity##sel", &q.opacity, 0, 0, "%.5f")) changed = true;
    if (changed) clampBetweenNeighbours(tf, s.selected, s.valueLo, s.valueHi);
  } else {
    ImGui::TextDisabled("click the curve to add a point, select one to edit it");
  }
  if (ImGui::TreeNode("colour points")) {
    for (int i = 0; i < int(tf.color.size()); ++i) {
      ImGui::PushID(i);
      ImGui::SetNextItemWidth(80);
      if (ImGui::DragFloat("##v", &tf.color[i].value, (s.valueHi - s.valueLo) / 500.0f, s.valueLo, s.valueHi, "%.4g",
                           ImGuiSliderFlags_AlwaysClamp)) {
        std::stable_sort(tf.color.begin(), tf.color.end(),
                         [](const ColorPoint& a, const ColorPoint& b) { return a.value < b.value; });
        changed = true;
      }
      ImGui::SameLine();
      if (ImGui::ColorEdit3("##c", &tf.color[i].rgb.x, ImGuiColorEditFlags_NoInputs)) changed = true;
      ImGui::SameLine();
      if (ImGui::SmallButton("x")) {
        tf.color.erase(tf.color.begin() + i);
        changed = true;
        ImGui::PopID();
        break;
      }
      ImGui::PopID();
    }
    if (ImGui::SmallButton("+ colour point")) {
      const float v = 0.5f * (s.valueLo + s.valueHi);
      ColorPoint c{v, evalColor(tf, v)};
      tf.color.insert(std::upper_bound(tf.color.begin(), tf.color.end(), v,
                                       [](float x, const ColorPoint& q) { return x < q.value; }),
                      c);
      changed = true;
    }
    ImGui::TreePop();
  }
  ImGui::PopID();
  return changed;
}

bool chooseTfPreset(const char* id, TransferFunction& tf, float lo, float hi) {
  bool changed = false;
  ImGui::SetNextItemWidth(labelColumnWidth({id}));
  if (ImGui::BeginCombo(id, "preset...")) {
    for (const std::string& name : presetNames()) {
      if (ImGui::Selectable(name.c_str())) {
        TransferFunction p;
        if (presetTransferFunction(name, lo, hi, p)) {
          tf = p;
          changed = true;
        }
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

TfPresetAction editTfPresetFile(const char* id, TfPresetFileState& state) {
  TfPresetAction action = TfPresetAction::None;
  ImGui::PushID(id);
  const ImGuiStyle& style = ImGui::GetStyle();
  const float buttons = ImGui::CalcTextSize("import").x + ImGui::CalcTextSize("export").x + 4 * style.FramePadding.x +
                        2 * style.ItemSpacing.x;
  ImGui::SetNextItemWidth(std::max(60.0f, ImGui::GetContentRegionAvail().x - buttons));
  ImGui::InputText("##path", &state.path);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("ParaView preset .json (transfer function)");
  ImGui::SameLine();
  if (ImGui::Button("import")) action = TfPresetAction::Import;
  ImGui::SameLine();
  if (ImGui::Button("export")) action = TfPresetAction::Export;
  if (!state.status.empty()) ImGui::TextWrapped("%s", state.status.c_str());
  ImGui::PopID();
  return action;
}

bool editTransparentRange(const char* id, TransparentRange& r, float lo, float hi) {
  ImGui::PushID(id);
  bool changed = ImGui::Checkbox("a-priori transparent", &r.enabled);
  if (r.enabled) {
    float v[2] = {r.lo, r.hi};
    pushLabelColumn({"range"});
    if (ImGui::DragFloat2("range", v, (hi - lo) / 1000.0f, lo, hi, "%.4g", ImGuiSliderFlags_AlwaysClamp)) {
      r.lo = std::min(v[0], v[1]);
      r.hi = std::max(v[0], v[1]);
      changed = true;
    }
    ImGui::PopItemWidth();
  }
  ImGui::PopID();
  return changed;
}

}  // namespace seed::ui
