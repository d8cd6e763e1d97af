// SPDX-License-Identifier: MIT
#include "engine/render/sample_cache.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <sstream>

#include "engine/base/memory_stage.h"
#include "engine/base/parallel.h"
#include "engine/render/normal_codec.h"
#include "engine/render/ray_values_simd.h"

namespace seed {
namespace {

constexpr int kRunMax = 65535;
std::atomic<bool> useSimdRayValues{true};

inline uint8_t quantize(float x) noexcept {  // [0,1] -> 0..255, rounding, clamped
  const float q = x * 255.0f + 0.5f;
  return q >= 255.0f ? 255 : (q > 0.0f ? uint8_t(q) : 0);
}

// Walks the stored/skipped pattern of one ray and emits runs, splitting long ones.
class RunWriter {
 public:
  template <typename Emit>
  void stored(Emit&& emit) {
    if (count_ == 0 || skip_ > 0 || count_ == kRunMax) {
      if (count_ > 0) emit(CacheRun{uint16_t(pendingSkip_), uint16_t(count_)});
      while (skip_ > kRunMax) {
        emit(CacheRun{uint16_t(kRunMax), 0});
        skip_ -= kRunMax;
      }
      pendingSkip_ = skip_;
      skip_ = 0;
      count_ = 0;
    }
    ++count_;
  }
  void skipped() { ++skip_; }
  template <typename Emit>
  void finish(Emit&& emit) {
    if (count_ > 0) emit(CacheRun{uint16_t(pendingSkip_), uint16_t(count_)});
  }

