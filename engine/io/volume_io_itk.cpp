// SPDX-License-Identifier: MIT
// The only file that sees ITK headers. Every ITK exception and bad_alloc stops here.
#include <itkGDCMImageIO.h>
#include <itkGDCMImageIOFactory.h>
#include <itkGDCMSeriesFileNames.h>
#include <itkImage.h>
#include <itkImageIOBase.h>
#include <itkImageIOFactory.h>
#include <itkImageRegionConstIterator.h>
#include <itkImageSeriesReader.h>
#include <itkMINCImageIO.h>
#include <itkMINCImageIOFactory.h>
#include <itkMetaDataObject.h>
#include <itkMetaImageIO.h>
#include <itkMetaImageIOFactory.h>
#include <itkMultiThreaderBase.h>
#include <itkNiftiImageIO.h>
#include <itkNiftiImageIOFactory.h>
#include <itkNrrdImageIO.h>
#include <itkNrrdImageIOFactory.h>
#include <itk_zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "engine/io/header_checks.h"
#include "engine/io/isolated_read.h"
#include "engine/io/nifti_voxels.h"
#include "engine/io/volume_frames.h"
#include "engine/io/volume_io.h"
#include "engine/io/volume_io_itk.h"
#include "engine/io/volume_io_itk_dicom.h"
#include "engine/io/volume_io_itk_nifti.h"
#include "engine/io/voxel_buffer.h"

