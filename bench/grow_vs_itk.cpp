// SPDX-License-Identifier: MIT
// Plain growth per voxel beside ITK's ConnectedThresholdImageFilter (26-connected, the same
// value range and seed) in one binary on one volume: medians of N runs, and a check that both
// grow the same voxel set. Usage:
//   grow_vs_itk [VOLUME_OR_ALIAS=ch2] [I J K=65 116 107] [LO HI=105 135] [RUNS=7]
// The default seed (65, 116, 107), 0-based voxel indices, is RAS (-25, -9, 36) mm in ch2: the
// left centrum semiovale; [105, 135] is ch2's white matter.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <itkConnectedThresholdImageFilter.h>
#include <itkImage.h>
#include <itkImageRegionConstIterator.h>

#include "engine/base/timing.h"
#include "engine/grow/growth.h"
#include "engine/io/volume_io.h"
#include "engine/render/sampler.h"

int main(int argc, char** argv) {
  using namespace seed;
  const std::string input = argc > 1 ? argv[1] : "ch2";
  const glm::ivec3 seedVoxel =
      argc > 4 ? glm::ivec3(std::atoi(argv[2]), std::atoi(argv[3]), std::atoi(argv[4])) : glm::ivec3(65, 116, 107);
  const float lo = argc > 6 ? float(std::atof(argv[5])) : 105.0f, hi = argc > 6 ? float(std::atof(argv[6])) : 135.0f;
  const int runs = argc > 7 ? std::max(1, std::atoi(argv[7])) : 7;
  const std::filesystem::path file = resolveAlias(input).empty() ? std::filesystem::path(input) : resolveAlias(input);
  Result<Volume> r = readVolume(file);
  if (!r) {
    std::fprintf(stderr, "%s\n", r.error().message().c_str());
    return 2;
  }
  auto vol = std::make_shared<const Volume>(std::move(r).value());
  const glm::ivec3 d = vol->dims();
  Sampler sampler(vol, 1);

  // The same values as float for ITK (the sampler's voxelValue is what growth reads).
  using Image = itk::Image<float, 3>;
  using Mask = itk::Image<unsigned char, 3>;
  Image::Pointer image = Image::New();
  Image::RegionType region;
  region.SetSize({size_t(d.x), size_t(d.y), size_t(d.z)});
  image->SetRegions(region);
  image->Allocate();
  float* px = image->GetBufferPointer();
  for (int k = 0; k < d.z; ++k)
    for (int j = 0; j < d.y; ++j)
      for (int i = 0; i < d.x; ++i) *px++ = sampler.voxelValue(i, j, k);

  GrowthSettings gs;
  gs.seedVoxel = seedVoxel;
  gs.material = {MaterialSource::ValueRange, lo, hi, 0, {}};
  gs.eligibility = 0.5f;
  std::vector<double> oursMs, oursAdvanceMs, itkMs;
  int64_t oursVoxels = 0, itkVoxels = 0, differing = 0;
  for (int run = 0; run < runs; ++run) {
    auto t0 = Clock::now();
    Result<Growth> g = Growth::create(sampler, nullptr, gs);
    if (!g) {
      std::fprintf(stderr, "%s\n", g.error().message().c_str());
      return 2;
    }
    const auto t1 = Clock::now();
    g->advance(int64_t(1) << 40);
    oursAdvanceMs.push_back(msSince(t1));
    oursMs.push_back(msSince(t0));
    oursVoxels = g->size();

    t0 = Clock::now();
    auto filter = itk::ConnectedThresholdImageFilter<Image, Mask>::New();
    filter->SetInput(image);
    filter->SetLower(lo);
    filter->SetUpper(hi);
    filter->SetReplaceValue(1);
    filter->SetConnectivity(itk::ConnectedThresholdImageFilter<Image, Mask>::FullConnectivity);
    filter->AddSeed({seedVoxel.x, seedVoxel.y, seedVoxel.z});
    filter->Update();
    itkMs.push_back(msSince(t0));
    if (run == 0) {
      // Same set: every ITK voxel grown by us, and the same count.
      const unsigned char* m = filter->GetOutput()->GetBufferPointer();
      std::vector<uint8_t> ours(size_t(vol->geometry().voxelCount()), 0);
      for (const GrownVoxel& v : g->timeline()) ours[v.index] = 1;
      itkVoxels = 0;
      for (size_t i = 0; i < ours.size(); ++i) {
        itkVoxels += m[i] != 0;
        differing += (m[i] != 0) != (ours[i] != 0);
      }
    }
  }
  const double ours = median(oursMs), oursAdvance = median(oursAdvanceMs), itk = median(itkMs);
  std::printf(
      "{\"volume\": \"%s\", \"dims\": [%d, %d, %d], \"seed_voxel\": [%d, %d, %d], \"range\": [%g, %g], \"runs\": %d,\n"
      " \"voxels\": %lld, \"itk_voxels\": %lld, \"differing_voxels\": %lld,\n"
      " \"growth_ms\": %.2f, \"growth_advance_ms\": %.2f, \"itk_ms\": %.2f,\n"
      " \"growth_ns_per_voxel\": %.1f, \"growth_advance_ns_per_voxel\": %.1f, \"itk_ns_per_voxel\": %.1f,\n"
      " \"itk_over_growth\": %.3f}\n",
      file.string().c_str(), d.x, d.y, d.z, seedVoxel.x, seedVoxel.y, seedVoxel.z, lo, hi, runs,
      static_cast<long long>(oursVoxels), static_cast<long long>(itkVoxels), static_cast<long long>(differing), ours,
      oursAdvance, itk, 1e6 * ours / double(oursVoxels), 1e6 * oursAdvance / double(oursVoxels),
      1e6 * itk / double(std::max<int64_t>(1, itkVoxels)), itk / ours);
  return differing == 0 ? 0 : 1;
}
