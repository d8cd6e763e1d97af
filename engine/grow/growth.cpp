// SPDX-License-Identifier: MIT
#include "engine/grow/growth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "engine/base/memory_stage.h"

namespace seed {
namespace {

Status validate(const Sampler& sampler, const PriorityField* vesselness, const GrowthSettings& s) {
  const glm::ivec3 d = sampler.volume().dims();
  const std::string file = sampler.volume().name();
  if (sampler.volume().geometry().voxelCount() >= (int64_t(1) << 32))
    return Error{file, "volume", "growth supports at most 2^32 - 1 voxels"};
  const glm::ivec3 p = s.seedVoxel;
  if (p.x < 0 || p.y < 0 || p.z < 0 || p.x >= d.x || p.y >= d.y || p.z >= d.z)
    return Error{file, "seedVoxel",
                 "seed (" + std::to_string(p.x) + ", " + std::to_string(p.y) + ", " + std::to_string(p.z) +
                     ") is outside the volume " + std::to_string(d.x) + "x" + std::to_string(d.y) + "x" +
                     std::to_string(d.z)};
  const PriorityWeights& w = s.weights;
  for (float x : {w.classification, w.gradient, w.position, w.vesselness})
    if (!std::isfinite(x) || x < 0) return Error{file, "weights", "weights must be finite and >= 0"};
  if (!(w.sum() > 0)) return Error{file, "weights", "at least one weight must be > 0"};
  if (w.position > 0 && !(s.positionFalloffMm > 0))
    return Error{file, "positionFalloffMm", "must be > 0 when the position term is weighted"};
  if (w.vesselness > 0 && (vesselness == nullptr || vesselness->dims != d))
    return Error{file, "weights.vesselness", "needs a vesselness field on the volume's grid"};
  if (std::isnan(s.eligibility) || std::isnan(s.priorityFloor))
    return Error{file, "eligibility", "eligibility and priorityFloor must not be NaN"};
  if (s.maxVoxels < 0) return Error{file, "maxVoxels", "must be >= 0 (0 = no limit)"};
  if (s.leakAfterVoxels < 0) return Error{file, "leakControl/afterVoxels", "must be >= 0 (0 = off)"};
  if (s.leakWindow < 1) return Error{file, "leakControl/window", "must be >= 1"};
  if (!(s.leakCollapse > 0 && s.leakCollapse < 1)) return Error{file, "leakControl/collapse", "must be in (0, 1)"};
  if (s.leakPatience < 1) return Error{file, "leakControl/patience", "must be >= 1"};
  if (s.gapVoxels < 0 || s.gapVoxels > 4) return Error{file, "bridge/gapVoxels", "must be in [0, 4] (0 = off)"};
  if (s.gapFillLines < 1 || s.gapFillLines > 13) return Error{file, "bridge/fillLines", "must be in [1, 13]"};
  return okStatus();
}

// Max-heap order: higher priority first, then nearer the seed, then first queued.
struct Lower {
  template <typename E>
  bool operator()(const E& a, const E& b) const noexcept {
    if (a.priority != b.priority) return a.priority < b.priority;
    if (a.shell != b.shell) return a.shell > b.shell;
    return a.seq > b.seq;
  }
};

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

std::string voxelText(glm::ivec3 v) {
  return "(" + std::to_string(v.x) + ", " + std::to_string(v.y) + ", " + std::to_string(v.z) + ")";
}

}  // namespace

const char* growthStopName(GrowthStop s) {
  switch (s) {
    case GrowthStop::None:
      return "growing";
    case GrowthStop::Exhausted:
      return "exhausted";
    case GrowthStop::Budget:
      return "budget";
    case GrowthStop::BelowFloor:
      return "below-floor";
    case GrowthStop::Leak:
      return "leak";
  }
  return "?";
}

Result<Growth> Growth::create(const Sampler& sampler, const PriorityField* vesselness, const GrowthSettings& settings) {
  Status ok = validate(sampler, vesselness, settings);
  if (!ok) return ok.error();
  return Growth(sampler, vesselness, settings);
}

Growth::Growth(const Sampler& sampler, const PriorityField* vesselness, const GrowthSettings& settings)
    : sampler_(&sampler),
      vesselness_(vesselness),
      settings_(settings),
      priority_(sampler, vesselness, settings.weights, settings.material, settings.seedVoxel,
                settings.positionFalloffMm),
      dims_(sampler.volume().dims()),
      paddedDims_(dims_ + 2),
      spacingMm_(sampler.spacingMm()),
      checkFinite_(sampler.volume().nonFiniteCount() > 0) {
  int n = 0;
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0 && dz == 0) continue;
        steps_[n] = {dx, dy, dz};
        offsets_[n] = (int64_t(dz) * dims_.y + dy) * dims_.x + dx;
        paddedOffsets_[n] = (int64_t(dz) * paddedDims_.y + dy) * paddedDims_.x + dx;
        ++n;
      }
  state_.resize(size_t(paddedDims_.x) * paddedDims_.y * paddedDims_.z);
  invShellMm_ = 4.0f / std::min({spacingMm_.x, spacingMm_.y, spacingMm_.z});
  detectSlabs();
  rebuildQueue();
}

