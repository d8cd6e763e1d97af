// SPDX-License-Identifier: MIT
#include "ui/stats_panel.h"

#include <string>

#include <imgui.h>

namespace seed::ui {
namespace {
void bytesText(const char* label, uint64_t bytes) {
  const double mib = double(bytes) / (1024.0 * 1024.0);
  ImGui::Text("%-14s %10.2f MiB", label, mib);
}
}  // namespace

void showCacheStats(const CacheStats* st, const StageTimings& t) {
  if (st) {
    bytesText("raw (3 B/smp)", st->raw3Bytes);
    bytesText("encoded", st->encodedBytes);
    ImGui::Text("%-14s %10.1f x", "ratio", st->ratio);
    std::string ch;
    for (const std::string& c : st->channels) ch += (ch.empty() ? "" : ", ") + c;
    ImGui::TextWrapped("channels: %s", ch.c_str());
    ImGui::Text("samples kept %lld, skipped %lld", static_cast<long long>(st->samplesKept),
                static_cast<long long>(st->samplesTotal - st->samplesKept));
    ImGui::Text("kept/ray min %d mean %.1f max %d", st->minKeptPerRay, st->meanKeptPerRay, st->maxKeptPerRay);
  } else {
    ImGui::TextDisabled("no cache yet");
  }
  ImGui::Separator();
  ImGui::Text("rays touched by last change %lld", static_cast<long long>(t.raysTouched));
  ImGui::TextWrapped("cast %.1f ms  distance %.2f ms  composite %.2f ms", t.castMs, t.distanceMs, t.compositeMs);
  ImGui::Text("frame %.1f ms (median %.1f, p95 %.1f)", t.frameMs, t.frameMedianMs, t.frameP95Ms);
}

}  // namespace seed::ui
