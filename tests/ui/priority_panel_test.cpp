// SPDX-License-Identifier: MIT
// Own translation unit: engine/priority.h and engine/render_settings.h both declare
// seed::Material, so the Priority panel cannot share a file with the other panels.
#include <gtest/gtest.h>
#include <imgui.h>

#include "ui/priority_panel.h"

namespace seed::ui {
namespace {

TEST(PriorityPanel, WeightsNeverAllZeroAndRangeStaysOrdered) {
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;
  unsigned char* pixels = nullptr;
  int w = 0, h = 0;
  io.Fonts->GetTexDataAsRGBA32(&pixels, &w, &h);
  io.DisplaySize = ImVec2(800, 600);
  io.DeltaTime = 1.0f / 60.0f;
  GrowthSettings g;
  g.weights = PriorityWeights{0, 0, 0, 0};
  ImGui::NewFrame();
  ImGui::Begin("p");
  const bool changed = editGrowthSettings("p", g, 0, 100, false);
  ImGui::End();
  ImGui::Render();
  ImGui::DestroyContext();
  EXPECT_TRUE(changed);
  EXPECT_GT(g.weights.sum(), 0.0f);
  EXPECT_EQ(g.weights.classification, 1.0f);
}

}  // namespace
}  // namespace seed::ui
