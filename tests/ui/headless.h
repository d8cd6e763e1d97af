// SPDX-License-Identifier: MIT
#pragma once
// A headless ImGui frame loop for panel tests (no backend): mouse input is written to ImGuiIO.
// Every frame runs under the duplicate-ID check (ui/item_record.h): a frame that submits two
// items with one ID in one window fails the test.
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <imgui.h>

#include "ui/item_record.h"

namespace seed::ui {

class Headless : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    unsigned char* pixels = nullptr;
    int w = 0, h = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
    io.DisplaySize = ImVec2(800, 600);
    io.DeltaTime = 1.0f / 60.0f;
    startItemRecord(OnDuplicate::Collect);
  }
  void TearDown() override {
    stopItemRecord();
    ImGui::DestroyContext();
  }

  // One frame with `body` inside a fixed window at the origin; returns its result.
  bool frame(const std::function<bool()>& body, float width = 600) {
    ImGui::NewFrame();
    ImGui::SetNextWindowPos(ImVec2(0, 0));
    ImGui::SetNextWindowSize(ImVec2(width, 580));
    ImGui::Begin("test", nullptr, ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoResize);
    const bool r = body();
    ImGui::End();
    ImGui::Render();
    const std::vector<std::string> dup = takeDuplicateItems();
    EXPECT_TRUE(dup.empty()) << "duplicate ImGui ID: " << dup.front();
    return r;
  }
  void mouse(ImVec2 pos, bool left, bool right = false) {
    ImGuiIO& io = ImGui::GetIO();
    io.MousePos = pos;
    io.MouseDown[0] = left;
    io.MouseDown[1] = right;
  }
  // The last frame's item whose label is `label` (SEED-style: fails the test when absent).
  ItemRecord item(const std::string& label) const {
    for (const ItemRecord& r : lastFrameItems())
      if (r.label == label) return r;
    ADD_FAILURE() << "no item labelled '" << label << "' in the last frame";
    return {};
  }
  static ImVec2 centre(const ItemRecord& r) { return ImVec2(0.5f * (r.x0 + r.x1), 0.5f * (r.y0 + r.y1)); }
};

}  // namespace seed::ui