 private:
  int64_t skip_ = 0, pendingSkip_ = 0;
  int count_ = 0;
};

std::string mib(uint64_t bytes) {
  std::ostringstream os;
  os.precision(1);
  os << std::fixed << bytes / (1024.0 * 1024.0) << " MiB";
  return os.str();
}

}  // namespace

void SampleCache::enableSimdValues(bool on) { useSimdRayValues = on; }

Result<SampleCache> SampleCache::build(const Sampler& sampler, const ViewGeometry& view, const Sampling& sampling,
                                       const Shading& shading, CacheChannels channels,
                                       const CacheBuildOptions& options) {
  MemoryStage stage("sample cache", options.memoryBudgetBytes);
  if (!(sampling.stepVoxels > 0.0f) || !std::isfinite(sampling.stepVoxels))
    return Error{"", "sampling.stepVoxels", "must be a finite number > 0"};
  SampleCache cache(view);
  cache.sampling_ = sampling;
  cache.channels_ = channels;
  cache.spacing_ = sampler.spacingMm();
  cache.stepMm_ = seed::stepMm(sampling, cache.spacing_);
  cache.valueMin_ = sampler.minValue();
  const float range = sampler.maxValue() - sampler.minValue();
  cache.valueScale_ = range > 0 ? range / 255.0f : 1.0f;
  // The largest gradient is a whole-volume pass: only a cache with the gradient channel needs it.
  const float maxG = channels.gradientMagnitude ? sampler.maxGradientMagnitude() : 0.0f;
  cache.gradScale_ = maxG > 0 ? maxG / 255.0f : 1.0f;

  const int64_t rayCount = view.rayCount();
  const int width = view.width(), height = view.height();
  const glm::vec3 invSpacing = 1.0f / cache.spacing_;
  const float step = cache.stepMm_;
  const TransparentRange transparent = sampling.transparent;
  auto samplePoint = [&](const Ray& r, int k) {
    return (r.originMm + r.dirMm * (r.tNear + (k + 0.5f) * step)) * invSpacing;
  };
  if (channels.seedlings < 0 || channels.seedlings > 64)
    return Error{"", "seedlings", "between 0 and 64 seedlings per cache"};
  if (channels.seedlings > 0 && !(channels.maxDistanceMm > 0.0f && std::isfinite(channels.maxDistanceMm)))
    return Error{"", "maxDistanceMm", "must be a finite number > 0"};
  cache.distScale_ = channels.maxDistanceMm / 254.0f;
  const int bytesPerSample = 3 + (channels.gradientMagnitude ? 1 : 0) + channels.seedlings;
  auto overBudget = [&](uint64_t kept, uint64_t runs, uint64_t records, uint64_t words) -> std::optional<Error> {
    const uint64_t need = kept * bytesPerSample + runs * sizeof(CacheRun) + records * sizeof(RayRecord) + words * 12;
    if (need <= options.memoryBudgetBytes) return std::nullopt;
    std::ostringstream os;
    os << "the cache needs " << mib(need) << " (" << kept << " samples kept at a step of " << sampling.stepVoxels
       << " voxels), more than the budget of " << mib(options.memoryBudgetBytes)
       << "; use a larger step or a smaller image";
    return Error{"", "memoryBudgetBytes", os.str()};
  };

  // One pass over every in-box sample: classify by the value, and where the sample is stored,
  // take the gradient from the same cell (the sampler computes it on demand). Rows write their
  // own buffers (sizes are known only afterwards); they are then copied into place.
  NormalFrame frame;
  frame.right = view.rightMm();
  frame.up = view.upMm();
  frame.back = view.towardEyeMm();
  frame.zeroCode = uint16_t(zeroGradientCode());
  frame.zero = 1e-6f * std::max(range, 1e-30f) / std::min({cache.spacing_.x, cache.spacing_.y, cache.spacing_.z});
  frame.zero2Hi = float(double(frame.zero) * frame.zero * (1.0 + 1e-5));
  frame.zero2Lo = float(double(frame.zero) * frame.zero * (1.0 - 1e-5));
  if (!std::isfinite(frame.zero2Hi)) frame.zero2Hi = INFINITY, frame.zero2Lo = -1.0f;  // always the root
  const float invValue = 1.0f / cache.valueScale_, invGrad = 1.0f / cache.gradScale_;
  struct RowOut {
    std::vector<uint8_t> value, grad;
    std::vector<uint16_t> normal;
    std::vector<CacheRun> runs;
    int64_t total = 0;
  };
  std::vector<RowOut> rows(static_cast<size_t>(height));
  std::vector<uint64_t> keptPerRay(size_t(rayCount), 0);
  std::vector<uint32_t> runsPerRay(size_t(rayCount), 0);
  std::vector<float> tNear(size_t(rayCount), 0.0f);
  std::atomic<int64_t> rowsDone{0};
  std::atomic<uint64_t> keptSoFar{0};
  std::atomic<bool> tooMany{false};
  const uint64_t keptLimit = options.memoryBudgetBytes / uint64_t(bytesPerSample) + 1;
  // Empty-space skipping: a cell whose block's values all lie in the transparent range gives a
  // transparent sample whatever its fractions (trilinear is a convex blend of the corners), so its
  // sample is skipped unread. The margin covers the blend's rounding (a few ulps).
  // The values along a ray through the SIMD loop (ray_values_simd.h, bit-identical to the
  // kernel's), when the volume allows it and a transparent range makes classification worth it;
  // that loop reads every sample, so it needs no block ranges.
  const bool simdValues = transparent.enabled && useSimdRayValues && rayValuesSimdSupported(sampler.volume());
  std::vector<uint8_t> skipBlock;
  const Sampler::BlockRanges* blocks = nullptr;
  if (transparent.enabled && !simdValues) {
    blocks = &sampler.blockRanges();
    skipBlock.resize(blocks->lo.size());
    for (size_t b = 0; b < skipBlock.size(); ++b) {
      const float lo = blocks->lo[b], hi = blocks->hi[b];
      const float margin = 1e-5f * std::max({std::fabs(lo), std::fabs(hi), 1e-30f});
      skipBlock[b] = lo - margin >= transparent.lo && hi + margin <= transparent.hi;
    }
  }
  RaySamples simdRay;
  simdRay.data = sampler.volume().bytes().data();
  simdRay.bytes = int32_t(std::min<size_t>(sampler.volume().bytes().size(), INT32_MAX));
  simdRay.type = sampler.volume().type();
  simdRay.dims = sampler.volume().dims();
  simdRay.invSpacing = invSpacing;
  simdRay.stepMm = step;
  // Rows coarse to fine when someone watches them (a preview is whole early); rows own their
  // buffers, so the order changes nothing in the cache.
  std::vector<int> order;
  if (options.rowDone) order = coarseToFineRows(height);
  if (options.start) options.start(cache);
  sampler.visit([&](const auto& kernel) {
    parallelFor(height, options.threads, 1, [&](int64_t y0, int64_t y1) {
      std::vector<float> rayValues, gx, gy, gz;  // per ray, reused
      std::vector<int32_t> stored, inside;
      for (int64_t i = y0; i < y1; ++i) {
        const int y = order.empty() ? int(i) : order[size_t(i)];
        if (cancelled(options.progress) || tooMany.load(std::memory_order_relaxed)) return;
        RowOut& out = rows[size_t(y)];
        auto emit = [&](CacheRun run) { out.runs.push_back(run); };
        for (int x = 0; x < width; ++x) {
          const int64_t r = int64_t(y) * width + x;
          const Ray ray = view.ray(x, y);
          const int n = sampleCount(ray, step);
          tNear[size_t(r)] = ray.tNear;
          const size_t runs0 = out.runs.size(), kept0 = out.value.size();
          RunWriter runs;
          // The normal code (and |g|) of a stored sample from its gradient (normalCode: the
          // shading normal in the view frame turned toward the viewer; +z for a zero gradient).
          auto storeGradient = [&](glm::vec3 g) {
            if (channels.gradientMagnitude) out.grad.push_back(quantize(glm::length(g) * invGrad / 255.0f));
          };
          if (simdValues) {
            // Every sample's value at once, classified; then the stored samples' gradients at
            // once (border cells through the kernel).
            rayValues.resize(size_t(n) + kRayValuesPad);
            RaySamples rs = simdRay;
            rs.originMm = ray.originMm;
            rs.dirMm = ray.dirMm;
            rs.tNear = ray.tNear;
            rs.multiply = kernel.inv2[0] != 0.0f && kernel.inv2[1] != 0.0f && kernel.inv2[2] != 0.0f;
            rs.inv2 = glm::vec3(kernel.inv2[0], kernel.inv2[1], kernel.inv2[2]);
            rs.den2 = 2.0f * kernel.spacing;
            rayValuesSimd(rs, n, rayValues.data());
            stored.clear();
            for (int k = 0; k < n; ++k) {
              const float v = rayValues[size_t(k)];
              if (transparent.contains(v)) {
                runs.skipped();
                continue;
              }
              runs.stored(emit);
              stored.push_back(k);
              out.value.push_back(quantize((v - cache.valueMin_) * invValue / 255.0f));
            }
            const int m = int(stored.size());
            stored.resize(size_t(m) + kRayValuesPad, 0);
            for (std::vector<float>* g : {&gx, &gy, &gz}) g->resize(size_t(m) + kRayValuesPad);
            inside.resize(size_t(m) + kRayValuesPad);
            rayGradientsSimd(rs, stored.data(), m, gx.data(), gy.data(), gz.data(), inside.data());
            for (int i = 0; i < m; ++i) {
              if (!inside[size_t(i)]) {  // a border cell: one-sided differences, through the kernel
                const glm::vec3 g = kernel.gradient(kernel.cell(samplePoint(ray, stored[size_t(i)])));
                gx[size_t(i)] = g.x, gy[size_t(i)] = g.y, gz[size_t(i)] = g.z;
              }
              storeGradient(glm::vec3(gx[size_t(i)], gy[size_t(i)], gz[size_t(i)]));
            }
            // Then their normal codes at once, straight into the row's channel.
            const size_t at = out.normal.size();
            out.normal.resize(at + size_t(m) + kRayValuesPad);
            normalCodesSimd(frame, gx.data(), gy.data(), gz.data(), m, out.normal.data() + at);
            out.normal.resize(at + size_t(m));
          } else {
            for (int k = 0; k < n; ++k) {
              const auto cell = kernel.cell(samplePoint(ray, k));
              if (blocks && skipBlock[size_t(blocks->index(cell.c.idx))]) {
                runs.skipped();
                continue;
              }
              const float v = kernel.value(cell);
              if (transparent.contains(v)) {
                runs.skipped();
                continue;
              }
              runs.stored(emit);
              out.value.push_back(quantize((v - cache.valueMin_) * invValue / 255.0f));
              const glm::vec3 g = kernel.gradient(cell);
              out.normal.push_back(normalCode(frame, g));
              storeGradient(g);
            }
          }
          runs.finish(emit);
          keptPerRay[size_t(r)] = out.value.size() - kept0;
          runsPerRay[size_t(r)] = uint32_t(out.runs.size() - runs0);
          out.total += n;
        }
        if (options.rowDone) {
          const size_t r0 = size_t(y) * size_t(width);
          options.rowDone(CacheRow{y, out.value.data(), out.normal.data(),
                                   channels.gradientMagnitude ? out.grad.data() : nullptr, out.runs.data(),
                                   keptPerRay.data() + r0, runsPerRay.data() + r0});
        }
        // A cache over the budget stops early instead of filling memory first.
        if (keptSoFar.fetch_add(out.value.size()) + out.value.size() > keptLimit) tooMany = true;
        reportProgress(options.progress, 0.95 * double(rowsDone.fetch_add(1) + 1) / height);
      }
    });
  });
  if (cancelled(options.progress)) return Error{"", "", "cancelled"};
  if (tooMany) return *overBudget(keptSoFar.load(), 0, 0, 0);

  // Bitmap of non-empty rays, rank counts and dense records (with a sentinel at the end).
  const size_t words = size_t((rayCount + 63) / 64);
  cache.rayBits_.assign(words, 0);
  cache.wordRank_.assign(words, 0);
  cache.blockRank_.assign((words >> kRankBlockShift) + 1, 0);
  int64_t nonEmpty = 0;
  for (int64_t r = 0; r < rayCount; ++r) nonEmpty += keptPerRay[size_t(r)] > 0;
  cache.records_.reserve(size_t(nonEmpty) + 1);
  uint64_t sampleOffset = 0, runOffset = 0;
  for (int64_t r = 0; r < rayCount; ++r) {
    if ((r & 63) == 0) {
      const size_t w = size_t(r) >> 6;
      const uint32_t before = uint32_t(cache.records_.size());
      if ((w & ((size_t(1) << kRankBlockShift) - 1)) == 0) cache.blockRank_[w >> kRankBlockShift] = before;
      cache.wordRank_[w] = uint16_t(before - cache.blockRank_[w >> kRankBlockShift]);
    }
    if (keptPerRay[size_t(r)] == 0) continue;
    cache.rayBits_[size_t(r) >> 6] |= uint64_t(1) << (r & 63);
    cache.records_.push_back({uint32_t(sampleOffset), uint32_t(runOffset), tNear[size_t(r)]});
    sampleOffset += keptPerRay[size_t(r)];
    runOffset += runsPerRay[size_t(r)];
  }
  cache.records_.push_back({uint32_t(sampleOffset), uint32_t(runOffset), 0.0f});
  for (const RowOut& row : rows) cache.samplesTotal_ += row.total;
  if (runOffset > 0xffffffffull) return Error{"", "sampling.stepVoxels", "too many runs for one cache"};
  if (sampleOffset > 0xffffffffull)
    return Error{"", "sampling.stepVoxels", "more than 2^32 stored samples for one cache; use a larger step"};

  const uint64_t kept = sampleOffset;
  if (auto e = overBudget(kept, runOffset, cache.records_.size(), words)) return *e;
  try {
    cache.runs_.resize(runOffset);
    cache.value_.resize(kept + kChannelPad);
    cache.normal_.resize(kept + kChannelPad / 2);
    if (channels.gradientMagnitude) cache.grad_.resize(kept + kChannelPad);
    cache.dist_.assign(channels.seedlings, std::vector<uint8_t>(kept, 255));
    cache.reach_.assign(size_t(channels.seedlings), channels.maxDistanceMm);
  } catch (const std::bad_alloc&) {
    const uint64_t need = kept * bytesPerSample + runOffset * sizeof(CacheRun);
    return Error{"", "memoryBudgetBytes", "out of memory allocating " + mib(need) + " of cache"};
  }
  // Rows in place: each row's samples and runs follow the previous row's.
  std::vector<uint64_t> rowSample(size_t(height) + 1, 0), rowRun(size_t(height) + 1, 0);
  for (int y = 0; y < height; ++y) {
    rowSample[size_t(y) + 1] = rowSample[size_t(y)] + rows[size_t(y)].value.size();
    rowRun[size_t(y) + 1] = rowRun[size_t(y)] + rows[size_t(y)].runs.size();
  }
  SEED_CHECK_EQ(rowSample.back(), kept);
  SEED_CHECK_EQ(rowRun.back(), runOffset);
  parallelFor(height, options.threads, 16, [&](int64_t y0, int64_t y1) {
    for (int64_t y = y0; y < y1; ++y) {
      RowOut& row = rows[size_t(y)];
      std::copy(row.value.begin(), row.value.end(), cache.value_.begin() + std::ptrdiff_t(rowSample[size_t(y)]));
      std::copy(row.normal.begin(), row.normal.end(), cache.normal_.begin() + std::ptrdiff_t(rowSample[size_t(y)]));
      if (channels.gradientMagnitude)
        std::copy(row.grad.begin(), row.grad.end(), cache.grad_.begin() + std::ptrdiff_t(rowSample[size_t(y)]));
      std::copy(row.runs.begin(), row.runs.end(), cache.runs_.begin() + std::ptrdiff_t(rowRun[size_t(y)]));
      row = RowOut{};
    }
  });
  reportProgress(options.progress, 1.0);
  return cache;
}

std::vector<int> coarseToFineRows(int height) {
  std::vector<int> order;
  order.reserve(size_t(std::max(0, height)));
  for (int y = 0; y < height; y += kCoarsestRowStride) order.push_back(y);
  for (int y = 0; y < height; ++y)
    if (y % kCoarsestRowStride) order.push_back(y);
  return order;
}

bool SampleCache::compatibleWith(const Sampling& sampling, const Shading& shading, const TransferFunction& tf) const {
  if (sampling.stepVoxels != sampling_.stepVoxels || !(sampling.transparent == sampling_.transparent)) return false;
  return !tf.usesGradient() || channels_.gradientMagnitude;
}

std::shared_ptr<const ShadingLut> SampleCache::shadingLut(const Shading& shading, int threads) const {
  {
    std::lock_guard<std::mutex> lock(*lutMutex_);
    if (lut_ && lut_->bakedFor(shading)) return lut_;
  }
  auto lut = std::make_shared<const ShadingLut>(bakeShadingLut(shading, threads));
  std::lock_guard<std::mutex> lock(*lutMutex_);
  lut_ = lut;
  return lut;
}

CacheStats SampleCache::stats() const {
  CacheStats st;
  st.rays = view_.rayCount();
  st.samplesTotal = samplesTotal_;
  st.samplesKept = samplesKept();
  st.runs = int64_t(runs_.size());
  const int bytesPerSample = 3 + (channels_.gradientMagnitude ? 1 : 0) + channels_.seedlings;
  st.encodedBytes = uint64_t(st.samplesKept) * bytesPerSample + runs_.size() * sizeof(CacheRun) +
                    records_.size() * sizeof(RayRecord) + rayBits_.size() * sizeof(uint64_t) +
                    wordRank_.size() * sizeof(uint16_t) + blockRank_.size() * sizeof(uint32_t);
  const uint64_t kept = uint64_t(st.samplesKept);
  st.parts = {{"value", kept}, {"normal", 2 * kept}};
  if (channels_.gradientMagnitude) st.parts.push_back({"gradient", kept});
  for (int i = 0; i < channels_.seedlings; ++i) st.parts.push_back({"distance, seedling " + std::to_string(i), kept});
  st.parts.push_back({"runs and rays", runs_.size() * sizeof(CacheRun) + records_.size() * sizeof(RayRecord) +
                                           rayBits_.size() * sizeof(uint64_t) + wordRank_.size() * sizeof(uint16_t) +
                                           blockRank_.size() * sizeof(uint32_t)});
  st.raw3Bytes = uint64_t(samplesTotal_) * 3;
  st.ratio = st.encodedBytes ? double(st.raw3Bytes) / st.encodedBytes : 0;
  int64_t lo = INT64_MAX, hi = 0, hitKept = 0;
  for (size_t i = 0; i + 1 < records_.size(); ++i) {  // rays with stored samples
    const int64_t k = int64_t(records_[i + 1].firstSample - records_[i].firstSample);
    ++st.raysHit;
    lo = std::min(lo, k);
    hi = std::max(hi, k);
    hitKept += k;
  }
  st.minKeptPerRay = st.raysHit ? int(lo) : 0;
  st.maxKeptPerRay = int(hi);
  st.meanKeptPerRay = st.raysHit ? double(hitKept) / st.raysHit : 0;
  st.channels = {"value:u8", "normal:oct" + std::to_string(2 * kNormalBits)};
  if (channels_.gradientMagnitude) st.channels.push_back("gradient:u8");
  for (int i = 0; i < channels_.seedlings; ++i) st.channels.push_back("distance" + std::to_string(i) + ":u8");
  return st;
}

}  // namespace seed
