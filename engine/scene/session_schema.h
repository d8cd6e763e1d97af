// SPDX-License-Identifier: MIT
#pragma once
// The session schema, one reader beside one writer per type (internal to engine/scene). Readers
// take the object at JSON pointer `p` and fill `out`, keeping its defaults for absent keys.
#include <string>
#include <vector>

#include "engine/grow/growth.h"
#include "engine/scene/json_reader.h"
#include "engine/scene/session.h"

namespace seed::detail {

inline constexpr int kMaxImageSide = 16384;

json cameraJson(const CameraPose& c);
void readCamera(Reader& r, const json& j, const std::string& p, CameraPose& c);
json samplingJson(const Sampling& s);
void readSampling(Reader& r, const json& j, const std::string& p, Sampling& s);
json shadingJson(const Shading& s);
void readShading(Reader& r, const json& j, const std::string& p, Shading& s);
json tfJson(const TransferFunction& tf);
void readTransferFunction(Reader& r, const json& j, const std::string& p, TransferFunction& tf);
json seedsJson(const std::vector<Seed>& seeds);
void readSeeds(Reader& r, const json& j, const std::string& p, std::vector<Seed>& seeds);
json datasetJson(const DatasetSpec& d);
void readDataset(Reader& r, const json& j, const std::string& p, DatasetSpec& d);
json growthJson(const GrowthSettings& g);
void readGrowth(Reader& r, const json& j, const std::string& p, GrowthSettings& g);
json seedlingJson(const Seedling& s);
void readSeedling(Reader& r, const json& j, const std::string& p, Seedling& s);
void readSeedlings(Reader& r, const json& j, const std::string& p, std::vector<Seedling>& out);

}  // namespace seed::detail
