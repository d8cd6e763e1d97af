// SPDX-License-Identifier: MIT
// Docking's ImGui side in a headless frame loop: real drags of headers and tabs (press, moves a
// frame apart, release), asserting how the DockLayout changes.
#include "ui/dock_view.h"

#include "tests/ui/headless.h"

namespace seed::ui {
namespace {

class DockView : public Headless {
 protected:
  DockLayout dock = makeDock({"A", "B", "C"}, {"D"});
  int changes = 0, drops = 0;  // frames whose drop changed the layout; drops delivered

  // One frame: the left column in the test window, the right one in a child beside it, and the
  // centre's edges between them ([200, 400] x [0, 580]).
  void draw() {
    frame([&] {
      DockFrame f = beginDockFrame();
      const auto content = [](const std::string& p) {
        for (int i = 0; i < 6; ++i) ImGui::Text("%s line %d", p.c_str(), i);
        ImGui::Button(("press " + p).c_str());
      };
      ImGui::BeginChild("left", ImVec2(200, 560));
      drawDockColumn(dock, 0, f, content);
      ImGui::EndChild();
      ImGui::SameLine(400);
      ImGui::BeginChild("right", ImVec2(190, 560));
      drawDockColumn(dock, 1, f, content);
      ImGui::EndChild();
      drawDockEdges(dock, ImVec2(210, 10), ImVec2(390, 570), f);
      drops += f.drop ? 1 : 0;
      if (endDockFrame(dock, f)) ++changes;
      return true;
    });
  }
  // Press on `label`'s centre, move to `to` in steps a frame apart, hold, release.
  void drag(const std::string& label, ImVec2 to) {
    draw();
    const ImVec2 from = centre(item(label));
    mouse(from, false);
    draw();
    mouse(from, true);
    draw();
    for (int k = 1; k <= 6; ++k) {
      mouse(ImVec2(from.x + (to.x - from.x) * k / 6, from.y + (to.y - from.y) * k / 6), true);
      draw();
    }
    draw();
    mouse(to, false);
    draw();
    draw();
  }
  void click(const std::string& label) {
    draw();
    const ImVec2 at = centre(item(label));
    mouse(at, false);
    draw();
    mouse(at, true);
    draw();
    mouse(at, false);
    draw();
    draw();
  }
  std::vector<std::vector<std::string>> stacks(int column) const {
    std::vector<std::vector<std::string>> out;
    for (const DockStack& s : dock.columns[column]) out.push_back(s.panels);
    return out;
  }
  using Stacks = std::vector<std::vector<std::string>>;
};

TEST_F(DockView, HeaderOntoAnotherPanelMakesTabsAndAClickPicksOne) {
  draw();
  const ItemRecord a = item("A"), b = item("B");
  drag("C", ImVec2(centre(a).x, 0.5f * (a.y0 + b.y0)));  // the middle of A's panel
  EXPECT_EQ(stacks(0), (Stacks{{"A", "C"}, {"B"}}));
  EXPECT_EQ(dock.columns[0][0].active, 1) << "the dropped panel is the tab shown";
  EXPECT_EQ(changes, 1);
  draw();
  EXPECT_EQ(item("A").y0, item("C").y0) << "A and C are tabs of one row";
  bool cLines = false, aLines = false;
  for (const ItemRecord& r : lastFrameItems()) {
    cLines |= r.label == "press C";
    aLines |= r.label == "press A";
  }
  EXPECT_TRUE(cLines && !aLines) << "only the active tab's contents are drawn";
  click("A");
  EXPECT_EQ(dock.columns[0][0].active, 0) << "a click on a tab makes it the active one";
  draw();
  EXPECT_EQ(item("press A").label, "press A");
}

TEST_F(DockView, AboveBelowOtherColumnAndItsEnd) {
  draw();
  drag("A", ImVec2(centre(item("B")).x, item("C").y0 + 2));  // the top edge of C: above it
  EXPECT_EQ(stacks(0), (Stacks{{"B"}, {"A"}, {"C"}}));
  drag("B", ImVec2(centre(item("D")).x, item("D").y0 + 2));  // above D, in the other column
  EXPECT_EQ(stacks(1), (Stacks{{"B"}, {"D"}}));
  drag("A", ImVec2(480, 550));  // the right column's empty end
  EXPECT_EQ(stacks(1), (Stacks{{"B"}, {"D"}, {"A"}}));
  EXPECT_EQ(stacks(0), (Stacks{{"C"}}));
  EXPECT_EQ(changes, 3);
  EXPECT_EQ(dockProblem(dock, {"A", "B", "C", "D"}), "");
}

TEST_F(DockView, ADropThatChangesNothingIsNotDelivered) {
  draw();
  const ItemRecord b = item("B");
  drag("B", ImVec2(centre(b).x + 30, b.y0 + 10));    // within its own header: above itself
  drag("C", ImVec2(centre(b).x, item("C").y0 + 1));  // above C, where it is
  EXPECT_EQ(drops, 0) << "no drop is delivered (nor highlighted) where it would change nothing";
  EXPECT_EQ(changes, 0);
  EXPECT_EQ(dock, makeDock({"A", "B", "C"}, {"D"}));
  draw();
  EXPECT_GT(item("press B").y0, 0) << "the header dragged is still open (a drag is not a click)";
}

TEST_F(DockView, TheCentreEdgeBringsBackAnEmptiedColumn) {
  draw();
  drag("D", ImVec2(100, 550));  // the left column's end: the right one empties
  EXPECT_TRUE(dock.columns[1].empty());
  EXPECT_FALSE(columnShown(dock, 1));
  drag("A", ImVec2(380, 300));  // the centre's right edge band
  EXPECT_EQ(stacks(1), (Stacks{{"A"}}));
  drag("B", ImVec2(215, 300));  // the left edge: the end of the left column
  EXPECT_EQ(stacks(0), (Stacks{{"C"}, {"D"}, {"B"}}));
}

}  // namespace
}  // namespace seed::ui