void Growth::rebuildQueue() {
  const int px = paddedDims_.x, py = paddedDims_.y, pz = paddedDims_.z;
  std::fill(state_.begin(), state_.end(), kUnseen);
  // The padding is never eligible: the neighbour loop needs no bounds checks.
  const int64_t pslice = int64_t(px) * py;
  std::fill_n(state_.begin(), pslice, kRejected);
  std::fill_n(state_.begin() + (pz - 1) * pslice, pslice, kRejected);
  for (int k = 1; k < pz - 1; ++k) {
    uint8_t* s = state_.data() + k * pslice;
    std::fill_n(s, px, kRejected);
    std::fill_n(s + (py - 1) * int64_t(px), px, kRejected);
    for (int j = 1; j < py - 1; ++j) s[int64_t(j) * px] = s[int64_t(j) * px + px - 1] = kRejected;
  }
  resetBridges();
  heap_.clear();
  for (Shell& sh : lane_) {
    sh.items.clear();
    sh.head = 0;
  }
  laneShell_ = 0;
  laneCount_ = 0;
  seq_ = 0;
  auto padded = [&](glm::ivec3 v) { return (int64_t(v.z + 1) * py + v.y + 1) * px + v.x + 1; };
  for (const GrownVoxel& g : timeline_) state_[padded(voxelOf(g.index))] = kGrown;
  for (const GrownVoxel& g : timeline_) visitNeighbours(g.index);
  // The seed is always queued (and grown first on an empty timeline), eligible or not.
  const glm::ivec3 s = settings_.seedVoxel;
  const int64_t ps = padded(s);
  if (state_[ps] == kUnseen || state_[ps] == kRejected) {
    const VoxelTerms t = terms(s);
    state_[ps] = kQueued;
    const uint32_t index = uint32_t((int64_t(s.z) * dims_.y + s.y) * dims_.x + s.x);
    push(t.finite && t.inValueRange ? t.priority : 0.0f, index, s);
  }
  stepOf_.clear();
  stop_ = GrowthStop::None;
  leak_ = LeakState{};  // replayed from the timeline's priorities
  if (settings_.leakAfterVoxels > 0)
    for (size_t k = 0; k < timeline_.size(); ++k) leakStep(int64_t(k), timeline_[k].priority);
  leak_.stopped = false;
}

float Growth::priorityOf(int64_t index, glm::ivec3 voxel) const {
  const float value = sampler_->voxelValue(voxel.x, voxel.y, voxel.z);
  bool ok = !checkFinite_ || std::isfinite(sampler_->volume().at(index));
  if (settings_.useValueRange) ok = ok && value >= settings_.rangeLo && value <= settings_.rangeHi;
  return ok ? priority_(index, voxel, value) : std::numeric_limits<float>::quiet_NaN();
}

void Growth::consider(int64_t padded, int64_t index, glm::ivec3 voxel) {
  const float p = priorityOf(index, voxel);
  if (!(p >= settings_.eligibility)) {
    state_[padded] = kRejected;
    return;
  }
  state_[padded] = kQueued;
  push(p, uint32_t(index), voxel);
}

