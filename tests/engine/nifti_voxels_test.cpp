// SPDX-License-Identifier: MIT
// NIfTI-1 voxels read by our own code (engine/io/nifti_voxels.h): bit for bit what ITK's reader
// gives (the oracle: the same read with ItkReadHooks::ownNiftiVoxels off) and what was written,
// for uint8/int16/uint16/float32 in both byte orders, .nii and .nii.gz, past a non-zero
// vox_offset; scaled and converted files still through ITK; the reader child holds the volume once.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/nifti_voxels.h"
#include "engine/io/volume_io.h"
#include "engine/io/volume_io_itk.h"
#include "tests/engine/nifti_bytes.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using testing::Fields;
using testing::nifti1Header;

class NiftiVoxels : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("seed_nifti_voxels_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // `header` + zeros up to vox_offset + `voxels`, as name; a .gz name is gzip'd by gzip(1).
  fs::path write(const std::string& name, std::string header, const Fields& f, const std::string& voxels) const {
    header.resize(size_t(f.voxOffset), '\0');
    const bool gz = name.size() > 3 && name.compare(name.size() - 3, 3, ".gz") == 0;
    const fs::path plain = dir_ / (gz ? name.substr(0, name.size() - 3) : name);
    std::ofstream out(plain, std::ios::binary);
    out.write(header.data(), std::streamsize(header.size()));
    out.write(voxels.data(), std::streamsize(voxels.size()));
    out.close();
    if (gz) {
      EXPECT_EQ(std::system(("gzip -f -n -1 \"" + plain.string() + "\"").c_str()), 0);
    }
    return dir_ / name;
  }
  fs::path dir_;
};

struct Case {
  int16_t datatype, bitpix;
  ScalarType type;
};
constexpr Case kCases[] = {
    {2, 8, ScalarType::U8}, {4, 16, ScalarType::I16}, {512, 16, ScalarType::U16}, {16, 32, ScalarType::F32}};

// `bytes` little-endian bytes of values over each type's whole range (sign bits, high bytes;
// floats signed, tiny and huge, but finite: nifticlib turns NaN and Inf into 0).
std::string valueBytes(ScalarType type, size_t bytes, uint32_t seed) {
  std::string b(bytes, '\0');
  uint32_t x = seed;
  for (size_t i = 0; i < bytes; ++i) {
    x = x * 1664525u + 1013904223u;
    b[i] = char(x >> 24);
  }
  if (type == ScalarType::F32)
    for (size_t i = 3; i < bytes; i += 4)
      if ((uint8_t(b[i]) & 0x7f) == 0x7f && (uint8_t(b[i - 1]) & 0x80)) b[i] = char(uint8_t(b[i]) ^ 0x01);
  return b;
}

// Each `width`-byte value of `b` with its bytes reversed.
std::string swappedValues(std::string b, size_t width) {
  for (size_t at = 0; at + width <= b.size(); at += width)
    for (size_t lo = at, hi = at + width - 1; lo < hi; ++lo, --hi) std::swap(b[lo], b[hi]);
  return b;
}

Result<Volume> read(const fs::path& file, bool own, ReadOptions options = {}, ReaderMemory* memory = nullptr) {
  detail::ItkReadHooks hooks;
  hooks.ownNiftiVoxels = own;
  hooks.memory = memory;
  return detail::readWithItk(file, options, hooks);
}

std::string bytesOf(const Volume& v) {
  return std::string(reinterpret_cast<const char*>(v.bytes().data()), v.bytes().size());
}

