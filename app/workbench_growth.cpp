// SPDX-License-Identifier: MIT
#include "app/workbench_growth.h"

#include <optional>

#include "engine/growth.h"
#include "ui/priority_panel.h"

namespace seed::gui {

GrowthEditor::GrowthEditor(const Sampler& sampler) : settings_(std::make_unique<GrowthSettings>()) {
  const float lo = sampler.minValue(), hi = sampler.maxValue();
  settings_->material.lo = lo + 0.35f * (hi - lo);
  settings_->material.hi = hi;
  settings_->material.softness = 0.05f * (hi - lo);
  settings_->eligibility = 0.5f;
}
GrowthEditor::~GrowthEditor() = default;

bool GrowthEditor::draw(float lo, float hi) { return ui::editGrowthSettings("priority", *settings_, lo, hi, false); }

void GrowthEditor::setSeedVoxel(glm::ivec3 v) { settings_->seedVoxel = v; }

GrowthSettingsPtr GrowthEditor::snapshot() const { return std::make_shared<const GrowthSettings>(*settings_); }

bool GrowthEditor::set(const std::string& f, float v) {
  GrowthSettings& s = *settings_;
  if (f == "classification") s.weights.classification = v;
  else if (f == "gradient") s.weights.gradient = v;
  else if (f == "position") s.weights.position = v;
  else if (f == "eligibility") s.eligibility = v;
  else if (f == "lo") s.material.lo = v;
  else if (f == "hi") s.material.hi = v;
  else if (f == "softness") s.material.softness = v;
  else if (f == "max-voxels") s.maxVoxels = int64_t(v);
  else return false;
  return true;
}

struct GrowthRunner::Impl {
  std::optional<Growth> growth;
};

GrowthRunner::GrowthRunner(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
GrowthRunner::~GrowthRunner() = default;

std::unique_ptr<GrowthRunner> GrowthRunner::create(const Sampler& sampler, const GrowthSettings& s, std::string& error) {
  Result<Growth> g = Growth::create(sampler, nullptr, s);
  if (!g) {
    error = g.error().field + ": " + g.error().reason;
    return nullptr;
  }
  auto impl = std::make_unique<Impl>();
  impl->growth.emplace(std::move(*g));
  return std::unique_ptr<GrowthRunner>(new GrowthRunner(std::move(impl)));
}

std::vector<glm::ivec3> GrowthRunner::advance(int64_t n) {
  std::vector<glm::ivec3> out;
  for (const GrownVoxel& v : impl_->growth->advance(n)) out.push_back(impl_->growth->voxelOf(v.index));
  return out;
}
void GrowthRunner::truncate(int64_t step) { impl_->growth->truncate(step); }
int64_t GrowthRunner::size() const { return impl_->growth->size(); }
glm::ivec3 GrowthRunner::voxel(int64_t step) const {
  return impl_->growth->voxelOf(impl_->growth->voxelAt(step).index);
}
bool GrowthRunner::sameSettings(const GrowthSettings& s) const { return impl_->growth->settings() == s; }
bool GrowthRunner::setSettings(const GrowthSettings& s, std::string& error) {
  Status st = impl_->growth->setSettings(s);
  if (!st) error = st.error().field + ": " + st.error().reason;
  return bool(st);
}
bool GrowthRunner::finished() const { return impl_->growth->finished(); }
const char* GrowthRunner::stopName() const { return growthStopName(impl_->growth->stop()); }

}  // namespace seed::gui