void Growth::push(float p, uint32_t index, glm::ivec3 voxel) {
  const glm::vec3 d = glm::vec3(voxel - settings_.seedVoxel) * spacingMm_;
  const uint32_t shell = uint32_t(std::sqrt(glm::dot(d, d)) * invShellMm_);  // == growthDistanceKey
  if (p == 1.0f) {
    if (shell >= lane_.size()) lane_.resize(size_t(shell) + 1);
    lane_[shell].items.push_back(index);
    laneShell_ = laneCount_ == 0 ? shell : std::min(laneShell_, shell);
    ++laneCount_;
    ++seq_;
    return;
  }
  heap_.push_back({p, shell, seq_++, index});
  std::push_heap(heap_.begin(), heap_.end(), Lower{});
}

float Growth::topPriority() const { return laneCount_ > 0 ? 1.0f : heap_.front().priority; }

Growth::Entry Growth::pop() {
  if (laneCount_ > 0) {
    while (lane_[laneShell_].head == lane_[laneShell_].items.size()) {
      Shell& done = lane_[laneShell_];
      std::vector<uint32_t>().swap(done.items);  // drained: its memory goes back
      done.head = 0;
      ++laneShell_;
    }
    Shell& sh = lane_[laneShell_];
    const uint32_t index = sh.items[sh.head++];
    --laneCount_;
    return {1.0f, laneShell_, 0, index};
  }
  std::pop_heap(heap_.begin(), heap_.end(), Lower{});
  const Entry e = heap_.back();
  heap_.pop_back();
  return e;
}

void Growth::visitNeighbours(uint32_t index) {
  const glm::ivec3 v = voxelOf(index);
  const int64_t p = (int64_t(v.z + 1) * paddedDims_.y + v.y + 1) * paddedDims_.x + v.x + 1;
  if (settings_.gapVoxels == 0) {
    for (int n = 0; n < 26; ++n) {
      const int64_t q = p + paddedOffsets_[n];
      if (state_[q] != kUnseen) continue;
      consider(q, int64_t(index) + offsets_[n], v + steps_[n]);
    }
    return;
  }
  for (int n = 0; n < 26; ++n) {
    const int64_t q = p + paddedOffsets_[n];
    if (state_[q] == kUnseen) consider(q, int64_t(index) + offsets_[n], v + steps_[n]);
    // An ineligible neighbour of a grown voxel is the first voxel of a possible bridge.
    if (state_[q] == kRejected && (gapDepth_[q] == 0 || gapDepth_[q] > 1))
      markGap(q, uint32_t(int64_t(index) + offsets_[n]), 1, index);
  }
}

std::vector<GrownVoxel> Growth::advance(int64_t n) {
  MemoryStage stage("growth");
  std::vector<GrownVoxel> out;
  out.reserve(size_t(std::clamp<int64_t>(n, 0, 1 << 16)));
  const int64_t start = size();
  auto currentStop = [&] {
    if (leak_.stopped) return GrowthStop::Leak;
    const bool pending = pendingHead_ < pending_.size();
    if (heap_.empty() && laneCount_ == 0 && !pending) return GrowthStop::Exhausted;
    if (settings_.maxVoxels > 0 && size() >= settings_.maxVoxels) return GrowthStop::Budget;
    if (!pending && size() > 0 && topPriority() < settings_.priorityFloor) return GrowthStop::BelowFloor;
    return GrowthStop::None;
  };
  while (int64_t(out.size()) < n && (stop_ = currentStop()) == GrowthStop::None) {
    Entry e;
    if (pendingHead_ < pending_.size()) {
      // Bridged and filled voxels (gap bridging) come before the queue's next.
      e.index = pending_[pendingHead_].index;
      e.priority = pending_[pendingHead_].priority;
      if (++pendingHead_ == pending_.size()) {
        pending_.clear();
        pendingHead_ = 0;
      }
    } else {
      e = pop();
      if (settings_.gapVoxels > 0 && queueBridge(e.index, e.priority)) continue;
    }
    const glm::ivec3 v = voxelOf(e.index);
    state_[paddedOf(v)] = kGrown;
    timeline_.push_back({e.index, e.priority});
    if (!stepOf_.empty()) stepOf_[e.index] = uint32_t(timeline_.size());
    out.push_back({e.index, e.priority});
    visitNeighbours(e.index);
    if (settings_.gapVoxels > 0) fillAround(e.index, e.priority);
    if (settings_.leakAfterVoxels > 0) {
      leakStep(size() - 1, e.priority);
      if (leak_.stopped) {
        // Pruned back to where the collapse began: the queue is rebuilt from the shorter
        // timeline, and this call returns only what is still in it.
        const int64_t keep = leak_.lowSince;
        timeline_.resize(size_t(keep));
        rebuildQueue();
        leak_.stopped = true;
        out.resize(size_t(std::max<int64_t>(0, keep - start)));
        break;
      }
    }
  }
  stop_ = currentStop();
  return out;
}

