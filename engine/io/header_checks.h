// SPDX-License-Identifier: MIT
#pragma once
// Dimension fields of hostile headers, checked before ITK sees them: ITK and nifticlib take
// zero or negative sizes on trust (a NIfTI dim of 0 or -3 loaded as a smaller volume). Each
// check names the field as the format spells it. Internal to engine/io.
#include <cstdint>
#include <filesystem>
#include <optional>

#include "engine/base/result.h"

namespace seed::detail {

// NIfTI-1 dim[0..7]: dim[0] (the number of axes) from 1 to 7, each used dim[i] >= 1.
std::optional<Error> checkNiftiDims(const std::string& name, const int64_t dim[8]);
// NRRD "dimension:" and "sizes:" (text header of .nrrd or .nhdr): whole numbers >= 1.
std::optional<Error> checkNrrdSizes(const std::filesystem::path& file);
// MetaImage "NDims" (1 to 16) and "DimSize" (NDims whole numbers from 1 to 2^31 - 1).
std::optional<Error> checkMetaImageHeader(const std::filesystem::path& file);
// An uncompressed MetaImage's data block (LOCAL or a single ElementDataFile) holds `needBytes`:
// MetaIO reports a short block on stderr and still succeeds. nullopt when it does, or for the
// cases left to MetaIO (compressed data, slice lists, patterns).
std::optional<Error> checkMetaImageData(const std::filesystem::path& file, uint64_t needBytes);

}  // namespace seed::detail
