// SPDX-License-Identifier: MIT
#pragma once
// What a path is to the readers and writers, judged cheaply (by its name, or by at most a few
// 132-byte reads): for file dialogs, drops and recent lists, which must not read whole volumes.
// readVolume and writeVolume still decide for real; these only filter what is offered.
#include <filesystem>

namespace seed {

// A name readVolume reads by its extension (case-insensitive): .nii, .nii.gz, .hdr, .img,
// .img.gz, .nrrd, .nhdr, .mha, .mhd, .mnc, .dcm, .den, or a file named DICOMDIR. No file access.
bool isVolumeFileName(const std::filesystem::path& file);
// A session file name: .json (case-insensitive). No file access.
bool isSessionFileName(const std::filesystem::path& file);
// A name writeVolume writes a label map to: .nii, .nii.gz, .nrrd, .mha. No file access.
bool isMaskFileName(const std::filesystem::path& file);
// "DICM" at byte 128, the DICOM preamble. False for anything unreadable. Cost: one 132-byte read.
bool hasDicomPreamble(const std::filesystem::path& file);
// A folder readVolume may read as a DICOM series: among its first `maxEntries` entries a regular
// file named *.dcm or DICOMDIR, or one with "DICM" at byte 128 (the DICOM preamble). False for
// anything unreadable. Cost: one directory scan of at most maxEntries entries, reads of 132 bytes.
bool looksLikeDicomFolder(const std::filesystem::path& dir, int maxEntries = 32);

}  // namespace seed
