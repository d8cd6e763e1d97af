// SPDX-License-Identifier: MIT
#include "ui/dock_layout.h"

#include <random>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace seed::ui {
namespace {

using Names = std::vector<std::string>;
const Names kLeft{"A", "B", "C"}, kRight{"D", "E", "F"};
Names all() { return {"A", "B", "C", "D", "E", "F"}; }
DockLayout defaults() { return makeDock(kLeft, kRight); }

// The layout as text: "A|B C*|... / D ..." (stacks by |, tabs by space, * the active tab, (x) hidden).
std::string str(const DockLayout& d) {
  std::string out;
  for (int c = 0; c < kDockColumns; ++c) {
    if (c) out += " / ";
    for (size_t s = 0; s < d.columns[c].size(); ++s) {
      const DockStack& st = d.columns[c][s];
      if (s) out += "|";
      for (size_t i = 0; i < st.panels.size(); ++i) {
        if (i) out += " ";
        const bool hidden = std::find(d.hidden.begin(), d.hidden.end(), st.panels[i]) != d.hidden.end();
        out += hidden ? "(" + st.panels[i] + ")" : st.panels[i];
        if (st.panels.size() > 1 && int(i) == st.active) out += "*";
      }
    }
  }
  return out;
}

TEST(DockLayout, DefaultsHoldTheInvariants) {
  const DockLayout d = defaults();
  EXPECT_EQ(dockProblem(d, all()), "");
  EXPECT_EQ(str(d), "A|B|C / D|E|F");
  EXPECT_EQ(dockProblem(d, {"A", "B"}), "'C' is not a panel");
  EXPECT_EQ(dockProblem(d, {"A", "B", "C", "D", "E", "F", "G"}), "'G' is not placed");
  DockLayout twice = d;
  twice.columns[1][0].panels.push_back("A");
  EXPECT_EQ(dockProblem(twice, all()), "'A' is placed twice");
  DockLayout empty = d;
  empty.columns[0].push_back({});
  EXPECT_EQ(dockProblem(empty, all()), "left stack 3 is empty");
  DockLayout active = d;
  active.columns[1][2].active = 1;
  EXPECT_EQ(dockProblem(active, all()), "right stack 2 has active tab 1 of 1");
  DockLayout hid = d;
  hid.hidden = {"B", "B"};
  EXPECT_EQ(dockProblem(hid, all()), "'B' is hidden twice");
}

TEST(DockLayout, AboveAndBelowAnotherPanel) {
  DockLayout d = defaults();
  EXPECT_TRUE(dockBeside(d, "A", "E", DockSide::Above));
  EXPECT_EQ(str(d), "B|C / D|A|E|F");
  EXPECT_TRUE(dockBeside(d, "F", "B", DockSide::Below));
  EXPECT_EQ(str(d), "B|F|C / D|A|E");
  EXPECT_FALSE(dockBeside(d, "F", "B", DockSide::Below)) << "already there";
  EXPECT_FALSE(dockBeside(d, "F", "C", DockSide::Above)) << "the same place, said the other way";
  EXPECT_FALSE(dockBeside(d, "F", "F", DockSide::Above)) << "onto itself";
  EXPECT_FALSE(dockBeside(d, "F", "nope", DockSide::Above));
  EXPECT_FALSE(dockBeside(d, "nope", "F", DockSide::Above));
  EXPECT_EQ(dockProblem(d, all()), "");
}

TEST(DockLayout, TabsJoinLeaveAndKeepTheActiveOne) {
  DockLayout d = defaults();
  EXPECT_TRUE(dockAsTab(d, "E", "A"));
  EXPECT_EQ(str(d), "A E*|B|C / D|F");
  EXPECT_TRUE(dockAsTab(d, "F", "A"));
  EXPECT_EQ(str(d), "A F* E|B|C / D") << "the new tab goes right after its target and is shown";
  EXPECT_TRUE(setActiveTab(d, "E"));
  EXPECT_FALSE(setActiveTab(d, "E"));
  EXPECT_EQ(str(d), "A F E*|B|C / D");
  EXPECT_TRUE(dockBeside(d, "A", "D", DockSide::Below)) << "out of the tab bar, into the other column";
  EXPECT_EQ(str(d), "F E*|B|C / D|A") << "the active tab stays on E";
  EXPECT_TRUE(dockBeside(d, "E", "F", DockSide::Above)) << "out of its own tab bar, above it";
  EXPECT_EQ(str(d), "E|F|B|C / D|A") << "a tab bar of one is a plain panel";
  EXPECT_TRUE(dockAsTab(d, "B", "F"));
  EXPECT_TRUE(dockAsTab(d, "C", "F"));
  EXPECT_EQ(str(d), "E|F C* B / D|A");
  EXPECT_TRUE(dockAsTab(d, "F", "B")) << "reordering within a tab bar";
  EXPECT_EQ(str(d), "E|C B F* / D|A");
  EXPECT_FALSE(dockAsTab(d, "F", "F"));
  EXPECT_EQ(dockProblem(d, all()), "");
}

TEST(DockLayout, ColumnsEmptyAndComeBack) {
  DockLayout d = defaults();
  for (const char* p : {"A", "B", "C"}) EXPECT_TRUE(dockInColumn(d, p, 1, -1));
  EXPECT_EQ(str(d), " / D|E|F|A|B|C");
  EXPECT_FALSE(columnShown(d, 0));
  EXPECT_TRUE(columnShown(d, 1));
  EXPECT_TRUE(dockInColumn(d, "E", 0, -1)) << "the empty left column is created again";
  EXPECT_EQ(str(d), "E / D|F|A|B|C");
  EXPECT_TRUE(dockInColumn(d, "C", 1, 0));
  EXPECT_EQ(str(d), "E / C|D|F|A|B");
  EXPECT_FALSE(dockInColumn(d, "C", 1, 1)) << "just below itself is where it is";
  EXPECT_TRUE(dockInColumn(d, "C", 1, 3));
  EXPECT_EQ(str(d), "E / D|F|C|A|B") << "the index counts the stacks as they were (C's own slot included)";
  EXPECT_TRUE(dockInColumn(d, "C", 1, 99));
  EXPECT_EQ(str(d), "E / D|F|A|B|C");
  EXPECT_FALSE(dockInColumn(d, "C", 2, 0));
  EXPECT_FALSE(dockInColumn(d, "Z", 0, 0));
  EXPECT_EQ(dockProblem(d, all()), "");
}

TEST(DockLayout, HiddenPanelsKeepTheirPlace) {
  DockLayout d = defaults();
  ASSERT_TRUE(dockAsTab(d, "D", "B"));
  const DockLayout before = d;
  EXPECT_TRUE(setShown(d, "D", false));
  EXPECT_FALSE(setShown(d, "D", false));
  EXPECT_FALSE(isShown(d, "D"));
  EXPECT_EQ(str(d), "A|B (D)*|C / E|F");
  const DockStack& tabs = d.columns[0][1];
  EXPECT_EQ(shownPanels(d, tabs), Names{"B"});
  EXPECT_EQ(shownActive(d, tabs), 0) << "the active tab is hidden: the first shown one is drawn";
  EXPECT_TRUE(setShown(d, "E", false));
  EXPECT_TRUE(setShown(d, "F", false));
  EXPECT_FALSE(columnShown(d, 1)) << "a column of hidden panels collapses";
  EXPECT_TRUE(setShown(d, "D", true));
  EXPECT_TRUE(setShown(d, "E", true));
  EXPECT_TRUE(setShown(d, "F", true));
  EXPECT_EQ(d, before) << "shown again, each is back where it was";
  EXPECT_FALSE(setShown(d, "nope", false));
  EXPECT_FALSE(isShown(d, "nope"));
  ASSERT_TRUE(setShown(d, "A", false));
  EXPECT_TRUE(dockBeside(d, "A", "F", DockSide::Below)) << "moving a hidden panel shows it";
  EXPECT_TRUE(isShown(d, "A"));
  EXPECT_EQ(dockProblem(d, all()), "");
}

TEST(DockLayout, JsonRoundTrip) {
  DockLayout d = defaults();
  ASSERT_TRUE(dockAsTab(d, "F", "A"));
  ASSERT_TRUE(dockAsTab(d, "E", "A"));
  ASSERT_TRUE(setActiveTab(d, "F"));
  ASSERT_TRUE(dockBeside(d, "B", "D", DockSide::Below));
  ASSERT_TRUE(setShown(d, "C", false));
  const nlohmann::json j = dockToJson(d);
  EXPECT_EQ(j["left"][0]["panels"], (nlohmann::json{"A", "E", "F"}));
  EXPECT_EQ(j["left"][0]["active"], "F") << "the active tab by name";
  EXPECT_EQ(dockFromJson(j, defaults()), d);
  EXPECT_EQ(dockFromJson(nlohmann::json::parse(j.dump()), defaults()), d);
  EXPECT_EQ(dockFromJson(dockToJson(defaults()), defaults()), defaults());
}

TEST(DockLayout, BrokenJsonFallsBackPartByPart) {
  const DockLayout def = defaults();
  for (const char* text : {"null", "3", "\"x\"", "[]", "{}", "{\"left\": 5, \"right\": {}}"})
    EXPECT_EQ(dockFromJson(nlohmann::json::parse(text), def), def) << text;
  // Unknown names dropped, a duplicate (the later one) dropped, a missing panel back at the end
  // of its default column, a bad active tab the first, malformed stacks skipped.
  const nlohmann::json j = nlohmann::json::parse(R"({
    "left": [{"panels": ["D", "Nope", "A"], "active": "Nope"}, {"panels": []}, 7, {"panels": "B"},
             {"panels": [3, "C"], "active": 2}],
    "right": [{"panels": ["A", "E"]}, {"no": 1}],
    "hidden": ["E", "E", "Zed", 4, "B"]})");
  const DockLayout d = dockFromJson(j, def);
  EXPECT_EQ(dockProblem(d, all()), "");
  EXPECT_EQ(str(d), "D* A|C|B / (E)|F") << "B's stack was malformed: B and the missing F go home";
  EXPECT_EQ(d.hidden, (Names{"E"})) << "B is not hidden: its line was broken, so its default state";
  nlohmann::json hiddenBad = dockToJson(def);
  hiddenBad["hidden"] = "A";
  EXPECT_EQ(dockFromJson(hiddenBad, def), def);
  DockLayout defHidden = def;
  defHidden.hidden = {"F"};
  EXPECT_EQ(str(dockFromJson(nlohmann::json::parse(R"({"left": [{"panels": ["A"]}]})"), defHidden)), "A|B|C / D|E|(F)")
      << "a missing panel takes its default hidden state";
}