TEST_F(NiftiVoxels, OwnReadIsBitIdenticalToItksForEveryKeptTypeByteOrderAndCompression) {
  for (const Case& c : kCases) {
    for (bool bigEndian : {false, true}) {
      for (const char* ext : {".nii", ".nii.gz"}) {
        Fields f;
        f.dim[0] = 3, f.dim[1] = 7, f.dim[2] = 5, f.dim[3] = 3;
        f.datatype = c.datatype, f.bitpix = c.bitpix;
        f.voxOffset = 432;  // past a gap of zeros after the 348-byte header and its 4 extension bytes
        f.magic = "n+1";
        f.slope = c.type == ScalarType::U16 ? 1.0 : 0.0;  // both spellings of "unscaled"
        const size_t width = scalarTypeBytes(c.type);
        const std::string values = valueBytes(c.type, 7 * 5 * 3 * width, uint32_t(c.datatype) * 7 + bigEndian);
        const std::string header = bigEndian ? testing::byteSwappedNifti1(nifti1Header(f)) : nifti1Header(f);
        const std::string name = std::string(scalarTypeName(c.type)) + (bigEndian ? "_be" : "_le") + ext;
        SCOPED_TRACE(name);
        const fs::path file = write(name, header, f, bigEndian ? swappedValues(values, width) : values);
        ReadOptions inProcess;
        inProcess.isolateItk = false;
        Result<Volume> own = read(file, true), ownHere = read(file, true, inProcess), itk = read(file, false);
        ASSERT_TRUE(own.ok()) << own.error().message();
        ASSERT_TRUE(ownHere.ok()) << ownHere.error().message();
        ASSERT_TRUE(itk.ok()) << itk.error().message();
        EXPECT_EQ(own->type(), c.type);
        EXPECT_EQ(itk->type(), c.type);
        EXPECT_EQ(bytesOf(*own), values);  // what was written, in native order
        EXPECT_TRUE(own->bytes() == itk->bytes());
        EXPECT_TRUE(ownHere->bytes() == itk->bytes());
        EXPECT_EQ(own->geometry(), itk->geometry());
        EXPECT_EQ(own->geometry().dims, glm::ivec3(7, 5, 3));
      }
    }
  }
}

TEST_F(NiftiVoxels, AVoxOffsetInsideTheHeaderStartsWhereItksReaderStarts) {
  // nifticlib does not read a single file's voxels from inside its 348-byte header: a smaller
  // vox_offset (0 as some writers leave it, or 100) starts where ITK's reader starts. (Our float32
  // read, older than the others, read the header's bytes as voxels.)
  for (const char* ext : {".nii", ".nii.gz"}) {
    for (double offset : {0.0, 100.0, 347.0, 348.0, 350.0}) {
      for (const char* magic : {"n+1", ""}) {
        for (int16_t datatype : {512, 16}) {
          Fields f;
          f.dim[0] = 3, f.dim[1] = 6, f.dim[2] = 5, f.dim[3] = 4;
          f.datatype = datatype, f.bitpix = datatype == 16 ? 32 : 16;
          f.voxOffset = offset;
          f.magic = magic;
          SCOPED_TRACE(std::string(ext) + " vox_offset " + std::to_string(offset) + " magic '" + magic + "' datatype " +
                       std::to_string(datatype));
          // The file: header, 4 zero bytes (no extensions), then a ramp of uint16 from 1000.
          std::string header = nifti1Header(f);
          header.resize(352, '\0');
          std::string ramp;
          for (uint16_t v = 1000; v < 1000 + 2 * 6 * 5 * 4 + 8; ++v) ramp.append(reinterpret_cast<const char*>(&v), 2);
          Fields at352 = f;
          at352.voxOffset = 352;  // only where write() pads to
          const fs::path file = write(std::string("o") + (*magic ? "n" : "a") + ext, header, at352, ramp);
          Result<Volume> own = read(file, true), itk = read(file, false);
          ASSERT_EQ(own.ok(), itk.ok()) << (own.ok() ? itk.error().message() : own.error().message());
          if (!own.ok()) continue;
          EXPECT_TRUE(own->bytes() == itk->bytes()) << "own first voxel " << own->at(0) << ", ITK's " << itk->at(0);
        }
      }
    }
  }
}

TEST_F(NiftiVoxels, OneFrameAndTheTimeMipOfA4dFileMatchItk) {
  Fields f;
  f.dim[0] = 4, f.dim[1] = 4, f.dim[2] = 3, f.dim[3] = 2, f.dim[4] = 3;
  f.datatype = 4, f.bitpix = 16;
  f.voxOffset = 400;
  f.magic = "n+1";
  const size_t frameBytes = 4 * 3 * 2 * 2;
  const std::string values = valueBytes(ScalarType::I16, 3 * frameBytes, 99);
  const fs::path file = write("t.nii.gz", testing::byteSwappedNifti1(nifti1Header(f)), f, swappedValues(values, 2));
  for (int frame : {0, 2, kFrameMip}) {
    SCOPED_TRACE(frame);
    ReadOptions options;
    options.frame = frame;
    Result<Volume> own = read(file, true, options), itk = read(file, false, options);
    ASSERT_TRUE(own.ok()) << own.error().message();
    ASSERT_TRUE(itk.ok()) << itk.error().message();
    EXPECT_TRUE(own->bytes() == itk->bytes());
    EXPECT_EQ(own->frames(), itk->frames());
    EXPECT_EQ(own->frames().count, 3);
    if (frame >= 0) {
      EXPECT_EQ(bytesOf(*own), values.substr(frameBytes * size_t(frame), frameBytes));
    }
  }
  ReadOptions mip;
  mip.frame = kFrameMip;
  Result<Volume> m = read(file, true, mip);
  ASSERT_TRUE(m.ok());
  for (int64_t i = 0; i < 4 * 3 * 2; ++i) {  // the maximum of the three frames' int16 values
    int16_t best = std::numeric_limits<int16_t>::min();
    for (size_t t = 0; t < 3; ++t) {
      int16_t v;
      std::memcpy(&v, values.data() + t * frameBytes + size_t(i) * 2, 2);
      best = std::max(best, v);
    }
    EXPECT_EQ(m->at(i), best) << "voxel " << i;
  }
}

