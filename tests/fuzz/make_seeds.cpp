// SPDX-License-Identifier: MIT
// Writes the seed corpora under DIR/{volume,raw,session,gui_script,tf_preset,nifti_family}: tiny valid files from the
// engine's own writers plus hand-broken variants (truncated, header bytes flipped, absurd sizes). Each < 8 KiB. Usage:
// fuzz_make_seeds DIR [SESSION.json ...]   (sessions are copied in as extra seeds)
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "engine/io/volume_io.h"
#include "engine/scene/dataset.h"
#include "engine/scene/session.h"
#include "engine/scene/session_json.h"
#include "engine/scene/tf_preset.h"
#include "tests/engine/nifti_bytes.h"
#include "tests/fuzz/fuzz_input.h"

namespace fs = std::filesystem;
using namespace seed;

namespace {

std::string readAll(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

void writeAll(const fs::path& file, const std::string& bytes) {
  if (bytes.size() >= 8192) {
    std::fprintf(stderr, "seed %s is %zu bytes (limit 8 KiB)\n", file.c_str(), bytes.size());
    std::exit(1);
  }
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
}

Volume tinyVolume(ScalarType type) {
  VolumeGeometry g;
  g.dims = {4, 3, 2};
  g.spacingMm = {0.5, 1.0, 2.5};
  g.originMm = {-1.0, 2.0, 3.0};
  const size_t n = size_t(g.voxelCount());
  std::vector<uint8_t> bytes(n * scalarTypeBytes(type));
  for (size_t i = 0; i < n; ++i) {
    switch (type) {
      case ScalarType::U8:
        bytes[i] = uint8_t(i * 9);
        break;
      case ScalarType::I16: {
        int16_t v = int16_t(i * 1000 - 9000);
        std::memcpy(&bytes[2 * i], &v, 2);
        break;
      }
      case ScalarType::U16: {
        uint16_t v = uint16_t(i * 2700);
        std::memcpy(&bytes[2 * i], &v, 2);
        break;
      }
      case ScalarType::F32: {
        float v = float(i) * 0.25f - 1.0f;
        std::memcpy(&bytes[4 * i], &v, 4);
        break;
      }
    }
  }
  return Volume(g, type, std::move(bytes), "tiny");
}

template <typename T>
std::string bytesOf(const T& v) {
  return std::string(reinterpret_cast<const char*>(&v), sizeof(T));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s DIR [SESSION.json ...]\n", argv[0]);
    return 2;
  }
  const fs::path dir = argv[1];
  for (const char* sub : {"volume", "raw", "session"}) fs::create_directories(dir / sub);
  const fs::path scratch = fs::temp_directory_path() / "seedlings_make_seeds";
  fs::create_directories(scratch);

  // volume: byte 0 selects the extension in fuzz::kVolumeExtensions.
  const char* const* exts = fuzz::kVolumeExtensions;
  const ScalarType types[] = {ScalarType::U8, ScalarType::I16, ScalarType::U16, ScalarType::F32};
  for (int e = 0; e < 5; ++e) {
    for (ScalarType t : types) {
      if (e == 4 && t != ScalarType::U8) continue;  // .den holds u8 only
      const fs::path file = scratch / (std::string("tiny") + exts[e]);
      if (Status s = writeVolume(tinyVolume(t), file); !s) {
        std::fprintf(stderr, "%s\n", s.error().message().c_str());
        return 1;
      }
      const std::string body = readAll(file);
      const std::string tag = std::string(1, char(e));
      const std::string stem = std::string(exts[e] + 1) + "_" + scalarTypeName(t);
      for (char& c : const_cast<std::string&>(stem))
        if (c == '.') c = '_';
      writeAll(dir / "volume" / (stem + "_valid"), tag + body);
      if (t != ScalarType::U8) continue;
      writeAll(dir / "volume" / (stem + "_truncated"), tag + body.substr(0, body.size() / 2));
      std::string flipped = body;
      for (size_t i = 0; i < std::min<size_t>(flipped.size(), 64); i += 7) flipped[i] ^= 0x5a;
      writeAll(dir / "volume" / (stem + "_flipped"), tag + flipped);
    }
  }
  // Hand-made headers: a .den claiming 32767^3 voxels; a NIfTI-ish header with negative dims.
  {
    std::vector<int16_t> den(29, 0);
    den[0] = 1;
    den[25] = den[26] = den[27] = 32767;
    std::string b(reinterpret_cast<const char*>(den.data()), den.size() * 2);
    b += bytesOf(int32_t(-1));
    writeAll(dir / "volume" / "den_huge", std::string(1, char(4)) + b);
  }
  // DICOM (7): single slices of a series our writer makes (one 4x3 slice per file), u8 and i16.
  for (ScalarType t : {ScalarType::U8, ScalarType::I16}) {
    const fs::path series = scratch / (std::string("series_") + scalarTypeName(t) + ".dcmdir");
    fs::remove_all(series);
    if (Status s = writeVolume(tinyVolume(t), series); !s) {
      std::fprintf(stderr, "%s\n", s.error().message().c_str());
      return 1;
    }
    const std::string slice = readAll(series / "slice_00000.dcm");
    writeAll(dir / "volume" / (std::string("dcm_") + scalarTypeName(t) + "_slice"), std::string(1, char(7)) + slice);
    if (t == ScalarType::U8)
      writeAll(dir / "volume" / "dcm_uint8_truncated", std::string(1, char(7)) + slice.substr(0, slice.size() / 2));
  }
  // Detached headers (.nhdr = 5, .mhd = 6) that point at the data file the fuzzer writes.
  {
    const std::string data = fuzz::kDetachedData;
    writeAll(dir / "volume" / "nhdr_uint8_detached",
             std::string(1, char(5)) +
                 "NRRD0004\ntype: uint8\ndimension: 3\nsizes: 8 8 8\nspacings: 1 1 2\n"
                 "encoding: raw\ndata file: " +
                 data + "\n\n");
    writeAll(dir / "volume" / "nhdr_int16_detached",
             std::string(1, char(5)) +
                 "NRRD0004\ntype: short\ndimension: 3\nsizes: 8 8 4\nendian: little\n"
                 "encoding: raw\ndata file: " +
                 data + "\n\n");
    writeAll(dir / "volume" / "mhd_uint8_detached",
             std::string(1, char(6)) +
                 "ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementSpacing = 1 1 2\n"
                 "ElementType = MET_UCHAR\nElementDataFile = " +
                 data + "\n");
    writeAll(dir / "volume" / "mhd_float_detached", std::string(1, char(6)) +
                                                        "ObjectType = Image\nNDims = 3\nDimSize = 8 8 4\n"
                                                        "ElementType = MET_FLOAT\nElementDataFile = " +
                                                        data + "\n");
  }
  {
    std::string nii(352, '\0');
    const int32_t sizeofHdr = 348;
    std::memcpy(&nii[0], &sizeofHdr, 4);
    const int16_t dim[8] = {3, -4, 30000, 30000, 1, 1, 1, 1};
    std::memcpy(&nii[40], dim, 16);
    const int16_t datatype = 16, bitpix = 32;
    std::memcpy(&nii[70], &datatype, 2);
    std::memcpy(&nii[72], &bitpix, 2);
    const float pixdim[8] = {1, 1, 1, 1, 1, 1, 1, 1};
    std::memcpy(&nii[76], pixdim, 32);
    const float voxOffset = 352;
    std::memcpy(&nii[108], &voxOffset, 4);
    std::memcpy(&nii[344], "n+1\0", 4);
    writeAll(dir / "volume" / "nii_negative_dim", std::string(1, char(0)) + nii);
  }

  // nifti_family: byte 0 even = one .nii, odd = a .hdr/.img pair; byte 1 the frame (0, 1, MIP).
  {
    namespace nb = seed::testing;
    fs::create_directories(dir / "nifti_family");
    nb::Fields f;  // NIfTI-2, int16, 4x3x2, sform
    writeAll(dir / "nifti_family" / "nifti2_single",
             std::string("\0\0", 2) + nb::nifti2Header(f) + std::string(4, '\0') + nb::voxels(f));
    nb::Fields f4 = f;  // 4-D, two frames, asked for the time MIP
    f4.dim[0] = 4;
    f4.dim[4] = 2;
    writeAll(dir / "nifti_family" / "nifti2_4d_mip",
             std::string("\0\2", 2) + nb::nifti2Header(f4) + std::string(4, '\0') + nb::voxels(f4));
    nb::Fields pair = f;  // NIfTI-2 pair: vox_offset 0 in the .img
    pair.magic = "ni2";
    pair.voxOffset = 0;
    writeAll(dir / "nifti_family" / "nifti2_pair", std::string("\1\0", 2) + nb::nifti2Header(pair) + nb::voxels(pair));
    nb::Fields one = f;  // NIfTI-1 pair, frame 1 of two
    one.magic = "ni1";
    one.voxOffset = 0;
    one.dim[0] = 4;
    one.dim[4] = 2;
    writeAll(dir / "nifti_family" / "nifti1_pair_frame1",
             std::string("\1\1", 2) + nb::nifti1Header(one) + nb::voxels(one));
    nb::Fields analyze = one;  // ANALYZE 7.5: no magic, SPM origin
    analyze.magic = "";
    analyze.dim[0] = 3;
    analyze.dim[4] = 1;
    analyze.spmOrigin[0] = 2;
    analyze.spmOrigin[1] = 2;
    analyze.spmOrigin[2] = 1;
    writeAll(dir / "nifti_family" / "analyze_pair",
             std::string("\1\0", 2) + nb::nifti1Header(analyze) + nb::voxels(analyze));
  }

  // raw: spec (int32 dims x3, type, bigEndian, uint64 headerBytes, double spacing x3), then data.
  auto rawSeed = [&](const std::string& name, glm::ivec3 dims, uint8_t type, bool big, uint64_t header,
                     glm::dvec3 spacing, size_t dataBytes) {
    std::string b;
    for (int a = 0; a < 3; ++a) b += bytesOf(int32_t(dims[a]));
    b += char(type);
    b += char(big ? 1 : 0);
    b += bytesOf(header);
    for (int a = 0; a < 3; ++a) b += bytesOf(double(spacing[a]));
    for (size_t i = 0; i < dataBytes; ++i) b += char(i * 37);
    writeAll(dir / "raw" / name, b);
  };
  rawSeed("u8_exact", {4, 3, 2}, 0, false, 0, {1, 1, 1}, 24);
  rawSeed("i16_big_header", {2, 2, 2}, 1, true, 16, {0.5, 0.5, 3}, 16 + 16);
  rawSeed("u16_little", {3, 1, 1}, 2, false, 0, {1, 2, 3}, 6);
  rawSeed("f32_exact", {2, 2, 1}, 3, false, 4, {1, 1, 1}, 4 + 16);
  rawSeed("trailing", {2, 2, 2}, 0, false, 0, {1, 1, 1}, 9);
  rawSeed("huge_dims", {1 << 30, 1 << 30, 1 << 30}, 3, false, 0, {1, 1, 1}, 8);
  rawSeed("zero_spacing", {2, 1, 1}, 0, false, 0, {0, 1, 1}, 2);
  rawSeed("header_wraps", {2, 1, 1}, 0, false, ~uint64_t(0), {1, 1, 1}, 1);

  // session: the engine's own defaults, the shipped sessions, and broken variants.
  const Volume tiny = tinyVolume(ScalarType::U8);
  Session s = defaultSessionFor(tiny, "phantom");
  Seed seedPoint;
  seedPoint.positionVoxel = {1, 1, 0.5f};
  s.seeds.push_back(seedPoint);
  const std::string valid = toJson(s).dump(1);
  writeAll(dir / "session" / "default_valid.json", valid);
  writeAll(dir / "session" / "default_truncated.json", valid.substr(0, valid.size() / 2));
  writeAll(dir / "session" / "wrong_types.json",
           R"({"camera": {"width": "wide", "height": -1}, "threads": 1e300, "seeds": {}})");
  writeAll(dir / "session" / "unknown_field.json", R"({"dataset": {"sauce": "phantom"}})");
  writeAll(dir / "session" / "raw_dataset.json",
           R"({"dataset": {"source": "x.raw", "raw": {"dims": [2, 2, 2], "type": "uint16",)"
           R"( "spacing": [1, 1, 1], "bigEndian": true, "headerBytes": 0}}})");
  for (int i = 2; i < argc; ++i) writeAll(dir / "session" / fs::path(argv[i]).filename(), readAll(argv[i]));

  // gui_script: a script as the Xvfb tests write them, and lines each parser check refuses.
  fs::create_directories(dir / "gui_script");
  writeAll(dir / "gui_script" / "workbench.txt",
           "wait-idle 60\nsave-live-image live.png\nset /camera/azimuthDeg 35\nwait-idle 60\n"
           "click-slice 0.5 0.5\nwait-frames 3\nseedling-add\npriority eligibility 0\ngrow 300\n"
           "scrub 150   # back\nmode side-by-side\nrecord-start rec.mp4\ngrow-start 50\ngrow-pause\n"
           "record-stop\nsave-session s.json\nprint-status\nquit\n");
  writeAll(dir / "gui_script" / "bad_kinds.txt", "grow abc\nwait-idle nan\nmode volume\nbench-grow 60 -1\n");
  writeAll(dir / "gui_script" / "bad_counts.txt", "grow\nwait-idle 1 2\nfly 3\n\r\n# only a comment\n");
  // tf_preset: the shipped sessions' TFs as ParaView presets, and broken variants.
  fs::create_directories(dir / "tf_preset");
  for (const auto& [name, tf] : s.transferFunctions)
    if (Result<std::string> text = paraViewPresetText(name, tf)) writeAll(dir / "tf_preset" / (name + ".json"), *text);
  writeAll(dir / "tf_preset" / "sharpness.json",
           R"([{"Name": "s", "ColorSpace": "RGB", "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1],)"
           R"( "Points": [0, 0, 0.5, 0, 0.5, 0.3, 0.2, 1.0, 1, 1, 0.5, 0.3]}])");
  writeAll(dir / "tf_preset" / "unsorted_nan.json",
           R"([{"Name": "u", "RGBPoints": [1, 0, 0, 0, 0, 1, 1, 1], "Points": [0, NaN, 0.5, 0]}])");
  writeAll(dir / "tf_preset" / "diverging.json", R"([{"Name": "d", "ColorSpace": "Diverging", "RGBPoints": []}])");
  fs::remove_all(scratch);
  std::printf("seeds written to %s\n", dir.c_str());
  return 0;
}
