// SPDX-License-Identifier: MIT
#pragma once
// Reading and writing volumes. Every failure is an Error{file, field, reason}; no reader throws,
// crashes or returns a silently wrong volume. ITK is used only inside volume_io_itk{,_write}.cpp.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "engine/base/result.h"
#include "engine/io/volume.h"

namespace seed {

struct ReadOptions {
  uint64_t memoryBudgetBytes = 4ull << 30;  // refuse volumes whose voxels need more than this
  // ITK's readers (NIfTI, NRRD, MetaImage, DICOM) run in a child process (engine/io/isolated_read.h),
  // so that their aborts on crafted input give an Error. Off, they run in this process: for a
  // coverage-guided fuzzing session of the ITK glue (a child's coverage never reaches the
  // fuzzer), where ITK's own crashes then show up as crashes.
  bool isolateItk = true;
  unsigned itkTimeoutSeconds = 0;  // > 0: an isolated ITK read taking longer is an Error (fuzzing)
  // A DICOM folder's series to read, as listDicomSeries names it (its uid); empty = the largest.
  std::string dicomSeries{};
  // The frame of a 4-D file to read (0-based), or kFrameMip for the maximum over all frames (a
  // time MIP of an angiography series). Past the last frame is an Error on "frame".
  int frame = 0;
};

// One series of a DICOM folder. `uid` is its SeriesInstanceUID (0020,000E), or GDCM's finer
// series identifier when one UID holds series of several geometries; dims are columns, rows and
// slices (files).
struct DicomSeries {
  std::string uid, description, modality;  // description: (0008,103E); modality: (0008,0060)
  int slices = 0;
  glm::ivec3 dims{0};
  bool operator==(const DicomSeries&) const = default;
};
// The series of DICOM folder `dir`, most slices first (GDCM's order on ties): element [0] is what
// readVolume(dir) reads by default. Runs isolated like the ITK readers; Error if there are none.
Result<std::vector<DicomSeries>> listDicomSeries(const std::filesystem::path& dir, const ReadOptions& options = {});
// Where GDCM's warnings and errors go instead of the terminal: $SEEDLINGS_GDCM_LOG, else
// $XDG_STATE_HOME/seedlings/gdcm.log, else ~/.local/state/seedlings/gdcm.log (appended).
std::filesystem::path gdcmLogFile();

// Headerless raw voxels.
struct RawSpec {
  glm::ivec3 dims{0};
  ScalarType type = ScalarType::U8;
  glm::dvec3 spacingMm{1.0};
  bool bigEndian = false;
  uint64_t headerBytes = 0;  // bytes to skip before the voxels
  bool operator==(const RawSpec&) const = default;
};

// By extension: .nii .nii.gz (NIfTI-1 through ITK; NIfTI-2 our own), .hdr/.img pairs (NIfTI-1,
// NIfTI-2, ANALYZE 7.5; engine/io/nifti_family.h), .nrrd .nhdr .mha .mhd .mnc (MINC 1 and 2)
// (ITK), .den (VolPack), a DICOM folder, a .dcm file (the series holding it, from its folder) or
// a DICOMDIR (ITK/GDCM). Other scalar types are converted: i8 -> i16, u32/i32/f64 -> f32; scaled
// NIfTI -> f32. 4-D files give options.frame. Multi-component pixels and the formats of
// docs/user-guide.md's list (AFNI, PAR/REC, MGH, ...) are refused by name.
Result<Volume> readVolume(const std::filesystem::path& file, const ReadOptions& options = {});
Result<Volume> readRawVolume(const std::filesystem::path& file, const RawSpec& spec, const ReadOptions& options = {});
Result<Volume> readDenVolume(const std::filesystem::path& file, const ReadOptions& options = {});

// Writes by extension (.nii, .nii.gz, .nrrd, .mha) through ITK; to a temporary name, then renamed.
// "x.dcmdir" makes a new directory with one MR DICOM file per k slice (u8/i16/u16 only).
Status writeVolume(const Volume& volume, const std::filesystem::path& file);
Status writeDenVolume(const Volume& volume, const std::filesystem::path& file);  // u8 only
// The series-level tags of a DICOM folder written by writeDicomFolder: SeriesDescription
// (0008,103E) and Modality (0008,0060: "MR" or "CT", with that storage class).
struct DicomSeriesTags {
  std::string description;
  std::string modality = "MR";
};
// writeVolume's ".dcmdir" output into `dir` (any name), with `tags`; a new series UID each call.
Status writeDicomFolder(const Volume& volume, const std::filesystem::path& dir, const DicomSeriesTags& tags = {});

// Known data set aliases: "ch2" (mricron-data's templates/ch2.nii.gz) and "brainsmall"
// (libvolpack1-dev's examples/brainsmall.den). Empty path if `alias` is not one of them.
std::filesystem::path resolveAlias(const std::string& alias);

namespace detail {
// Shared by the readers: ".nii.gz" counts as one extension; lower case.
std::string lowerExtension(const std::filesystem::path& file);
// An Error on "dims" when `bytes` exceed the budget (one wording for every format).
std::optional<Error> checkBudget(const std::string& name, const glm::ivec3& dims, ScalarType type, uint64_t bytes,
                                 const ReadOptions& options);
Result<Volume> readWithItk(const std::filesystem::path& file, const ReadOptions& options);
// An Error naming the first DICOM element (or pixel fragment) of `file` that claims more bytes
// than the file holds after it; nullopt when none does or the file does not look like DICOM.
// Run before GDCM, which allocates a declared length before it reads (engine/io/dicom_lengths.cpp).
std::optional<Error> checkDicomElementLengths(const std::filesystem::path& file);
Status writeWithItk(const Volume& volume, const std::filesystem::path& file);
// A regular file named DICOMDIR (any case): the index of a DICOM medium.
bool isDicomDir(const std::filesystem::path& file);
void registerItkFactories();  // once, thread-safe; for the two ITK files only
}  // namespace detail

}  // namespace seed