TEST_F(NiftiVoxels, ScaledAndConvertedFilesStillGoThroughItkWithTheirValues) {
  struct Scaled {
    int16_t datatype, bitpix;
    double slope, inter;
    ScalarType expected;
  };
  // uint16 scaled (slope 2, inter -5; slope 1, inter 3), int16 halved, and int8 (-> int16).
  for (const Scaled& s : {Scaled{512, 16, 2.0, -5.0, ScalarType::F32}, Scaled{512, 16, 1.0, 3.0, ScalarType::F32},
                          Scaled{4, 16, 0.5, 0.0, ScalarType::F32}, Scaled{256, 8, 0.0, 0.0, ScalarType::I16}}) {
    Fields f;
    f.dim[0] = 3, f.dim[1] = 5, f.dim[2] = 4, f.dim[3] = 3;
    f.datatype = s.datatype, f.bitpix = s.bitpix, f.slope = s.slope, f.inter = s.inter;
    f.voxOffset = 352;
    f.magic = "n+1";
    const size_t width = size_t(s.bitpix / 8);
    const std::string values = valueBytes(ScalarType::U8, 60 * width, uint32_t(s.datatype));
    SCOPED_TRACE(std::to_string(s.datatype) + " slope " + std::to_string(s.slope));
    const fs::path file = write("s.nii", nifti1Header(f), f, values);
    Result<Volume> own = read(file, true), itk = read(file, false);
    ASSERT_TRUE(own.ok()) << own.error().message();
    ASSERT_TRUE(itk.ok()) << itk.error().message();
    EXPECT_EQ(own->type(), s.expected);
    EXPECT_TRUE(own->bytes() == itk->bytes());
    for (int64_t i = 0; i < 60; ++i) {
      double stored = 0;
      if (s.datatype == 512) {
        uint16_t v;
        std::memcpy(&v, values.data() + i * 2, 2);
        stored = v;
      } else if (s.datatype == 4) {
        int16_t v;
        std::memcpy(&v, values.data() + i * 2, 2);
        stored = v;
      } else {
        stored = double(int8_t(values[size_t(i)]));
      }
      const double expected = s.slope == 0.0 ? stored : stored * s.slope + s.inter;
      EXPECT_EQ(own->at(i), float(expected)) << "voxel " << i;
    }
  }
}

TEST_F(NiftiVoxels, OnlyUnscaledKeptTypesAreReadByUs) {
  detail::NiftiHeader h;
  h.datatype = 512;
  EXPECT_EQ(detail::niftiStoredType(h), ScalarType::U16);
  h.sclSlope = 1.0;
  EXPECT_EQ(detail::niftiStoredType(h), ScalarType::U16);
  h.sclInter = 3.0;
  EXPECT_EQ(detail::niftiStoredType(h), std::nullopt);  // an offset is scaling
  h.sclSlope = 2.0, h.sclInter = 0.0;
  EXPECT_EQ(detail::niftiStoredType(h), std::nullopt);
  h.sclSlope = std::nan("");
  EXPECT_EQ(detail::niftiStoredType(h), std::nullopt);
  h.sclSlope = 0.0;
  for (int16_t other : {256, 8, 64, 768, 1024, 1280, 128}) {  // int8, int32, float64, uint32, (u)int64, RGB
    h.datatype = other;
    EXPECT_EQ(detail::niftiStoredType(h), std::nullopt) << other;
  }
  h.datatype = 2;
  EXPECT_EQ(detail::niftiStoredType(h), ScalarType::U8);
  h.datatype = 4;
  EXPECT_EQ(detail::niftiStoredType(h), ScalarType::I16);
  h.datatype = 16;
  EXPECT_EQ(detail::niftiStoredType(h), ScalarType::F32);
}

