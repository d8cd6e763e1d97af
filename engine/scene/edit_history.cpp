// SPDX-License-Identifier: MIT
#include "engine/scene/edit_history.h"

#include <algorithm>

namespace seed {
namespace {

Session withoutTimelines(Session s) {
  for (Seedling& sl : s.seedlings) {
    sl.shownVoxels = 0;
    sl.history.clear();
  }
  return s;
}

}  // namespace

bool sameEdits(const Session& a, const Session& b) {
  if (a.seedlings.size() != b.seedlings.size()) return false;
  return withoutTimelines(a) == withoutTimelines(b);
}

EditHistory::EditHistory(size_t capacity) : capacity_(std::max<size_t>(capacity, 2)) {}

void EditHistory::reset(const Session& session) {
  steps_.assign(1, session);
  at_ = 0;
}

bool EditHistory::commit(const Session& session) {
  if (steps_.empty()) {
    reset(session);
    return false;
  }
  if (session.seedlings.size() != steps_[at_].seedlings.size()) {
    reset(session);  // a seedling added or removed (the worker's own command): history restarts
    return false;
  }
  if (sameEdits(steps_[at_], session)) {
    steps_[at_] = session;  // the timelines moved: keep them current, no new step
    return false;
  }
  steps_.resize(at_ + 1);
  steps_.push_back(session);
  if (steps_.size() > capacity_) steps_.erase(steps_.begin(), steps_.begin() + (steps_.size() - capacity_));
  at_ = steps_.size() - 1;
  return true;
}

Session EditHistory::withTimelines(const Session& step, const Session& current) const {
  Session out = step;
  for (size_t i = 0; i < out.seedlings.size() && i < current.seedlings.size(); ++i) {
    out.seedlings[i].shownVoxels = current.seedlings[i].shownVoxels;
    out.seedlings[i].history = current.seedlings[i].history;
  }
  return out;
}

std::optional<Session> EditHistory::undo(const Session& current) {
  if (steps_.empty()) return std::nullopt;
  if (!sameEdits(steps_[at_], current)) commit(current);  // edits not committed yet are a step too
  if (!canUndo()) return std::nullopt;
  --at_;
  steps_[at_] = withTimelines(steps_[at_], current);
  return steps_[at_];
}

std::optional<Session> EditHistory::redo(const Session& current) {
  if (!canRedo() || !sameEdits(steps_[at_], current)) return std::nullopt;
  ++at_;
  steps_[at_] = withTimelines(steps_[at_], current);
  return steps_[at_];
}

}  // namespace seed
