// SPDX-License-Identifier: MIT
#include "ui/item_record.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <unordered_map>

#include <imgui.h>
#include <imgui_internal.h>

#include "engine/base/check.h"

namespace seed::ui {
namespace {

struct State {
  ImGuiContext* context = nullptr;
  ImGuiID newFrameHook = 0, endFrameHook = 0;
  OnDuplicate onDuplicate = OnDuplicate::Abort;
  std::vector<ItemRecord> current, last;
  std::unordered_map<ImGuiID, std::string> labels;  // GetID(label) calls of this frame
  std::unordered_map<uint64_t, size_t> seen;        // (window ID, item ID) -> index in current
  std::vector<std::string> duplicates;
  std::string lastPushed;  // PushID(label) + Selectable(""), as BeginMenu and MenuItem do
};
State* gState = nullptr;  // the wrapped ImGui functions are free functions: one record per process

bool active() { return gState && GImGui == gState->context; }

void noteItem(const ImRect& bb, ImGuiID id, bool visible) {
  ImGuiWindow* w = GImGui->CurrentWindow;
  if (!w) return;
  ItemRecord r;
  r.id = id;
  if (auto it = gState->labels.find(id); it != gState->labels.end()) r.label = it->second;
  if (r.label.empty()) r.label = gState->lastPushed;
  gState->lastPushed.clear();
  r.window = w->Name;
  r.x0 = std::max(bb.Min.x, w->ClipRect.Min.x);
  r.y0 = std::max(bb.Min.y, w->ClipRect.Min.y);
  r.x1 = std::min(bb.Max.x, w->ClipRect.Max.x);
  r.y1 = std::min(bb.Max.y, w->ClipRect.Max.y);
  r.visible = visible && r.x1 > r.x0 && r.y1 > r.y0;
  r.cutRight = r.visible && bb.Max.x > w->ClipRect.Max.x + 0.5f;
  const uint64_t key = (uint64_t(w->ID) << 32) | id;
  const auto [it, fresh] = gState->seen.emplace(key, gState->current.size());
  if (!fresh) {
    char hex[16];
    std::snprintf(hex, sizeof hex, "%08X", id);
    const std::string what =
        r.window + ": '" + gState->current[it->second].label + "' and '" + r.label + "' (0x" + hex + ")";
    if (gState->onDuplicate == OnDuplicate::Abort) {
      std::fprintf(stderr, "duplicate ImGui ID in %s\n", what.c_str());
      SEED_CHECK(!"duplicate ImGui ID");
    }
    gState->duplicates.push_back(what);
  }
  gState->current.push_back(std::move(r));
}

void onNewFrame(ImGuiContext*, ImGuiContextHook*) {
  if (!gState) return;
  gState->current.clear();
  gState->seen.clear();
  gState->labels.clear();
}

void onEndFrame(ImGuiContext*, ImGuiContextHook*) {
  if (gState) gState->last.swap(gState->current);
}

}  // namespace

void startItemRecord(OnDuplicate onDuplicate) {
  SEED_CHECK(GImGui != nullptr);
  stopItemRecord();
  gState = new State;
  gState->context = GImGui;
  gState->onDuplicate = onDuplicate;
  ImGuiContextHook h;
  h.Type = ImGuiContextHookType_NewFramePre;
  h.Callback = onNewFrame;
  gState->newFrameHook = ImGui::AddContextHook(GImGui, &h);
  h.Type = ImGuiContextHookType_EndFramePost;
  h.Callback = onEndFrame;
  gState->endFrameHook = ImGui::AddContextHook(GImGui, &h);
}

void stopItemRecord() {
  if (!gState) return;
  if (GImGui == gState->context) {
    ImGui::RemoveContextHook(GImGui, gState->newFrameHook);
    ImGui::RemoveContextHook(GImGui, gState->endFrameHook);
  }
  delete gState;
  gState = nullptr;
}

bool itemRecordRunning() { return gState != nullptr; }

const std::vector<ItemRecord>& lastFrameItems() {
  static const std::vector<ItemRecord> none;
  return gState ? gState->last : none;
}

std::vector<std::string> takeDuplicateItems() {
  std::vector<std::string> out;
  if (gState) out.swap(gState->duplicates);
  return out;
}

namespace {
void appendString(std::string& out, const std::string& s) {
  out += '"';
  for (const char ch : s) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  out += '"';
}
void appendRect(std::string& out, float x0, float y0, float x1, float y1) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "[%.1f,%.1f,%.1f,%.1f]", x0, y0, x1, y1);
  out += buf;
}
}  // namespace

