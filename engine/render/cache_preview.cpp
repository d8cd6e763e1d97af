// SPDX-License-Identifier: MIT
#include "engine/render/cache_preview.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "engine/render/compositor.h"
#include "engine/render/matte.h"

namespace seed {

using V4 = ShadingLut::V4;

// What start() bakes: the compositor's tables, laid out as its hot loop reads them.
struct CachePreview::Tables {
  CompositeLuts luts;
  V4 rgb[256];  // TF colour per value code, 1 in the fourth lane
  bool matte = false;
  float step = 0, stopBelow = 0;
  glm::vec3 spacing{1.0f}, toEye{0.0f, 0.0f, 1.0f};
  bool valueRange = true;  // false: a constant volume (MIP gray 1)
};

CachePreview::CachePreview() = default;
CachePreview::~CachePreview() = default;

void CachePreview::setMaps(const Shading& shading, const MapSettings& maps, RenderMode mode) {
  shading_ = shading;
  maps_ = maps;
  maps_.seedlings.clear();
  mode_ = mode;
}

void CachePreview::attachTo(CacheBuildOptions& options) {
  options.start = [this](const SampleCache& cache) { start(cache); };
  options.rowDone = [this](const CacheRow& row) { addRow(row); };
}

void CachePreview::start(const SampleCache& cache) {
  auto t = std::make_unique<Tables>();
  t->luts = bakeLuts(cache, maps_.transfer);
  for (int c = 0; c < 256; ++c) t->rgb[c] = V4{t->luts.r[c], t->luts.g[c], t->luts.b[c], 1.0f};
  t->matte = anySeedActive(maps_.seeds);
  t->step = cache.stepMm();
  t->stopBelow = 1.0f - cache.sampling().earlyTermination;
  t->spacing = cache.spacingMm();
  t->toEye = cache.view().towardEyeMm();
  t->valueRange = cache.valueScale() > 0;
  // The cache keeps the shading table it hands out: the final composite reuses this one.
  shade_ = mode_ == RenderMode::Mip ? nullptr : cache.shadingLut(shading_);
  view_ = std::make_unique<ViewGeometry>(cache.view());
  tables_ = std::move(t);
  const int w = view_->width(), h = view_->height();
  std::lock_guard lock(m_);
  image_ = Image(mode_ == RenderMode::SideBySide ? 2 * w : w, h);
  done_ = std::make_unique<std::atomic<uint8_t>[]>(size_t(h));
  rowsDone_.store(0, std::memory_order_release);
  coarsePass_.store((h + kCoarsestRowStride - 1) / kCoarsestRowStride, std::memory_order_release);
}

// Compositor::compositeRay for one ray of a row, operation for operation (seedlings left out).
glm::vec4 CachePreview::compositeRay(const CacheRow& row, int x, uint64_t s, uint32_t firstRun) const noexcept {
  const Tables& t = *tables_;
  const glm::vec3 bg = shading_.background;
  if (row.runCount[x] == 0) return glm::vec4(bg, 0.0f);
  const CacheRun* run = row.runs + firstRun;
  const CacheRun* runEnd = run + row.runCount[x];
  const ShadingLut::Entry* shade = shade_->entries.data();
  Ray ray;
  if (t.matte) ray = view_->ray(x, row.y);
  V4 acc = {0, 0, 0, 0};
  float T = 1.0f;
  int64_t k = 0;
  for (; run != runEnd; ++run) {
    k += run->skip;
    const uint64_t end = s + run->count;
    for (; s < end; ++s) {
      const uint8_t code = row.values[s];
      float alpha = t.luts.a[code];
      const float kk = float(k++);
      if (alpha <= 0.0f) continue;
      if (t.matte) {
        const glm::vec3 p = ray.originMm + ray.dirMm * (ray.tNear + (kk + 0.5f) * t.step);
        alpha *= evalMatte(maps_.seeds, t.spacing, p, t.toEye, -1.0f);
        if (alpha <= 0.0f) continue;
      }
      if (t.luts.useGradient) alpha *= t.luts.gradientFactor[row.gradients[s]];
      const ShadingLut::Entry& e = shade[row.normals[s]];
      const V4 c = t.rgb[code] * e.scale + e.add;
      acc += (T * alpha) * c;
      T *= 1.0f - alpha;
      if (T <= t.stopBelow) break;
    }
    if (T <= t.stopBelow) break;
  }
  return glm::vec4(acc[0] + T * bg.r, acc[1] + T * bg.g, acc[2] + T * bg.b, std::min(acc[3], 1.0f));
}

// Compositor::mipRay without seedling tints.
glm::vec4 CachePreview::mipRay(const CacheRow& row, uint64_t s, uint64_t end) const noexcept {
  if (s == end) return glm::vec4(shading_.background, 0.0f);
  uint8_t mx = 0;
  for (; s < end; ++s) mx = std::max(mx, row.values[s]);
  const float gray = tables_->valueRange ? mx / 255.0f : 1.0f;
  return glm::vec4(gray, gray, gray, 1.0f);
}

void CachePreview::addRow(const CacheRow& row) {
  const int w = view_->width();
  glm::vec4* out = image_.pixels.data() + size_t(row.y) * size_t(image_.width);
  uint64_t s = 0;
  uint32_t firstRun = 0;
  for (int x = 0; x < w; ++x) {
    if (mode_ != RenderMode::Mip) out[x] = compositeRay(row, x, s, firstRun);
    if (mode_ != RenderMode::Composite) out[mode_ == RenderMode::Mip ? x : w + x] = mipRay(row, s, s + row.kept[x]);
    s += row.kept[x];
    firstRun += row.runCount[x];
  }
  done_[size_t(row.y)].store(1, std::memory_order_release);
  rowsDone_.fetch_add(1, std::memory_order_release);
  if (rowDelayMs_ > 0) std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(rowDelayMs_));
}

Image CachePreview::snapshot(int* rowsIncluded) const {
  std::lock_guard lock(m_);
  if (rowsIncluded) *rowsIncluded = 0;
  const int w = image_.width, h = image_.height;
  std::vector<int> source(size_t(std::max(0, h)), -1);
  int finished = 0, last = -1;
  for (int y = 0; y < h; ++y) {  // the nearest finished row at or above
    if (done_[size_t(y)].load(std::memory_order_acquire)) {
      last = y;
      ++finished;
    }
    source[size_t(y)] = last;
  }
  if (finished == 0) return Image{};
  int next = -1;
  for (int y = h - 1; y >= 0; --y) {  // or below, when nearer
    const int above = source[size_t(y)];
    if (above == y) {
      next = y;
      continue;
    }
    if (next >= 0 && (above < 0 || next - y < y - above)) source[size_t(y)] = next;
  }
  Image out;
  out.width = w;
  out.height = h;
  out.pixels.reserve(size_t(w) * size_t(h));
  for (int y = 0; y < h; ++y) {
    const auto from = image_.pixels.begin() + std::ptrdiff_t(source[size_t(y)]) * w;
    out.pixels.insert(out.pixels.end(), from, from + w);
  }
  if (rowsIncluded) *rowsIncluded = finished;
  return out;
}

std::vector<bool> CachePreview::finishedRows() const {
  std::lock_guard lock(m_);
  std::vector<bool> rows(size_t(std::max(0, image_.height)));
  for (int y = 0; y < image_.height; ++y) rows[size_t(y)] = done_[size_t(y)].load(std::memory_order_acquire) != 0;
  return rows;
}

}  // namespace seed