// Random sequences of every operation, on random (also unknown) names: the invariants hold after
// each, each operation says truthfully whether it changed the layout, and the JSON round trip is
// exact at every step.
TEST(DockLayout, RandomOperationsKeepTheInvariants) {
  const Names names{"A", "B", "C", "D", "E", "F", "unknown"};
  for (unsigned seed = 1; seed <= 200; ++seed) {
    std::mt19937 rng(seed);
    auto pick = [&] { return names[std::uniform_int_distribution<int>(0, int(names.size()) - 1)(rng)]; };
    DockLayout d = defaults();
    for (int step = 0; step < 60; ++step) {
      const DockLayout before = d;
      const std::string p = pick(), t = pick();
      const int op = std::uniform_int_distribution<int>(0, 6)(rng);
      bool changed = false;
      std::string what;
      switch (op) {
        case 0:
        case 1:
          changed = dockBeside(d, p, t, op == 0 ? DockSide::Above : DockSide::Below);
          what = "beside";
          if (changed) {
            const DockPlace a = *findPanel(d, p), b = *findPanel(d, t);
            EXPECT_EQ(d.columns[a.column][a.stack].panels.size(), 1u);
            EXPECT_EQ(a.column, b.column);
            EXPECT_EQ(a.stack, b.stack + (op == 0 ? -1 : 1));
          }
          break;
        case 2:
          changed = dockAsTab(d, p, t);
          what = "tab";
          if (changed) {
            const DockPlace a = *findPanel(d, p), b = *findPanel(d, t);
            EXPECT_EQ(a.stack, b.stack);
            EXPECT_EQ(a.index, b.index + 1);
            EXPECT_EQ(d.columns[a.column][a.stack].active, a.index);
          }
          break;
        case 3: {
          const int c = std::uniform_int_distribution<int>(-1, 2)(rng);
          changed = dockInColumn(d, p, c, std::uniform_int_distribution<int>(-1, 7)(rng));
          what = "column";
          if (changed) {
            EXPECT_EQ(findPanel(d, p)->column, c);
          }
          break;
        }
        case 4:
        case 5:
          changed = setShown(d, p, op == 5);
          what = "shown";
          if (changed) {
            EXPECT_EQ(isShown(d, p), op == 5);
            EXPECT_EQ(findPanel(d, p), findPanel(before, p)) << "showing and hiding moves nothing";
          }
          break;
        default:
          changed = setActiveTab(d, p);
          what = "active";
      }
      const std::string ctx = "seed " + std::to_string(seed) + " step " + std::to_string(step) + ": " + what + " " + p +
                              " " + t + " on " + str(before) + " -> " + str(d);
      ASSERT_EQ(dockProblem(d, all()), "") << ctx;
      ASSERT_EQ(changed, !(d == before)) << ctx;
      if (what != "shown" && what != "active" && changed) {
        ASSERT_TRUE(isShown(d, p)) << ctx;
      }
      ASSERT_EQ(dockFromJson(dockToJson(d), defaults()), d) << ctx;
      for (int c = 0; c < kDockColumns; ++c)
        for (const DockStack& s : d.columns[c]) {
          const int a = shownActive(d, s);
          ASSERT_EQ(a < 0, shownPanels(d, s).empty()) << ctx;
        }
    }
  }
}

}  // namespace
}  // namespace seed::ui
