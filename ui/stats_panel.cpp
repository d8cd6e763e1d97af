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

MemoryTable memoryTable(const std::vector<NamedBytes>& rows) {
  MemoryTable t;
  for (const NamedBytes& r : rows) {
    t.total += r.bytes;
    if (r.name.rfind("cache ", 0) == 0) {
      if (t.cacheAt < 0) {
        t.cacheAt = int(t.rows.size());
        t.rows.push_back({"sample cache", 0});
      }
      t.rows[size_t(t.cacheAt)].bytes += r.bytes;
      t.cache.push_back({r.name.substr(6), r.bytes});
    } else {
      t.rows.push_back(r);
    }
  }
  return t;
}

void showMemory(const std::vector<NamedBytes>& rows, uint64_t budgetBytes) {
  const MemoryTable t = memoryTable(rows);
  constexpr double kMiB = 1024.0 * 1024.0;
  ImGui::Separator();
  if (budgetBytes > 0)
    ImGui::Text("memory %.2f MiB of the %.0f MiB budget (%.0f%%)", double(t.total) / kMiB, double(budgetBytes) / kMiB,
                100.0 * double(t.total) / double(budgetBytes));
  else
    ImGui::Text("memory %.2f MiB (no budget set: memoryBudgetBytes)", double(t.total) / kMiB);
  for (int i = 0; i < int(t.rows.size()); ++i) {
    const NamedBytes& r = t.rows[size_t(i)];
    if (i != t.cacheAt) {
      bytesText(r.name.c_str(), r.bytes);
    } else if (ImGui::TreeNode("memory-cache", "%-14s %10.2f MiB", r.name.c_str(),
                               double(r.bytes) / (1024.0 * 1024.0))) {
      for (const NamedBytes& c : t.cache) bytesText(c.name.c_str(), c.bytes);
      ImGui::TreePop();
    }
  }
}

}  // namespace seed::ui
