// SPDX-License-Identifier: MIT
// Undo/redo of session edits: steps, coalescing, redo dropped by a new edit, the capacity, and
// the seedlings' timelines kept across undo and redo.
#include "engine/scene/edit_history.h"

#include <gtest/gtest.h>

#include "engine/scene/dataset.h"

namespace seed {
namespace {

Session base() {
  Result<LoadedSession> ls = openSessionOrVolume("phantom", {"/dataset/phantom/size=32"});
  SEED_CHECK(ls.ok());
  return ls->session;
}

Session withOpacity(Session s, float v) {
  s.transferFunctions.at(s.activeTransferFunction).opacity.back().opacity = v;
  return s;
}

TEST(EditHistory, UndoesAndRedoesEachCommittedStep) {
  EditHistory h;
  const Session s0 = base();
  h.reset(s0);
  EXPECT_FALSE(h.canUndo());
  EXPECT_FALSE(h.commit(s0)) << "no change, no step";
  Session s1 = withOpacity(s0, 0.3f);
  EXPECT_TRUE(h.commit(s1));
  Session s2 = s1;
  s2.camera.azimuthDeg += 15;
  EXPECT_TRUE(h.commit(s2));
  Session s3 = s2;
  s3.seeds.push_back(Seed{});
  EXPECT_TRUE(h.commit(s3));
  EXPECT_EQ(h.steps(), 4u);

  auto u = h.undo(s3);
  ASSERT_TRUE(u);
  EXPECT_EQ(*u, s2);
  u = h.undo(*u);
  EXPECT_EQ(*u, s1);
  u = h.undo(*u);
  EXPECT_EQ(*u, s0);
  EXPECT_FALSE(h.undo(*u)) << "nothing before the first step";
  auto r = h.redo(s0);
  EXPECT_EQ(*r, s1);
  r = h.redo(*r);
  EXPECT_EQ(*r, s2);
  // A new edit after an undo drops the redo steps.
  Session other = withOpacity(s2, 0.9f);
  EXPECT_TRUE(h.commit(other));
  EXPECT_FALSE(h.canRedo());
  EXPECT_EQ(*h.undo(other), s2);
}

TEST(EditHistory, AnUncommittedEditIsUndoneToo) {
  // An edit still in progress when undo is pressed (no commit yet) counts as a step.
  EditHistory h;
  const Session s0 = base();
  h.reset(s0);
  const Session s1 = withOpacity(s0, 0.25f);
  auto u = h.undo(s1);
  ASSERT_TRUE(u);
  EXPECT_EQ(*u, s0);
  EXPECT_EQ(*h.redo(*u), s1);
}

TEST(EditHistory, TimelinesStayAsTheyAre) {
  // Growth is not an edit: committing a grown timeline adds no step, and undo keeps it.
  EditHistory h;
  Session s0 = base();
  ASSERT_FALSE(s0.seedlings.empty());
  h.reset(s0);
  Session s1 = withOpacity(s0, 0.4f);
  ASSERT_TRUE(h.commit(s1));
  Session grown = s1;
  grown.seedlings[0].shownVoxels = 1500;
  grown.seedlings[0].history.push_back(GrowthSegment{800, grown.seedlings[0].growth});
  EXPECT_FALSE(h.commit(grown)) << "a timeline move is not an undo step";
  auto u = h.undo(grown);
  ASSERT_TRUE(u);
  EXPECT_EQ(u->seedlings[0].shownVoxels, 1500);
  EXPECT_EQ(u->seedlings[0].history, grown.seedlings[0].history);
  EXPECT_TRUE(sameEdits(*u, s0));
  // Adding a seedling is a command, not an edit: the history restarts there.
  Session added = *u;
  added.seedlings.push_back(added.seedlings[0]);
  EXPECT_FALSE(h.commit(added));
  EXPECT_FALSE(h.canUndo());
  EXPECT_EQ(h.steps(), 1u);
  EXPECT_FALSE(h.undo(added));
}

TEST(EditHistory, KeepsAtLeastAHundredStepsAndDropsTheOldest) {
  EditHistory h(150);
  Session s = base();
  h.reset(s);
  for (int i = 1; i <= 400; ++i) ASSERT_TRUE(h.commit(withOpacity(s, float(i) / 1000.0f)));
  EXPECT_EQ(h.steps(), 150u);
  Session at = withOpacity(s, 0.4f);
  int undone = 0;
  while (auto u = h.undo(at)) {
    at = *u;
    ++undone;
  }
  EXPECT_EQ(undone, 149);
  EXPECT_EQ(at, withOpacity(s, 0.251f)) << "the oldest kept step: 400 - 149";
}

}  // namespace
}  // namespace seed
