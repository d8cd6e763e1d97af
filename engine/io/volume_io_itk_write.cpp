// SPDX-License-Identifier: MIT
// Volume output through ITK (NIfTI, NRRD, MetaImage, DICOM series). The library writes a
// temporary sibling (engine/base/atomic_file.h) that is read back in full and compared before it
// is renamed over the target, so a full disk (which ITK's writers do not always report) never
// replaces an earlier file with a short one.
#include <itkGDCMImageIO.h>
#include <itkImage.h>
#include <itkImageFileWriter.h>
#include <itkMetaDataObject.h>
#include <itkMultiThreaderBase.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>
#include <string>

#include "engine/base/atomic_file.h"
#include "engine/io/isolated_read.h"
#include "engine/io/volume_io.h"

namespace seed::detail {
namespace {

namespace fs = std::filesystem;

// Our RAS to ITK's LPS: x and y change sign.
double lpsSign(unsigned axis) { return axis < 2 ? -1.0 : 1.0; }

template <typename T>
typename itk::Image<T, 3>::Pointer toItkImage(const Volume& v) {
  using ImageT = itk::Image<T, 3>;
  auto image = ImageT::New();
  typename ImageT::SizeType size;
  typename ImageT::SpacingType spacing;
  typename ImageT::PointType origin;
  typename ImageT::DirectionType direction;
  const VolumeGeometry& g = v.geometry();
  for (unsigned d = 0; d < 3; ++d) {
    size[d] = g.dims[d];
    spacing[d] = g.spacingMm[d];
    origin[d] = lpsSign(d) * g.originMm[d];
    for (unsigned r = 0; r < 3; ++r) direction[r][d] = lpsSign(r) * g.direction[d][r];
  }
  image->SetRegions(typename ImageT::RegionType(size));
  image->SetSpacing(spacing);
  image->SetOrigin(origin);
  image->SetDirection(direction);
  image->Allocate();
  std::memcpy(image->GetBufferPointer(), v.bytes().data(), v.bytes().size());
  return image;
}

template <typename T>
void writeFileAs(const Volume& v, const std::string& path) {
  using ImageT = itk::Image<T, 3>;
  auto writer = itk::ImageFileWriter<ImageT>::New();
  writer->SetFileName(path);
  writer->SetInput(toItkImage<T>(v));
  writer->SetUseCompression(detail::lowerExtension(path) == ".nii.gz");
  writer->Update();
}

// One DICOM file per k slice, sharing study and series UIDs. Each slice is written as a 3-D
// image one voxel thick, so GDCM takes position, orientation and spacing from its geometry.
template <typename T>
void writeDicomAs(const Volume& v, const fs::path& dir, const DicomSeriesTags& tags) {
  using SliceT = itk::Image<T, 3>;
  const VolumeGeometry& g = v.geometry();
  const std::string uidRoot = "1.2.826.0.1.3680043.10.1." + std::to_string(::getpid()) + "." +
                              std::to_string(std::chrono::system_clock::now().time_since_epoch().count() % 1000000000);
  const std::string studyUid = uidRoot + ".1", seriesUid = uidRoot + ".2";
  const size_t sliceVoxels = size_t(g.dims.x) * g.dims.y;
  for (int k = 0; k < g.dims.z; ++k) {
    auto slice = SliceT::New();
    typename SliceT::SizeType size;
    size[0] = g.dims.x;
    size[1] = g.dims.y;
    size[2] = 1;
    slice->SetRegions(typename SliceT::RegionType(size));
    typename SliceT::SpacingType spacing;
    typename SliceT::PointType origin;
    typename SliceT::DirectionType direction;
    const glm::dvec3 position = g.originMm + g.direction[2] * (double(k) * g.spacingMm.z);
    for (unsigned d = 0; d < 3; ++d) {
      spacing[d] = g.spacingMm[d];
      origin[d] = lpsSign(d) * position[d];
      for (unsigned r = 0; r < 3; ++r) direction[r][d] = lpsSign(r) * g.direction[d][r];
    }
    slice->SetSpacing(spacing);
    slice->SetOrigin(origin);
    slice->SetDirection(direction);
    slice->Allocate();
    std::memcpy(slice->GetBufferPointer(), v.bytes().data() + k * sliceVoxels * sizeof(T), sliceVoxels * sizeof(T));
    itk::MetaDataDictionary& dict = slice->GetMetaDataDictionary();
    // MR Image Storage: unlike Secondary Capture it carries position, orientation and spacing.
    const bool ct = tags.modality == "CT";
    itk::EncapsulateMetaData<std::string>(dict, "0008|0060", ct ? "CT" : "MR");
    itk::EncapsulateMetaData<std::string>(dict, "0008|0016",
                                          ct ? "1.2.840.10008.5.1.4.1.1.2" : "1.2.840.10008.5.1.4.1.1.4");
    if (!tags.description.empty()) itk::EncapsulateMetaData<std::string>(dict, "0008|103e", tags.description);
    itk::EncapsulateMetaData<std::string>(dict, "0020|000d", studyUid);
    itk::EncapsulateMetaData<std::string>(dict, "0020|000e", seriesUid);
    itk::EncapsulateMetaData<std::string>(dict, "0008|0018", seriesUid + "." + std::to_string(k + 1));
    itk::EncapsulateMetaData<std::string>(dict, "0020|0013", std::to_string(k + 1));
    auto io = itk::GDCMImageIO::New();
    io->KeepOriginalUIDOn();
    auto writer = itk::ImageFileWriter<SliceT>::New();
    writer->SetImageIO(io);
    char fileName[32];
    std::snprintf(fileName, sizeof fileName, "slice_%05d.dcm", k);
    writer->SetFileName((dir / fileName).string());
    writer->SetInput(slice);
    writer->Update();
  }
}

// Empty when `file` reads back (in this process: it is our own output) as exactly `v`.
std::string readsBackAs(const fs::path& file, const Volume& v) {
  ReadOptions options;
  options.isolateItk = false;
  Result<Volume> back = readVolume(file, options);
  if (!back) return back.error().reason;
  if (back->dims() != v.dims() || back->type() != v.type()) return "its header differs from the volume written";
  if (back->bytes() != v.bytes()) return "its voxels differ from the volume written";
  return {};
}

// The ITK exception text, or the real cause when the folder shows one (full, read-only).
std::string causeOf(const fs::path& folder, const std::string& itkText) {
  return writeFailureCause(folder, "cannot write: " + itkText);
}

Status writeDicomSeries(const Volume& v, const fs::path& dir, const DicomSeriesTags& tags) {
  const std::string name = dir.string();
  if (v.type() == ScalarType::F32)
    return Error{name, "type", "DICOM output supports uint8, int16 and uint16 voxels, not float32"};
  std::error_code ec;
  if (fs::exists(dir, ec)) return Error{name, "", "DICOM output directory already exists"};
  Result<fs::path> temp = reserveTemporaryDirectory(dir);
  if (!temp) return temp.error();
  // GDCM asserts (the process aborts) when a write fails, e.g. on a full disk, so a child process
  // writes the series (engine/io/isolated_read.h) and sends back an Error or a 1-voxel token.
  Result<Volume> written = readInChildProcess(
      name,
      [&](VoxelAllocator&) -> Result<Volume> {
        itk::MultiThreaderBase::SetGlobalDefaultThreader(itk::MultiThreaderBase::ThreaderEnum::Platform);
        itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
        try {
          switch (v.type()) {
            case ScalarType::U8:
              writeDicomAs<uint8_t>(v, *temp, tags);
              break;
            case ScalarType::I16:
              writeDicomAs<int16_t>(v, *temp, tags);
              break;
            case ScalarType::U16:
              writeDicomAs<uint16_t>(v, *temp, tags);
              break;
            case ScalarType::F32:
              break;
          }
        } catch (const itk::ExceptionObject& e) {
          return Error{name, "", e.GetDescription()};
        }
        VolumeGeometry token;
        token.dims = {1, 1, 1};
        return Volume(token, ScalarType::U8, std::vector<uint8_t>(1), "written");
      },
      0);
  if (!written) {
    const std::string reason = causeOf(*temp, written.error().reason);
    fs::remove_all(*temp, ec);
    return Error{name, "", reason};
  }
  if (std::string wrong = readsBackAs(*temp, v); !wrong.empty()) {
    const std::string reason = causeOf(*temp, "the written series does not read back: " + wrong);
    fs::remove_all(*temp, ec);
    return Error{name, "", reason};
  }
  return commitDirectory(*temp, dir);
}

}  // namespace

Status writeWithItk(const Volume& volume, const fs::path& file) {
  const std::string name = file.string();
  try {
    registerItkFactories();
    if (detail::lowerExtension(file) == ".dcmdir") return writeDicomSeries(volume, file, {});
    const std::string ext = detail::lowerExtension(file);
    if (ext != ".nii" && ext != ".nii.gz" && ext != ".nrrd" && ext != ".mha")
      return Error{name, "", "cannot write '" + ext + "' files; use .nii, .nii.gz, .nrrd, .mha, .den or .dcmdir"};
    Result<AtomicPath> out = AtomicPath::reserve(file, ext);
    if (!out) return out.error();
    const fs::path& temp = out->temporary();
    try {
      switch (volume.type()) {
        case ScalarType::U8:
          writeFileAs<uint8_t>(volume, temp.string());
          break;
        case ScalarType::I16:
          writeFileAs<int16_t>(volume, temp.string());
          break;
        case ScalarType::U16:
          writeFileAs<uint16_t>(volume, temp.string());
          break;
        case ScalarType::F32:
          writeFileAs<float>(volume, temp.string());
          break;
      }
    } catch (const itk::MemoryAllocationError&) {
      return Error{name, "", "out of memory while writing (ITK could not allocate its copy of the volume)"};
    } catch (const itk::ExceptionObject& e) {
      return Error{name, "", out->failureReason(std::string("cannot write: ") + e.GetDescription())};
    }
    return out->commit([&](const fs::path& written) { return readsBackAs(written, volume); });
  } catch (const itk::ExceptionObject& e) {
    return Error{name, "", std::string("cannot write: ") + e.GetDescription()};
  } catch (const std::bad_alloc&) {
    return Error{name, "", "out of memory while writing"};
  } catch (const std::exception& e) {
    return Error{name, "", e.what()};
  }
}

}  // namespace seed::detail

namespace seed {

Status writeDicomFolder(const Volume& volume, const std::filesystem::path& dir, const DicomSeriesTags& tags) {
  try {
    detail::registerItkFactories();
    return detail::writeDicomSeries(volume, dir, tags);
  } catch (const itk::ExceptionObject& e) {
    return Error{dir.string(), "", std::string("cannot write: ") + e.GetDescription()};
  } catch (const std::exception& e) {
    return Error{dir.string(), "", e.what()};
  }
}

}  // namespace seed
