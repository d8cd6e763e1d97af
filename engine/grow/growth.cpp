// SPDX-License-Identifier: MIT
#include "engine/grow/growth.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/base/memory_stage.h"

namespace seed {
namespace {

constexpr uint8_t kUnseen = 0, kQueued = 1, kGrown = 2, kRejected = 3;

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
  return okStatus();
}

// Max-heap order: higher priority first, then the smaller linear index.
struct Lower {
  template <typename E>
  bool operator()(const E& a, const E& b) const noexcept {
    return a.priority < b.priority || (a.priority == b.priority && a.index > b.index);
  }
};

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
  heap_.clear();
  auto padded = [&](glm::ivec3 v) { return (int64_t(v.z + 1) * py + v.y + 1) * px + v.x + 1; };
  for (const GrownVoxel& g : timeline_) state_[padded(voxelOf(g.index))] = kGrown;
  for (const GrownVoxel& g : timeline_) visitNeighbours(g.index);
  const glm::ivec3 s = settings_.seedVoxel;
  const int64_t ps = padded(s);
  if (state_[ps] == kUnseen) consider(ps, (int64_t(s.z) * dims_.y + s.y) * dims_.x + s.x, s);
  stop_ = GrowthStop::None;
}

void Growth::consider(int64_t padded, int64_t index, glm::ivec3 voxel) {
  const float value = sampler_->voxelValue(voxel.x, voxel.y, voxel.z);
  bool ok = !checkFinite_ || std::isfinite(sampler_->volume().at(index));
  if (settings_.useValueRange) ok = ok && value >= settings_.rangeLo && value <= settings_.rangeHi;
  const float p = ok ? priority_(index, voxel, value) : 0.0f;
  if (!ok || !(p >= settings_.eligibility)) {
    state_[padded] = kRejected;
    return;
  }
  state_[padded] = kQueued;
  heap_.push_back({p, uint32_t(index)});
  std::push_heap(heap_.begin(), heap_.end(), Lower{});
}

void Growth::visitNeighbours(uint32_t index) {
  const glm::ivec3 v = voxelOf(index);
  const int64_t p = (int64_t(v.z + 1) * paddedDims_.y + v.y + 1) * paddedDims_.x + v.x + 1;
  for (int n = 0; n < 26; ++n) {
    const int64_t q = p + paddedOffsets_[n];
    if (state_[q] != kUnseen) continue;
    consider(q, int64_t(index) + offsets_[n], v + steps_[n]);
  }
}

std::vector<GrownVoxel> Growth::advance(int64_t n) {
  MemoryStage stage("growth");
  std::vector<GrownVoxel> out;
  out.reserve(size_t(std::clamp<int64_t>(n, 0, 1 << 16)));
  auto currentStop = [&] {
    if (heap_.empty()) return GrowthStop::Exhausted;
    if (settings_.maxVoxels > 0 && size() >= settings_.maxVoxels) return GrowthStop::Budget;
    if (heap_.front().priority < settings_.priorityFloor) return GrowthStop::BelowFloor;
    return GrowthStop::None;
  };
  while (int64_t(out.size()) < n && (stop_ = currentStop()) == GrowthStop::None) {
    std::pop_heap(heap_.begin(), heap_.end(), Lower{});
    const Entry e = heap_.back();
    heap_.pop_back();
    const glm::ivec3 v = voxelOf(e.index);
    state_[(int64_t(v.z + 1) * paddedDims_.y + v.y + 1) * paddedDims_.x + v.x + 1] = kGrown;
    timeline_.push_back({e.index, e.priority});
    out.push_back({e.index, e.priority});
    visitNeighbours(e.index);
  }
  stop_ = currentStop();
  return out;
}

GrownVoxel Growth::voxelAt(int64_t step) const {
  SEED_CHECK(step >= 0 && step < size());
  return timeline_[size_t(step)];
}

glm::ivec3 Growth::voxelOf(uint32_t index) const {
  const int64_t row = int64_t(index) / dims_.x;
  return {int(int64_t(index) - row * dims_.x), int(row % dims_.y), int(row / dims_.y)};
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
  rebuildQueue();
  return okStatus();
}

size_t Growth::bytes() const {
  return state_.capacity() + heap_.capacity() * sizeof(Entry) + timeline_.capacity() * sizeof(GrownVoxel);
}

}  // namespace seed