TEST_F(NiftiVoxels, CutShortOrCorruptVoxelsAreErrorsNamingTheField) {
  Fields f;
  f.dim[0] = 3, f.dim[1] = 40, f.dim[2] = 30, f.dim[3] = 20;
  f.datatype = 512, f.bitpix = 16;
  f.voxOffset = 432;
  f.magic = "n+1";
  const std::string values = valueBytes(ScalarType::U16, 24000 * 2, 5);
  const fs::path cut = write("cut.nii", nifti1Header(f), f, values.substr(0, 10000));
  for (bool isolate : {true, false}) {
    ReadOptions options;
    options.isolateItk = isolate;
    Result<Volume> r = read(cut, true, options);
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error(), (Error{cut.string(), "voxels",
                                "file truncated: 48000 voxel bytes expected after byte 432, file holds 10000"}));
  }
  const fs::path cutGz = write("cut.nii.gz", nifti1Header(f), f, values.substr(0, 10000));
  Result<Volume> r = read(cutGz, true);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error(), (Error{cutGz.string(), "voxels",
                              "file truncated: 48000 voxel bytes expected after byte 432, file holds 10000"}));
  // A flipped byte inside the deflate stream: zlib's data error, or a stream that ends early.
  const fs::path bad = write("bad.nii.gz", nifti1Header(f), f, values);
  std::string gz;
  {
    std::ifstream in(bad, std::ios::binary);
    gz.assign(std::istreambuf_iterator<char>(in), {});
  }
  for (size_t i = gz.size() / 3; i < gz.size() / 3 + 64; ++i) gz[i] = char(~gz[i]);
  std::ofstream(bad, std::ios::binary).write(gz.data(), std::streamsize(gz.size()));
  Result<Volume> corrupt = read(bad, true);
  ASSERT_FALSE(corrupt.ok());
  EXPECT_EQ(corrupt.error().field, "voxels") << corrupt.error().message();
}

TEST_F(NiftiVoxels, TheReaderChildHoldsAUint16VolumeOnceInTheSharedMemory) {
  // 512^3 uint16, 256 MiB. ITK's reader held nifticlib's copy beside ours (the child peaked at
  // twice the volume); now the child reads into the shared memory the parent maps, and its peak
  // is the volume plus ITK's and zlib's working memory (measured: 11 MiB; ITK's read: 267 MiB).
  constexpr int kSide = 512;
  const size_t sliceVoxels = size_t(kSide) * kSide, volumeBytes = sliceVoxels * kSide * 2;
  Fields f;
  f.dim[0] = 3, f.dim[1] = kSide, f.dim[2] = kSide, f.dim[3] = kSide;
  f.datatype = 512, f.bitpix = 16;
  f.voxOffset = 352;
  f.magic = "n+1";
  const fs::path file = dir_ / "big.nii";
  {
    std::string header = nifti1Header(f);
    header.resize(352, '\0');
    std::ofstream out(file, std::ios::binary);
    out.write(header.data(), std::streamsize(header.size()));
    std::vector<uint16_t> slice(sliceVoxels);
    for (int k = 0; k < kSide; ++k) {
      for (size_t i = 0; i < sliceVoxels; ++i) slice[i] = uint16_t((i * 2654435761u + size_t(k) * 40503u) >> 8);
      out.write(reinterpret_cast<const char*>(slice.data()), std::streamsize(slice.size() * 2));
    }
  }
  ReaderMemory memory;
  Result<Volume> v = read(file, true, {}, &memory);
  ASSERT_TRUE(v.ok()) << v.error().message();
  ASSERT_EQ(v->bytes().size(), volumeBytes);
  for (int k : {0, 1, 300, kSide - 1})
    for (size_t i : {size_t(0), size_t(77777), sliceVoxels - 1})
      EXPECT_EQ(v->at(int64_t(size_t(k) * sliceVoxels + i)),
                double(uint16_t((i * 2654435761u + size_t(k) * 40503u) >> 8)));
  EXPECT_EQ(memory.copiedBytes, 0u);  // read in place: nothing copied after the read
  const double mib = 1 << 20;
  const double grew = double(memory.peakRssBytes - std::min(memory.peakRssBytes, memory.startRssBytes)) / mib;
  ASSERT_GT(memory.peakRssBytes, 0u) << "no VmHWM in /proc/self/status";
  EXPECT_GT(grew, double(volumeBytes) / mib * 0.95) << "the child's peak should hold the volume";
  EXPECT_LT(grew, double(volumeBytes) / mib + 48)
      << "the child's peak grew " << grew << " MiB for a " << double(volumeBytes) / mib << " MiB volume";
}

}  // namespace
}  // namespace seed