namespace seed::detail {
namespace {

namespace fs = std::filesystem;
using itk::IOComponentEnum;

}  // namespace

// ITK's automatic factory registration needs its CMake use-file; we register by hand, once.
void registerItkFactories() {
  static std::once_flag once;
  std::call_once(once, [] {
    // ITK's warnings (e.g. "no DICOM series in this folder") would reach the terminal ahead of
    // our own `file: field: reason`; every failure we care about comes back as an Error instead.
    itk::Object::GlobalWarningDisplayOff();
    routeGdcmMessages();  // GDCM's own trace: to a log file (engine/io/volume_io_itk_dicom.cpp)
    itk::NiftiImageIOFactory::RegisterOneFactory();
    itk::NrrdImageIOFactory::RegisterOneFactory();
    itk::MetaImageIOFactory::RegisterOneFactory();
    itk::GDCMImageIOFactory::RegisterOneFactory();
    itk::MINCImageIOFactory::RegisterOneFactory();
    // No ITK thread pool: the engine runs its own threads, and ITK's pool, created on the first
    // writer, calls std::terminate when it cannot start its threads (under ulimit -v).
    itk::MultiThreaderBase::SetGlobalDefaultThreader(itk::MultiThreaderBase::ThreaderEnum::Platform);
    itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
  });
}

namespace {

// The type a file's component type is stored as in a Volume, or false if it is not a real scalar.
bool targetType(IOComponentEnum c, ScalarType& out) {
  switch (c) {
    case IOComponentEnum::UCHAR:
      out = ScalarType::U8;
      return true;
    case IOComponentEnum::CHAR:
    case IOComponentEnum::SHORT:
      out = ScalarType::I16;
      return true;
    case IOComponentEnum::USHORT:
      out = ScalarType::U16;
      return true;
    case IOComponentEnum::UINT:
    case IOComponentEnum::INT:
    case IOComponentEnum::ULONG:
    case IOComponentEnum::LONG:
    case IOComponentEnum::LONGLONG:
    case IOComponentEnum::ULONGLONG:
    case IOComponentEnum::FLOAT:
    case IOComponentEnum::DOUBLE:
      out = ScalarType::F32;
      return true;
    default:
      return false;
  }
}

// The component types a Volume keeps as they are (the others are converted).
bool keptAsStored(IOComponentEnum c) {
  return c == IOComponentEnum::UCHAR || c == IOComponentEnum::SHORT || c == IOComponentEnum::USHORT ||
         c == IOComponentEnum::FLOAT;
}

template <typename Src, typename Dst>
void convertInto(const uint8_t* src, uint8_t* dst, size_t n) {
  for (size_t i = 0; i < n; ++i) {
    Src s;
    std::memcpy(&s, src + i * sizeof(Src), sizeof(Src));
    const Dst d = static_cast<Dst>(s);
    std::memcpy(dst + i * sizeof(Dst), &d, sizeof(Dst));
  }
}

// Converts native voxels of component type `c` to `target` (same bytes when no change is needed).
std::vector<uint8_t> convertVoxels(std::vector<uint8_t> native, IOComponentEnum c, ScalarType target, size_t n) {
  if (keptAsStored(c)) return native;
  std::vector<uint8_t> out;
  out.resize(n * scalarTypeBytes(target));
  switch (c) {
    case IOComponentEnum::CHAR:
      convertInto<int8_t, int16_t>(native.data(), out.data(), n);
      break;
    case IOComponentEnum::UINT:
      convertInto<uint32_t, float>(native.data(), out.data(), n);
      break;
    case IOComponentEnum::INT:
      convertInto<int32_t, float>(native.data(), out.data(), n);
      break;
    case IOComponentEnum::ULONG:
    case IOComponentEnum::ULONGLONG:
      convertInto<uint64_t, float>(native.data(), out.data(), n);
      break;
    case IOComponentEnum::LONG:
    case IOComponentEnum::LONGLONG:
      convertInto<int64_t, float>(native.data(), out.data(), n);
      break;
    case IOComponentEnum::DOUBLE:
      convertInto<double, float>(native.data(), out.data(), n);
      break;
    default:
      SEED_CHECK(false);
  }
  return out;
}

bool isNifti(const fs::path& file) {
  const std::string ext = detail::lowerExtension(file);
  return ext == ".nii" || ext == ".nii.gz" || ext == ".hdr" || ext == ".img";
}

uint64_t saturatingTimes(uint64_t a, uint64_t b) {
  uint64_t out;
  return __builtin_mul_overflow(a, b, &out) ? std::numeric_limits<uint64_t>::max() : out;
}

// Geometry and type of an opened ImageIO, validated; `voxelFiles` > 1 stacks 2-D slices (DICOM).
struct Header {
  VolumeGeometry geometry;
  int frames = 1;  // the fourth axis (time, echoes); 1 for a 3-D file
  IOComponentEnum component = IOComponentEnum::UNKNOWNCOMPONENTTYPE;
  ScalarType type = ScalarType::U8;
};

// `componentsAreFrames`: ITK's MINC reader gives a MINC time axis as vector components.
Result<Header> validateHeader(const fs::path& file, itk::ImageIOBase& io, size_t sliceFiles, const ReadOptions& options,
                              bool componentsAreFrames = false) {
  const std::string name = file.string();
  Header h;
  const unsigned nd = io.GetNumberOfDimensions();
  if (nd < 2) return Error{name, "dimensions", "need a 2-D or 3-D image, got " + std::to_string(nd) + "-D"};
  for (unsigned d = 4; d < nd; ++d) {
    if (io.GetDimensions(d) != 1)
      return Error{name, "dim[" + std::to_string(d + 1) + "]",
                   "only 3-D and 4-D scalar volumes are supported, but axis " + std::to_string(d) + " has " +
                       std::to_string(io.GetDimensions(d)) + " samples"};
  }
  if (nd >= 4) {
    if (io.GetDimensions(3) < 1 || io.GetDimensions(3) > uint64_t(std::numeric_limits<int>::max()))
      return Error{name, "dim[4]", "the number of frames must be from 1 to 2^31 - 1"};
    h.frames = int(io.GetDimensions(3));
  }
  if (componentsAreFrames)
    h.frames = int(std::min<size_t>(io.GetNumberOfComponents(), size_t(std::numeric_limits<int>::max())));
  if (auto e = checkFrameChoice(name, options.frame, h.frames)) return *e;
  if (!componentsAreFrames && (io.GetPixelType() != itk::IOPixelEnum::SCALAR || io.GetNumberOfComponents() != 1)) {
    return Error{name, "pixel type",
                 "only single-component scalar voxels are supported, got " +
                     itk::ImageIOBase::GetPixelTypeAsString(io.GetPixelType()) + " with " +
                     std::to_string(io.GetNumberOfComponents()) + " components of " +
                     itk::ImageIOBase::GetComponentTypeAsString(io.GetComponentType())};
  }
  h.component = io.GetComponentType();
  if (!targetType(h.component, h.type))
    return Error{name, "component type",
                 "unsupported voxel type " + itk::ImageIOBase::GetComponentTypeAsString(h.component)};
  const bool nifti = isNifti(file);
  const unsigned nSpatial = std::min(nd, 3u);
  for (unsigned d = 0; d < 3; ++d) {
    uint64_t size = 1;
    double spacing = 1.0, origin = 0.0;
    if (d < nSpatial) {
      size = io.GetDimensions(d);
      spacing = io.GetSpacing(d);
      origin = io.GetOrigin(d);
    } else if (sliceFiles > 1) {
      size = sliceFiles;  // the series reader computes the real slice spacing; this is provisional
    }
    const std::string dimField = nifti ? "dim[" + std::to_string(d + 1) + "]" : "size[" + std::to_string(d) + "]";
    const std::string spacingField =
        nifti ? "pixdim[" + std::to_string(d + 1) + "]" : "spacing[" + std::to_string(d) + "]";
    if (size < 1) return Error{name, dimField, "each dimension must be >= 1, got 0"};
    if (size > uint64_t(std::numeric_limits<int>::max()))
      return Error{name, dimField, "dimension too large: " + std::to_string(size)};
    if (!(spacing > 0.0) || !std::isfinite(spacing)) {
      std::ostringstream os;
      os << "voxel spacing must be > 0 and finite, got " << spacing;
      return Error{name, spacingField, os.str()};
    }
    if (!std::isfinite(origin)) return Error{name, "origin[" + std::to_string(d) + "]", "origin must be finite"};
    h.geometry.dims[d] = int(size);
    h.geometry.spacingMm[d] = spacing;
    h.geometry.originMm[d] = origin;
    if (d < nSpatial) {
      const std::vector<double> axis = io.GetDirection(d);
      glm::dvec3 column(0.0);
      for (unsigned r = 0; r < std::min<size_t>(3, axis.size()); ++r) column[r] = axis[r];
      h.geometry.direction[d] = column;
    }
  }
  // ITK's world is LPS; ours is RAS (engine/io/volume.h): negate x and y.
  h.geometry = rasFromLps(h.geometry);
  h.geometry.frame = WorldFrame::Scanner;
  // Peak memory: native buffer plus the converted one when the type changes (saturating).
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  // Every frame is read (then one kept, or their maximum).
  const uint64_t nativeBytes = saturatingTimes(h.geometry.byteCount(io.GetComponentSize()), uint64_t(h.frames));
  const uint64_t outBytes = saturatingTimes(h.geometry.byteCount(scalarTypeBytes(h.type)), uint64_t(h.frames));
  const bool converts = !keptAsStored(h.component);
  const uint64_t peak = !converts ? outBytes : nativeBytes > kMax - outBytes ? kMax : nativeBytes + outBytes;
  if (auto e = detail::checkBudget(name, h.geometry.dims, h.type, peak, options)) return *e;
  return h;
}

// `voxels` gives the Volume's buffer when it is read as stored (else the heap holds ITK's output).
Result<Volume> readSingleFile(const fs::path& file, const ReadOptions& options, bool ownNiftiVoxels,
                              VoxelAllocator& voxels) {
  const std::string name = file.string();
  // The reader the extension names, never ITK's factory: the factory asks every registered IO
  // whether it can read the file, GDCM's included, and GDCM parses any file as DICOM on the way
  // (an assert abort and gigabyte allocations on a crafted .nii.gz, found by fuzzing).
  const std::string ext = detail::lowerExtension(file);
  itk::ImageIOBase::Pointer io;
  std::string format;
  if (ext == ".nii" || ext == ".nii.gz")
    io = itk::NiftiImageIO::New(), format = "NIfTI";
  else if (ext == ".nrrd" || ext == ".nhdr")
    io = itk::NrrdImageIO::New(), format = "NRRD";
  else if (ext == ".mha" || ext == ".mhd")
    io = itk::MetaImageIO::New(), format = "MetaImage";
  else if (ext == ".mnc")
    io = itk::MINCImageIO::New(), format = "MINC";
  if (!io || !io->CanReadFile(name.c_str()))
    return Error{name, "",
                 "not a readable " + (format.empty() ? std::string("NIfTI, NRRD, MetaImage or MINC") : format) +
                     " file (ITK's reader refuses it)"};
  io->SetFileName(name);
  if (format == "MetaImage") {
    if (auto e = checkMetaImageHeader(file)) return *e;
  }
  if (format == "NRRD")
    if (auto e = checkNrrdSizes(file)) return *e;
  // NIfTI fields ITK takes on trust: non-finite orientation values reach vnl's SVD, which aborts
  // the process on them (found by fuzzing); pixdim <= 0 silently becomes 1.
  std::optional<NiftiHeader> nifti;
  if (isNifti(file)) nifti = readNiftiHeader(name);
  if (nifti && nifti->version == NiftiVersion::Analyze) nifti->version = NiftiVersion::Nifti1;  // as nifticlib
  if (nifti) {
    if (auto e = checkNiftiDims(name, nifti->dim)) return *e;
    static const char* const kOrientation[18] = {"quatern_b", "quatern_c", "quatern_d", "qoffset_x", "qoffset_y",
                                                 "qoffset_z", "srow_x[0]", "srow_x[1]", "srow_x[2]", "srow_x[3]",
                                                 "srow_y[0]", "srow_y[1]", "srow_y[2]", "srow_y[3]", "srow_z[0]",
                                                 "srow_z[1]", "srow_z[2]", "srow_z[3]"};
    for (int i = 0; i < 18; ++i)
      if ((i < 6 ? nifti->qformCode : nifti->sformCode) > 0 && !std::isfinite(nifti->orientation[i])) {
        std::ostringstream os;
        os << "must be finite, got " << nifti->orientation[i];
        return Error{name, kOrientation[i], os.str()};
      }
    if (!(nifti->voxOffset >= 0.0f) || !(nifti->voxOffset < 1e15f)) {
      std::ostringstream os;
      os << "must be a byte offset >= 0, got " << nifti->voxOffset;
      return Error{name, "vox_offset", os.str()};
    }
    for (int d = 1; d <= std::min<int>(3, nifti->dim[0]); ++d) {
      const float p = nifti->pixdim[d];
      if (!(p > 0.0f) || !std::isfinite(p)) {
        std::ostringstream os;
        os << "voxel spacing must be > 0 and finite, got " << p;
        return Error{name, "pixdim[" + std::to_string(d) + "]", os.str()};
      }
    }
  }
  try {
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    return Error{name, "header", std::string("cannot read header: ") + e.GetDescription()};
  }
  // MINC: a time axis comes as vector components, its step as "tstep"; the world is MINC's own
  // RAS already (ITK 5.2's MINC reader does not convert it to LPS), so no LPS -> RAS here.
  double minc[1] = {0.0};
  const bool mincTime = format == "MINC" && io->GetNumberOfComponents() > 1 &&
                        itk::ExposeMetaData<double>(io->GetMetaDataDictionary(), "tstep", minc[0]);
  Result<Header> header = validateHeader(file, *io, 1, options, mincTime);
  if (!header) return header.error();
  Header& h = header.value();
  if (format == "MINC") h.geometry = rasFromLps(h.geometry);  // undoes validateHeader's conversion
  if (nifti) {
    // A degenerate sform (a zero column, as some writers leave it) falls back to the qform.
    auto usable = [](const VolumeGeometry& g) {
      for (int d = 0; d < 3; ++d)
        if (!(g.spacingMm[d] > 0) || !std::isfinite(g.spacingMm[d]) ||
            !(std::fabs(glm::determinant(g.direction)) > 1e-6))
          return false;
      return true;
    };
    VolumeGeometry g = niftiGeometry(*nifti, h.geometry.dims);
    if (!usable(g) && nifti->sformCode > 0) {
      NiftiHeader qformOnly = *nifti;
      qformOnly.sformCode = 0;
      g = niftiGeometry(qformOnly, h.geometry.dims);
    }
    if (!usable(g)) return Error{name, "srow_x", "the affine is singular (a voxel axis has no length)"};
    h.geometry = g;
  }
  const size_t frameVoxels = size_t(h.geometry.voxelCount());
  const size_t n = frameVoxels * size_t(h.frames);  // every frame
  FrameAxis axis;
  axis.count = h.frames;
  axis.chosen = h.frames > 1 ? options.frame : 0;
  if (h.frames > 1 && io->GetNumberOfDimensions() >= 4) axis.spacing = io->GetSpacing(3);
  if (nifti && h.frames > 1) {
    axis.spacing = std::isfinite(nifti->pixdim[4]) ? nifti->pixdim[4] : 0.0;
    axis.units = niftiTimeUnits(nifti->xyztUnits);
  }
  if (mincTime) {
    axis.spacing = std::isfinite(minc[0]) ? std::fabs(minc[0]) : 0.0;
    std::string units;
    if (itk::ExposeMetaData<std::string>(io->GetMetaDataDictionary(), "time:units", units))
      axis.units = units == "sec" || units == "seconds" ? "s" : units.substr(0, 16);
  }
  auto finish = [&](VoxelBuffer buffer) {
    Volume v = std::move(buffer).intoVolume(h.geometry, h.type, file.filename().string());
    v.setFrames(axis);
    return v;
  };
  if (nifti) {
    // Unscaled voxels of a type we keep as stored: read by us, straight into the Volume's buffer
    // (engine/io/nifti_voxels.h). ITK must agree on the type (it gives scaled data as float).
    const std::optional<ScalarType> stored = ownNiftiVoxels ? niftiStoredType(*nifti) : std::nullopt;
    if (stored && *stored == h.type && keptAsStored(h.component)) {
      Result<VoxelBuffer> read =
          readNiftiVoxels(name, *nifti, h.type, int64_t(frameVoxels), h.frames, options.frame, voxels);
      if (!read) return read.error();
      return finish(std::move(*read));
    }
    if (auto e = checkNiftiVoxelBlock(name, *nifti, n)) return *e;  // all of it, whatever the type
  }
  const size_t nativeBytes = n * io->GetComponentSize();
  if (format == "MetaImage") {
    if (auto e = checkMetaImageData(file, nativeBytes)) return *e;
  }
  itk::ImageIORegion region(io->GetNumberOfDimensions());
  for (unsigned d = 0; d < io->GetNumberOfDimensions(); ++d) {
    region.SetIndex(d, 0);
    region.SetSize(d, io->GetDimensions(d));
  }
  io->SetIORegion(region);
  // One frame kept as stored: ITK writes the Volume's own buffer; else the heap, converted below.
  const bool direct = h.frames == 1 && keptAsStored(h.component) && !mincTime;
  VoxelBuffer buffer = direct ? voxels.allocate(nativeBytes) : VoxelBuffer();
  std::vector<uint8_t> native(direct ? 0 : nativeBytes);
  try {
    io->Read(direct ? buffer.data() : native.data());
  } catch (const itk::ExceptionObject& e) {
    return Error{name, "voxels",
                 std::string("cannot read voxel data (truncated or corrupt file?): ") + e.GetDescription()};
  }
  if (direct) return finish(std::move(buffer));
  std::vector<uint8_t> all = convertVoxels(std::move(native), h.component, h.type, n);
  if (mincTime) all = framesFromInterleaved(all, h.type, int64_t(frameVoxels), h.frames);
  return finish(VoxelBuffer(pickFrame(std::move(all), h.type, int64_t(frameVoxels), h.frames, options.frame)));
}

template <typename T>
Result<Volume> readSeriesAs(const fs::path& dir, const std::vector<std::string>& files, ScalarType type,
                            itk::GDCMImageIO* io, VoxelAllocator& voxels) {
  using ImageT = itk::Image<T, 3>;
  auto reader = itk::ImageSeriesReader<ImageT>::New();
  reader->SetImageIO(io);
  reader->SetFileNames(files);
  reader->Update();
  typename ImageT::Pointer image = reader->GetOutput();
  const auto size = image->GetLargestPossibleRegion().GetSize();
  VolumeGeometry g;
  for (unsigned d = 0; d < 3; ++d) {
    g.dims[d] = int(size[d]);
    g.spacingMm[d] = image->GetSpacing()[d];
    g.originMm[d] = image->GetOrigin()[d];
    for (unsigned r = 0; r < 3; ++r) g.direction[d][r] = image->GetDirection()[r][d];
    if (!(g.spacingMm[d] > 0.0) || !std::isfinite(g.spacingMm[d])) {
      std::ostringstream os;
      os << "voxel spacing must be > 0 and finite, got " << g.spacingMm[d];
      return Error{dir.string(), "spacing[" + std::to_string(d) + "]", os.str()};
    }
  }
  g = rasFromLps(g);  // GDCM's IOP/IPP, through ITK, are LPS
  g.frame = WorldFrame::Scanner;
  VoxelBuffer bytes = voxels.allocate(size_t(g.voxelCount()) * sizeof(T));
  std::memcpy(bytes.data(), image->GetBufferPointer(), bytes.size());
  return std::move(bytes).intoVolume(
      g, type, dir.filename().empty() ? dir.parent_path().filename().string() : dir.filename().string());
}

// `dir` names the volume and its errors: the folder, the .dcm file or the DICOMDIR given.
Result<Volume> readDicomFiles(const fs::path& dir, const std::vector<std::string>& files, const ReadOptions& options,
                              VoxelAllocator& voxels) {
  const std::string name = dir.string();
  auto io = itk::GDCMImageIO::New();
  io->SetFileName(files.front());
  try {
    io->ReadImageInformation();
  } catch (const itk::ExceptionObject& e) {
    return Error{files.front(), "header", std::string("cannot read DICOM header: ") + e.GetDescription()};
  }
  if (io->GetNumberOfDimensions() >= 3 && io->GetDimensions(2) > 1 && files.size() > 1)
    return Error{name, "", "series of multi-frame DICOM files is not supported"};
  Result<Header> header = validateHeader(dir, *io, files.size(), options);
  if (!header) return header.error();
  if (auto e = checkSliceSpacing(name, files)) return *e;
  try {
    switch (header->type) {
      case ScalarType::U8:
        return readSeriesAs<uint8_t>(dir, files, ScalarType::U8, io, voxels);
      case ScalarType::I16:
        return readSeriesAs<int16_t>(dir, files, ScalarType::I16, io, voxels);
      case ScalarType::U16:
        return readSeriesAs<uint16_t>(dir, files, ScalarType::U16, io, voxels);
      case ScalarType::F32:
        return readSeriesAs<float>(dir, files, ScalarType::F32, io, voxels);
    }
  } catch (const itk::ExceptionObject& e) {
    return Error{name, "voxels", std::string("cannot read DICOM series: ") + e.GetDescription()};
  }
  return Error{name, "", "unreachable"};
}

Result<Volume> readDicom(const fs::path& file, const ReadOptions& options, VoxelAllocator& voxels) {
  std::error_code ec;
  Result<std::vector<std::string>> files = std::vector<std::string>{};
  if (fs::is_directory(file, ec)) {
    // The requested series, else the one with the most slices (deterministic: first on ties).
    files = dicomSeriesFiles(file, options.dicomSeries);
  } else if (isDicomDir(file)) {
    files = dicomDirFiles(file, options.dicomSeries);
  } else {
    if (!options.dicomSeries.empty())
      return Error{file.string(), "series",
                   "a single DICOM file reads the series that holds it; --series is for folders"};
    files = dicomSeriesOfFile(file);
  }
  if (!files) return files.error();
  return readDicomFiles(file, *files, options, voxels);
}

}  // namespace

namespace {

Result<Volume> readWithItkHere(const fs::path& file, const ReadOptions& options, bool ownNiftiVoxels,
                               VoxelAllocator& voxels) {
  try {
    registerItkFactories();
    std::error_code ec;
    if (fs::is_directory(file, ec) || isDicomDir(file) || detail::lowerExtension(file) == ".dcm")
      return readDicom(file, options, voxels);
    return readSingleFile(file, options, ownNiftiVoxels, voxels);
  } catch (const itk::ExceptionObject& e) {
    return Error{file.string(), "", std::string("ITK: ") + e.GetDescription()};
  } catch (const std::bad_alloc&) {
    return Error{file.string(), "", "out of memory while reading"};
  } catch (const std::exception& e) {
    return Error{file.string(), "", e.what()};
  }
}

}  // namespace

Result<Volume> readWithItk(const fs::path& file, const ReadOptions& options) {
  return readWithItk(file, options, ItkReadHooks{});
}

Result<Volume> readWithItk(const fs::path& file, const ReadOptions& options, const ItkReadHooks& hooks) {
  if (!options.isolateItk) {
    HeapVoxels heap;
    return readWithItkHere(file, options, hooks.ownNiftiVoxels, heap);
  }
  // ITK's readers run in a child process. Fuzzing found crafted inputs that abort GDCM (Debian
  // builds it with assert on), make vnl abort on NaN, divide by zero in MetaIO, or allocate
  // gigabytes; our own checks stop the ones found, the child contains the rest. It gets the
  // budget twice over (native and converted buffers) plus 1 GiB of address space for ITK itself.
  const uint64_t budget = options.memoryBudgetBytes;
  const uint64_t space = budget > (uint64_t(1) << 61) ? 0 : 2 * budget + (uint64_t(1) << 30);
  return readInChildProcess(
      file.string(),
      [&](VoxelAllocator& voxels) {
        // One thread, no pool: the parent's pool threads do not exist in the child.
        itk::MultiThreaderBase::SetGlobalDefaultThreader(itk::MultiThreaderBase::ThreaderEnum::Platform);
        itk::MultiThreaderBase::SetGlobalDefaultNumberOfThreads(1);
        return readWithItkHere(file, options, hooks.ownNiftiVoxels, voxels);
      },
      space, options.itkTimeoutSeconds, hooks.memory);
}

}  // namespace seed::detail
