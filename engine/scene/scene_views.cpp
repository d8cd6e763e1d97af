// SPDX-License-Identifier: MIT
// What a scene shows besides its image: the probe of a pixel, the shown voxels (markers,
// overlays) and its memory by stage.
#include <algorithm>
#include <cmath>

#include "engine/render/compositor.h"
#include "engine/render/reference_renderer.h"
#include "engine/scene/scene.h"

namespace seed {

std::vector<NamedBytes> Scene::memory() const {
  std::vector<NamedBytes> rows;
  rows.push_back({"volume", loaded_.volume ? uint64_t(loaded_.volume->bytes().size()) : 0});
  rows.push_back({"sampler", sampler_ ? uint64_t(sampler_->bytes()) : 0});
  if (vesselness_) rows.push_back({"vesselness", uint64_t(vesselness_->bytes())});
  if (cache_)
    for (const NamedBytes& part : cache_->stats().parts) rows.push_back({"cache " + part.name, part.bytes});
  for (size_t i = 0; i < tracks_.size(); ++i) {
    if (!tracks_[i].growth) continue;
    const std::string n = ", seedling " + std::to_string(i);
    rows.push_back({"growth" + n, uint64_t(tracks_[i].growth->bytes()) + tracks_[i].imported.capacity() * 4});
    rows.push_back({"checkpoints" + n, uint64_t(tracks_[i].player.checkpointBytes())});
  }
  uint64_t images = 0;
  for (const Image* im : {&image_, &composite_, &mip_}) images += im->pixels.size() * sizeof(glm::vec4);
  rows.push_back({"images", images});
  return rows;
}

std::vector<glm::ivec3> Scene::shownVoxels(int64_t maxCount) const {
  int64_t total = 0;
  for (const Track& t : tracks_) total += t.growth ? t.player.step() : 0;
  std::vector<glm::ivec3> out;
  const double stride = std::max(1.0, double(total) / double(std::max<int64_t>(1, maxCount)));
  double next = 0;
  int64_t k = 0;
  for (const Track& t : tracks_) {
    if (!t.growth) continue;
    for (int64_t s = 0; s < t.player.step(); ++s)
      if (double(k++) >= next) {
        out.push_back(t.growth->voxelOf(t.growth->voxelAt(s).index));
        next += stride;
      }
  }
  return out;
}

std::vector<uint32_t> Scene::shownVoxelIndices(int i) const {
  std::vector<uint32_t> out;
  const Growth* g = growth(i);
  if (!g) return out;
  const int64_t shown = std::min(tracks_[size_t(i)].player.step(), g->size());
  out.reserve(size_t(shown));
  for (int64_t s = 0; s < shown; ++s) out.push_back(g->timeline()[size_t(s)].index);
  return out;
}

Scene::Probe Scene::probe(int x, int y) const {
  const ViewGeometry view(session_.camera, loaded_.volume->geometry());
  return probeRay(*sampler_, view, session_.sampling, session_.activeTf(), x, y);
}

Scene::Probe probeRay(const Sampler& sampler, const ViewGeometry& view, const Sampling& sampling,
                      const TransferFunction& tf, int x, int y) {
  Scene::Probe p;
  if (x < 0 || y < 0 || x >= view.width() || y >= view.height()) return p;
  const Ray ray = view.ray(x, y);
  if (!ray.hits()) return p;
  const glm::vec3 spacing = sampler.spacingMm();
  const float step = stepMm(sampling, spacing);
  const int n = sampleCount(ray, step);
  float acc = 0, best = -INFINITY, bestT = ray.tNear;
  bool surface = false;
  for (int k = 0; k < n && acc < 0.999f; ++k) {
    const float t = ray.tNear + (float(k) + 0.5f) * step;
    const glm::vec3 voxel = (ray.originMm + t * ray.dirMm) / spacing;
    const float v = sampler.value(voxel);
    if (!surface && v > best) best = v, bestT = t;
    if (sampling.transparent.contains(v)) continue;
    acc += (1.0f - acc) * correctOpacity(evalOpacity(tf, v), sampling.stepVoxels);
    if (!surface && acc > 0.5f) {
      best = v, bestT = t;
      surface = true;  // on to the ray's end for the accumulated opacity
    }
  }
  p.opacity = acc;
  p.hit = true;
  p.value = best;
  p.depthMm = bestT - ray.tNear;
  p.voxel = (ray.originMm + bestT * ray.dirMm) / spacing;
  return p;
}

}  // namespace seed