GrownVoxel Growth::voxelAt(int64_t step) const {
  SEED_CHECK(step >= 0 && step < size());
  return timeline_[size_t(step)];
}

glm::ivec3 Growth::voxelOf(uint32_t index) const {
  // 32-bit divisions (indices are < 2^32): about half the cost of 64-bit ones in the grow loop.
  const uint32_t nx = uint32_t(dims_.x), ny = uint32_t(dims_.y);
  const uint32_t row = index / nx;
  return {int(index - row * nx), int(row % ny), int(row / ny)};
}

void Growth::leakStep(int64_t step, float priority) {
  const double a = 1.0 / double(settings_.leakWindow);
  leak_.mean += a * (double(priority) - leak_.mean);
  if (step + 1 >= settings_.leakWindow) leak_.peak = std::max(leak_.peak, leak_.mean);
  const bool low = step + 1 > settings_.leakAfterVoxels && leak_.mean < settings_.leakCollapse * leak_.peak;
  if (!low) {
    leak_.lowSince = -1;
    return;
  }
  if (leak_.lowSince < 0) leak_.lowSince = step;
  if (step + 1 - leak_.lowSince >= settings_.leakPatience) leak_.stopped = true;
}

void Growth::adopt(const std::vector<uint32_t>& indices) {
  SEED_CHECK(timeline_.empty());
  timeline_.reserve(indices.size());
  for (uint32_t i : indices) {
    SEED_CHECK(int64_t(i) < sampler_->volume().geometry().voxelCount());
    timeline_.push_back({i, 1.0f});
  }
  rebuildQueue();
}

void Growth::truncate(int64_t step) {
  SEED_CHECK(step >= 0 && step <= size());
  timeline_.resize(size_t(step));
  rebuildQueue();
}

Status Growth::setSettings(const GrowthSettings& settings) {
  Status ok = validate(*sampler_, vesselness_, settings);
  if (!ok) return ok;
  settings_ = settings;
  priority_ = PriorityFunction(*sampler_, vesselness_, settings.weights, settings.material, settings.seedVoxel,
                               settings.positionFalloffMm);
  detectSlabs();
  rebuildQueue();
  return okStatus();
}

size_t Growth::bytes() const {
  size_t lane = lane_.capacity() * sizeof(Shell);
  for (const Shell& sh : lane_) lane += sh.items.capacity() * sizeof(uint32_t);
  return state_.capacity() + heap_.capacity() * sizeof(Entry) + timeline_.capacity() * sizeof(GrownVoxel) +
         stepOf_.capacity() * sizeof(uint32_t) + lane + gapDepth_.capacity() + via_.size() * 32 +
         pending_.capacity() * sizeof(GrownVoxel);
}

bool Growth::grownBefore(glm::ivec3 v, int64_t step) const {
  if (v.x < 0 || v.y < 0 || v.z < 0 || v.x >= dims_.x || v.y >= dims_.y || v.z >= dims_.z) return false;
  if (step >= size()) return state_[(int64_t(v.z + 1) * paddedDims_.y + v.y + 1) * paddedDims_.x + v.x + 1] == kGrown;
  if (step <= 0) return false;
  if (stepOf_.empty()) {
    MemoryStage stage("growth step index");
    stepOf_.assign(size_t(dims_.x) * dims_.y * dims_.z, 0);
    for (size_t k = 0; k < timeline_.size(); ++k) stepOf_[timeline_[k].index] = uint32_t(k + 1);
  }
  const uint32_t s = stepOf_[size_t((int64_t(v.z) * dims_.y + v.y) * dims_.x + v.x)];
  return s > 0 && int64_t(s) <= step;
}