std::string lastFrameJson(long frame) {
  std::string out = "{\"frame\":" + std::to_string(frame) +
                    ",\"active\":" + std::to_string(GImGui ? GImGui->ActiveId : 0) + ",\"items\":[";
  bool first = true;
  for (const ItemRecord& r : lastFrameItems()) {
    ImGuiWindow* w = GImGui ? ImGui::FindWindowByName(r.window.c_str()) : nullptr;
    if (!r.visible || !w || !w->Active || w->Hidden) continue;  // e.g. the unused implicit window
    out += first ? "" : ",";
    first = false;
    out += "{\"id\":" + std::to_string(r.id) + ",\"label\":";
    appendString(out, r.label);
    out += ",\"window\":";
    appendString(out, r.window);
    out += ",\"rect\":";
    appendRect(out, r.x0, r.y0, r.x1, r.y1);
    out += "}";
  }
  out += "],\"windows\":[";
  first = true;
  if (GImGui)
    for (ImGuiWindow* w : GImGui->Windows) {
      if (!w->Active || w->Hidden) continue;
      out += first ? "" : ",";
      first = false;
      out += "{\"name\":";
      appendString(out, w->Name);
      out += ",\"rect\":";
      appendRect(out, w->Pos.x, w->Pos.y, w->Pos.x + w->Size.x, w->Pos.y + w->Size.y);
      out += std::string(",\"popup\":") + ((w->Flags & ImGuiWindowFlags_Popup) ? "true" : "false") + "}";
    }
  out += "]}\n";
  return out;
}

}  // namespace seed::ui

// The linker's --wrap=SYMBOL sends every call of SYMBOL from another object file to
// __wrap_SYMBOL and makes __real_SYMBOL the original (ui/CMakeLists.txt). The mangled names are
// ImGui::ItemAdd(const ImRect&, ImGuiID, const ImRect*, ImGuiItemFlags),
// ImGuiWindow::GetID(const char*, const char*) (this as the first argument) and
// ImGui::PushID(const char*).
extern "C" {
bool __real__ZN5ImGui7ItemAddERK6ImRectjPS1_i(const ImRect& bb, ImGuiID id, const ImRect* navBb, ImGuiItemFlags flags);
bool __wrap__ZN5ImGui7ItemAddERK6ImRectjPS1_i(const ImRect& bb, ImGuiID id, const ImRect* navBb, ImGuiItemFlags flags) {
  const bool visible = __real__ZN5ImGui7ItemAddERK6ImRectjPS1_i(bb, id, navBb, flags);
  if (id != 0 && seed::ui::active()) seed::ui::noteItem(bb, id, visible);
  return visible;
}
void __real__ZN5ImGui6PushIDEPKc(const char* str);
void __wrap__ZN5ImGui6PushIDEPKc(const char* str) {
  __real__ZN5ImGui6PushIDEPKc(str);
  if (seed::ui::active()) seed::ui::gState->lastPushed = str;
}
ImGuiID __real__ZN11ImGuiWindow5GetIDEPKcS1_(ImGuiWindow* window, const char* str, const char* end);
ImGuiID __wrap__ZN11ImGuiWindow5GetIDEPKcS1_(ImGuiWindow* window, const char* str, const char* end) {
  const ImGuiID id = __real__ZN11ImGuiWindow5GetIDEPKcS1_(window, str, end);
  if (seed::ui::active()) seed::ui::gState->labels[id] = end ? std::string(str, end) : std::string(str);
  return id;
}
}
