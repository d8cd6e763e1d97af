// SPDX-License-Identifier: MIT
#pragma once
// DICOM folders with several series (internal to the ITK files engine/io/volume_io_itk*.cpp).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "engine/base/result.h"
#include "engine/io/volume_io.h"

namespace seed::detail {

struct ScannedSeries {
  DicomSeries info;
  std::vector<std::string> files;  // in GDCM's slice order
};
// Every series of `dir` (each file's element lengths checked first), most slices first. In this
// process: callers run it isolated.
Result<std::vector<ScannedSeries>> scanDicomSeries(const std::filesystem::path& dir);
// The files of series `uid` (a DicomSeries::uid; empty = the largest), else an Error listing them.
Result<std::vector<std::string>> dicomSeriesFiles(const std::filesystem::path& dir, const std::string& uid);
// The files of the series in `file`'s folder that holds `file` (a single .dcm given); just
// {file} when no series of the folder holds it. Its element lengths are checked first.
Result<std::vector<std::string>> dicomSeriesOfFile(const std::filesystem::path& file);
// The image files a DICOMDIR references (0004,1500), of series `uid` (empty = the one with the
// most), sorted along the slice normal by their ImagePositionPatient (GDCM's IPPSorter).
Result<std::vector<std::string>> dicomDirFiles(const std::filesystem::path& dicomdir, const std::string& uid);
// A series whose slices do not lie evenly along their normal (a slice missing in the middle,
// two at one position, mixed orientations) would load with the first gap's spacing for all,
// which silently distorts the anatomy: the Error names the two slices, their distance and the
// usual one. Slices without Image Position / Orientation (Patient) are left to ITK. `name`
// names the folder in the Error.
std::optional<Error> checkSliceSpacing(const std::string& name, const std::vector<std::string>& files);
// Sends GDCM's trace (warnings, errors) to gdcmLogFile(), appended; once per process.
void routeGdcmMessages();

}  // namespace seed::detail