Growth::VoxelTerms Growth::terms(glm::ivec3 v) const {
  VoxelTerms t;
  t.voxel = v;
  const int64_t index = (int64_t(v.z) * dims_.y + v.y) * dims_.x + v.x;
  t.value = sampler_->voxelValue(v.x, v.y, v.z);
  t.finite = !checkFinite_ || std::isfinite(sampler_->volume().at(index));
  t.inValueRange = !settings_.useValueRange || (t.value >= settings_.rangeLo && t.value <= settings_.rangeHi);
  const PriorityWeights& w = settings_.weights;
  if (w.classification > 0) t.classification = priority_.classification(t.value);
  if (w.gradient > 0) t.gradient = priority_.gradient(v);
  if (w.position > 0) t.position = priority_.position(v);
  if (w.vesselness > 0 && vesselness_) t.vesselness = vesselness_->values[size_t(index)];
  t.priority = priority_(index, v, t.value);
  return t;
}

std::string Growth::describe(const VoxelTerms& t) const {
  std::string s = voxelText(t.voxel) + " value " + num(t.value);
  if (!t.finite) return s + " is not finite";
  if (!t.inValueRange)
    return s + " lies outside the value range [" + num(settings_.rangeLo) + ", " + num(settings_.rangeHi) + "]";
  s += ", priority " + num(t.priority) + (t.priority >= settings_.eligibility ? " >= " : " < ") + "eligibility " +
       num(settings_.eligibility) + " (";
  const PriorityWeights& w = settings_.weights;
  const float sum = w.sum();
  std::string terms;
  auto add = [&](const char* name, float weight, float value, const std::string& why) {
    if (!(weight > 0)) return;
    if (!terms.empty()) terms += ", ";
    terms += std::string(name) + " " + num(value) + " x weight " + num(weight / sum) + why;
  };
  const TargetMaterial& m = settings_.material;
  std::string materialWhy;
  if (t.classification < 1 && m.source == MaterialSource::ValueRange)
    materialWhy = ": value " + num(t.value) + " vs material [" + num(m.lo) + ", " + num(m.hi) + "]" +
                  (m.softness > 0 ? " softness " + num(m.softness) : "");
  else if (t.classification < 1)
    materialWhy = ": the material's opacity map at " + num(t.value);
  add("classification", w.classification, t.classification, materialWhy);
  add("gradient", w.gradient, t.gradient, "");
  add("position", w.position, t.position,
      t.position < 1 ? ": falloff " + num(settings_.positionFalloffMm) + " mm" : std::string());
  add("vesselness", w.vesselness, t.vesselness, "");
  return s + terms + ")";
}

std::string Growth::whyStopped() const {
  switch (stop_) {
    case GrowthStop::None:
      return "";
    case GrowthStop::Budget:
      return "reached maxVoxels " + std::to_string(settings_.maxVoxels);
    case GrowthStop::Leak:
      return "leak control: the running priority fell below " + num(settings_.leakCollapse) + " x its peak for " +
             std::to_string(settings_.leakPatience) + " voxels; pruned back to " + std::to_string(size()) + " voxels";
    case GrowthStop::BelowFloor:
      return "the best queued voxel, priority " + num(queueSize() == 0 ? 0.0f : topPriority()) +
             ", is below priorityFloor " + num(settings_.priorityFloor);
    case GrowthStop::Exhausted:
      break;
  }
  if (size() == 0) return "nothing to grow";
  if (size() > 1)
    return "no voxel next to the seedling's " + std::to_string(size()) + " voxels qualifies (eligibility " +
           num(settings_.eligibility) + (settings_.useValueRange ? ", value range on" : "") + ")";
  // Only the seed grew: the seed's own terms and those of its best neighbour say which failed.
  const glm::ivec3 seed = voxelOf(timeline_[0].index);
  const VoxelTerms st = terms(seed);
  std::string s = "only the seed grew. Seed " + describe(st) + ". ";
  bool any = false;
  VoxelTerms best;
  for (int n = 0; n < 26; ++n) {
    const glm::ivec3 q = seed + steps_[n];
    if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= dims_.x || q.y >= dims_.y || q.z >= dims_.z) continue;
    const VoxelTerms t = terms(q);
    const auto score = [](const VoxelTerms& x) { return x.finite && x.inValueRange ? x.priority : -1.0f; };
    if (!any || score(t) > score(best)) best = t;
    any = true;
  }
  if (!any) return s + "It has no neighbours";
  return s + "No neighbour qualifies; the best, " + describe(best);
}

}  // namespace seed
