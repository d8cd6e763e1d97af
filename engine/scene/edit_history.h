// SPDX-License-Identifier: MIT
#pragma once
// Undo and redo of session edits (TF, mattes, seeds, priorities, lighting, camera, ...). A step
// is a whole Session value, recorded when edits rest (the front end commits after a drag ends,
// so a drag is one step). Growth is not an edit: each seedling's timeline (shownVoxels, history)
// stays as it is across undo and redo, on the timeline where the playback controls move it.
// Adding or removing a seedling is a command of its own (it makes or drops a distance channel
// and a timeline), not an edit: the history restarts there.
#include <cstddef>
#include <optional>
#include <vector>

#include "engine/scene/session.h"

namespace seed {

class EditHistory {
 public:
  explicit EditHistory(size_t capacity = 200);  // steps kept (>= 2); the oldest go first
  // A new session (opened or loaded): the history holds only it.
  void reset(const Session& session);
  // Records `session` as a new step when it differs from the current one in anything but the
  // seedlings' timelines; drops the redo steps. Returns whether a step was recorded. Another
  // seedling count restarts the history at `session`.
  bool commit(const Session& session);
  bool canUndo() const { return at_ > 0; }
  bool canRedo() const { return at_ + 1 < steps_.size(); }
  // The session one step back (forward), with `current`'s seedling timelines kept.
  std::optional<Session> undo(const Session& current);
  std::optional<Session> redo(const Session& current);
  size_t steps() const { return steps_.size(); }
  size_t position() const { return at_; }  // 0-based index of the current step

 private:
  Session withTimelines(const Session& step, const Session& current) const;
  std::vector<Session> steps_;
  size_t at_ = 0, capacity_;
};

// a and b equal in everything undo covers (all but the seedlings' timelines).
bool sameEdits(const Session& a, const Session& b);

}  // namespace seed
