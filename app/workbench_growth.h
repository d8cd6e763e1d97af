// SPDX-License-Identifier: MIT
#pragma once
// Adapter: engine/growth.h (via priority.h) declares seed::Material, which clashes with
// engine/render_settings.h's seed::Material, so no translation unit may include both. Growth is
// used through this opaque facade; only workbench_growth.cpp sees growth.h.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace seed {
struct GrowthSettings;
class Sampler;
}  // namespace seed

namespace seed::gui {

using GrowthSettingsPtr = std::shared_ptr<const GrowthSettings>;

// The GUI's editable growth settings and the Priority panel that edits them.
class GrowthEditor {
 public:
  // Defaults for the volume: material range the upper third of the value range.
  explicit GrowthEditor(const Sampler& sampler);
  ~GrowthEditor();
  bool draw(float valueLo, float valueHi);  // the Priority panel; true if changed
  void setSeedVoxel(glm::ivec3 voxel);
  GrowthSettingsPtr snapshot() const;       // a copy for the worker
  // Script access: "classification", "gradient", "position", "eligibility", "lo", "hi", "softness".
  bool set(const std::string& field, float value);

 private:
  std::unique_ptr<GrowthSettings> settings_;
};

// One seedling's growth timeline (engine Growth), single-threaded.
class GrowthRunner {
 public:
  static std::unique_ptr<GrowthRunner> create(const Sampler& sampler, const GrowthSettings& settings,
                                              std::string& error);
  ~GrowthRunner();
  std::vector<glm::ivec3> advance(int64_t n);  // voxels grown, in order
  void truncate(int64_t step);
  int64_t size() const;
  glm::ivec3 voxel(int64_t step) const;
  bool sameSettings(const GrowthSettings& settings) const;
  bool setSettings(const GrowthSettings& settings, std::string& error);
  bool finished() const;
  const char* stopName() const;

 private:
  struct Impl;
  explicit GrowthRunner(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace seed::gui
