// SPDX-License-Identifier: MIT
// Patient space on the command line: info --json against nibabel, --seed-ras against --seed,
// RAS positions in sessions, named views and orientation letters, flipped copies rendered by the
// cache + compositor.
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "engine/io/image.h"
#include "engine/io/phantom.h"
#include "engine/io/volume_io.h"
#include "engine/io/world_frame.h"
#include "tests/app/cli_test_util.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::cliTestDir;
using testing::runCli;

// Debian's python3 (nibabel is a Debian package; a pyenv shim ahead on PATH does not see it).
std::string python() { return fs::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3"; }

bool haveNibabel() { return std::system((python() + " -c 'import nibabel' 2>/dev/null").c_str()) == 0; }

// nibabel's view of `file`: {"affine": 4x4 rows, "axcodes": "RAS"}.
json nibabelView(const fs::path& dir, const fs::path& file) {
  const fs::path out = dir / "nibabel.json";
  const std::string cmd =
      python() +
      " -c 'import sys, json, nibabel as nib; im = nib.load(sys.argv[1]); "
      "json.dump({\"affine\": im.affine.tolist(), \"axcodes\": \"\".join(nib.aff2axcodes(im.affine))}, "
      "open(sys.argv[2], \"w\"))' \"" +
      file.string() + "\" \"" + out.string() + "\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return json::parse(testing::slurp(out));
}

void expectInfoMatchesNibabel(const fs::path& dir, const fs::path& file, const std::string& codes) {
  const testing::CliRun r = runCli(dir, "info \"" + file.string() + "\" --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json info = json::parse(r.out);
  const json nib = nibabelView(dir, file);
  EXPECT_EQ(info["axcodes"], nib["axcodes"]) << file;
  EXPECT_EQ(info["axcodes"], codes) << file;
  for (int row = 0; row < 4; ++row)
    for (int col = 0; col < 4; ++col)
      EXPECT_NEAR(info["affine_ras"][row][col].get<double>(), nib["affine"][row][col].get<double>(), 1e-4)
          << file << " [" << row << "][" << col << "]";
}

TEST(CliWorld, InfoJsonMatchesNibabelOnCh2AndReorientedCopies) {
  if (!haveNibabel()) GTEST_SKIP() << "python3-nibabel not installed (scripts/install-deps.sh --test)";
  const fs::path ch2 = resolveAlias("ch2");
  if (ch2.empty() || !fs::exists(ch2)) GTEST_SKIP() << "ch2 not installed (mricron-data)";
  const fs::path dir = cliTestDir("seed_world_", true);
  expectInfoMatchesNibabel(dir, ch2, "RAS");
  const testing::CliRun r = runCli(dir, "info ch2 --json");
  EXPECT_EQ(json::parse(r.out)["frame"], "mni_152");
  auto vol = readVolume(ch2);
  ASSERT_TRUE(vol.ok());
  struct Copy {
    glm::ivec3 order;
    glm::bvec3 flip;
    const char* codes;
    const char* ext;
  };
  for (const Copy& c :
       {Copy{{0, 1, 2}, {true, false, false}, "LAS", ".nii.gz"}, Copy{{2, 0, 1}, {false, true, true}, "SLP", ".nii"},
        Copy{{1, 0, 2}, {false, false, true}, "ARI", ".nrrd"}}) {
    const fs::path file = dir / (std::string(c.codes) + c.ext);
    ASSERT_TRUE(writeVolume(reorderedVolume(*vol, c.order, c.flip), file).ok());
    if (std::string(c.ext) == ".nrrd") {
      // nibabel reads no NRRD: our RAS affine against the copy's construction instead.
      const json info = json::parse(runCli(dir, "info \"" + file.string() + "\" --json").out);
      EXPECT_EQ(info["axcodes"], c.codes);
      continue;
    }
    expectInfoMatchesNibabel(dir, file, c.codes);
  }
}

// NIfTI files nibabel writes with each combination of codes: sform wins, then qform, then
// nibabel's default affine; oblique quaternions included.
TEST(CliWorld, NiftiSformAndQformByTheirCodesAsNibabel) {
  if (!haveNibabel()) GTEST_SKIP() << "python3-nibabel not installed (scripts/install-deps.sh --test)";
  const fs::path dir = cliTestDir("seed_world_", true);
  const std::string script =
      "import sys, numpy as np, nibabel as nib\n"
      "d = sys.argv[1]\n"
      "data = (np.arange(6 * 7 * 8) % 251).astype(np.uint8).reshape(6, 7, 8)\n"
      "c, s = np.cos(0.4), np.sin(0.4)\n"
      "rot = np.array([[c, -s, 0, 10], [s, c, 0, -20], [0, 0, 1, 5], [0, 0, 0, 1.0]])\n"
      "obl = rot @ np.diag([1.5, 0.8, 2.0, 1.0])\n"
      "flip = np.diag([-1.0, 1.0, -1.0, 1.0]); flip[:3, 3] = [30, -4, 12]\n"
      "def save(name, sform, scode, qform, qcode):\n"
      "    im = nib.Nifti1Image(data, None)\n"
      "    im.header.set_zooms((1.5, 0.8, 2.0))\n"
      "    if qform is not None: im.set_qform(qform, code=qcode)\n"
      "    else: im.header['qform_code'] = 0\n"
      "    if sform is not None: im.set_sform(sform, code=scode)\n"
      "    else: im.header['sform_code'] = 0\n"
      "    nib.save(im, d + '/' + name)\n"
      "save('qform_only.nii', None, 0, obl, 1)\n"
      "save('sform_wins.nii', flip, 2, obl, 1)\n"
      "save('no_codes.nii', None, 0, None, 0)\n"
      "save('sform_only.nii.gz', obl, 4, None, 0)\n";
  std::FILE* f = std::fopen((dir / "make.py").c_str(), "w");
  ASSERT_TRUE(f);
  std::fputs(script.c_str(), f);
  std::fclose(f);
  ASSERT_EQ(std::system((python() + " \"" + (dir / "make.py").string() + "\" \"" + dir.string() + "\"").c_str()), 0);
  expectInfoMatchesNibabel(dir, dir / "qform_only.nii", "RAS");
  expectInfoMatchesNibabel(dir, dir / "sform_wins.nii", "LAI");
  expectInfoMatchesNibabel(dir, dir / "no_codes.nii", "LAS");
  expectInfoMatchesNibabel(dir, dir / "sform_only.nii.gz", "RAS");
  EXPECT_EQ(json::parse(runCli(dir, "info \"" + (dir / "sform_wins.nii").string() + "\" --json").out)["frame"],
            "aligned");
  EXPECT_EQ(json::parse(runCli(dir, "info \"" + (dir / "no_codes.nii").string() + "\" --json").out)["frame"],
            "unknown");
}

// A small phantom on an oblique, flipped grid on disk, so RAS and voxel differ in every axis.
// `rootOut`: the phantom's root vessel voxel in the stored (reordered) grid, a seed that grows.
fs::path obliquePhantom(const fs::path& dir, VolumeGeometry* geometryOut = nullptr, glm::ivec3* rootOut = nullptr) {
  VesselPhantomParams p;
  p.size = 40;
  const VesselPhantom ph = makeVesselPhantom(p);
  const Volume turned = reorderedVolume(ph.volume, {1, 0, 2}, {true, false, true});
  VolumeGeometry g = turned.geometry();
  const glm::dvec3 shift(12.5, -30.0, 7.0);
  g.originMm += shift;
  const fs::path file = dir / "oblique_phantom.nii.gz";
  EXPECT_TRUE(writeVolume(Volume(g, turned.type(), turned.bytes(), "oblique"), file).ok());
  if (geometryOut) *geometryOut = g;
  if (rootOut)
    *rootOut = glm::ivec3(
        glm::round(voxelFromRas(g, rasFromVoxel(ph.volume.geometry(), glm::dvec3(glm::round(ph.rootVoxel))) + shift)));
  return file;
}

TEST(CliWorld, SeedRasGrowsTheSameSetAsTheMatchingSeed) {
  const fs::path dir = cliTestDir("seed_world_", true);
  VolumeGeometry g;
  glm::ivec3 seed;
  const fs::path file = obliquePhantom(dir, &g, &seed);
  const glm::dvec3 ras = rasFromVoxel(g, glm::dvec3(seed));
  char voxelText[64], rasText[96];
  std::snprintf(voxelText, sizeof voxelText, "%d,%d,%d", seed.x, seed.y, seed.z);
  // RAS off the voxel centre by 0.3 mm still rounds to the same voxel.
  std::snprintf(rasText, sizeof rasText, "%.4f,%.4f,%.4f", ras.x + 0.3, ras.y - 0.2, ras.z + 0.1);
  const std::string common =
      " --max-voxels 3000 --weights 1,0,1 --eligibility 0.2 --set /camera/width=48 --set /camera/height=48";
  const testing::CliRun a = runCli(dir, "grow \"" + file.string() + "\" --seed " + voxelText + " --mask \"" +
                                            (dir / "byvoxel.nii.gz").string() + "\"" + common);
  ASSERT_EQ(a.code, 0) << a.err;
  const testing::CliRun b = runCli(dir, "grow \"" + file.string() + "\" --seed-ras=" + rasText + " --mask \"" +
                                            (dir / "byras.nii.gz").string() + "\"" + common);
  ASSERT_EQ(b.code, 0) << b.err;
  auto ma = readVolume(dir / "byvoxel.nii.gz"), mb = readVolume(dir / "byras.nii.gz");
  ASSERT_TRUE(ma.ok() && mb.ok());
  int64_t grown = 0;
  for (int64_t i = 0; i < ma->geometry().voxelCount(); ++i) grown += ma->at(i) > 0;
  EXPECT_GT(grown, 100);
  EXPECT_EQ(ma->bytes(), mb->bytes());
  EXPECT_TRUE(sameGrid(ma->geometry(), g));  // the mask carries the volume's affine
  // Both flags, or a point outside the grid: exit 2 naming the flag.
  const testing::CliRun both =
      runCli(dir, "grow \"" + file.string() + "\" --seed " + voxelText + " --seed-ras=" + rasText + common);
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("--seed-ras"), std::string::npos) << both.err;
  const testing::CliRun outside = runCli(dir, "grow \"" + file.string() + "\" --seed-ras=500,0,0" + common);
  EXPECT_EQ(outside.code, 2);
  EXPECT_NE(outside.err.find("outside the volume"), std::string::npos) << outside.err;
}

TEST(CliWorld, SessionsTakeRasPositionsAndRefuseBothKeys) {
  const fs::path dir = cliTestDir("seed_world_", true);
  VolumeGeometry g;
  const fs::path file = obliquePhantom(dir, &g);
  const glm::ivec3 seed = g.dims / 2;
  const glm::dvec3 ras = rasFromVoxel(g, glm::dvec3(seed));
  const testing::CliRun base = runCli(dir, "session \"" + file.string() + "\"");
  ASSERT_EQ(base.code, 0) << base.err;
  json s = json::parse(base.out);
  s["seedlings"][0]["growth"].erase("seedVoxel");
  s["seedlings"][0]["growth"]["seedRas"] = {ras.x, ras.y, ras.z};
  s["seeds"] = json::array({{{"positionRas", {ras.x, ras.y, ras.z}}, {"radiusMm", 10}}});
  std::FILE* f = std::fopen((dir / "ras.json").c_str(), "w");
  std::fputs(s.dump(1).c_str(), f);
  std::fclose(f);
  const testing::CliRun resolved = runCli(dir, "session \"" + (dir / "ras.json").string() + "\"");
  ASSERT_EQ(resolved.code, 0) << resolved.err;
  const json out = json::parse(resolved.out);
  EXPECT_EQ(out["seedlings"][0]["growth"]["seedVoxel"], json({seed.x, seed.y, seed.z}));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(out["seeds"][0]["positionVoxel"][a].get<double>(), seed[a], 1e-3);
  s["seeds"][0]["positionVoxel"] = {1, 2, 3};
  f = std::fopen((dir / "both.json").c_str(), "w");
  std::fputs(s.dump(1).c_str(), f);
  std::fclose(f);
  const testing::CliRun both = runCli(dir, "session \"" + (dir / "both.json").string() + "\"");
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("/seeds/0/positionRas"), std::string::npos) << both.err;
}

TEST(CliWorld, NamedViewsAndLabels) {
  const fs::path dir = cliTestDir("seed_world_", true);
  const std::string flags = " --set /camera/width=64 --set /camera/height=64 --set /dataset/phantom/size=40";
  auto out = [&](const char* name) { return " -o \"" + (dir / name).string() + "\""; };
  ASSERT_EQ(runCli(dir, "render phantom --view left" + out("plain.png") + flags).code, 0);
  ASSERT_EQ(
      runCli(dir, "render phantom --set /camera/azimuthDeg=-90 --set /camera/elevationDeg=0" + out("az.png") + flags)
          .code,
      0);
  const testing::CliRun lab = runCli(dir, "render phantom --view left --labels" + out("labels.png") + flags);
  ASSERT_EQ(lab.code, 0) << lab.err;
  auto plain = readPng(dir / "plain.png"), az = readPng(dir / "az.png"), labels = readPng(dir / "labels.png");
  ASSERT_TRUE(plain.ok() && az.ok() && labels.ok());
  EXPECT_EQ(compareImages(*plain, *az).maxAbs, 0.0);      // --view left is azimuth -90
  EXPECT_GT(compareImages(*plain, *labels).maxAbs, 0.5);  // letters drawn
  const testing::CliRun bad = runCli(dir, "render phantom --view front" + out("x.png") + flags);
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("anterior"), std::string::npos) << bad.err;
}

// A fixed cut plane given in RAS (cutNormalRas, with the seed at positionRas) cuts the same
// anatomy whatever the voxel order: the phantom and its oblique, flipped copy give one image;
// the cut removes something; and the normal is resolved into the volume frame when written.
TEST(CliWorld, CutPlaneInRasCutsTheSameAnatomyInAReorderedCopy) {
  const fs::path dir = cliTestDir("seed_world_", true);
  VolumeGeometry g;
  const fs::path oblique = obliquePhantom(dir, &g);
  VesselPhantomParams p;
  p.size = 40;
  const VesselPhantom ph = makeVesselPhantom(p);
  ASSERT_TRUE(writeVolume(ph.volume, dir / "straight.nii.gz").ok());
  const glm::dvec3 shift(12.5, -30.0, 7.0);  // obliquePhantom's origin shift
  const glm::dvec3 centre = rasFromVoxel(ph.volume.geometry(), glm::dvec3(19.5));
  auto seeds = [&](glm::dvec3 ras, const char* cut) {
    char text[256];
    std::snprintf(text, sizeof text,
                  "--set '/seeds=[{\"positionRas\":[%.4f,%.4f,%.4f],\"mn\":1,\"mx\":1,\"radiusMm\":5,"
                  "\"cut\":\"%s\",\"cutNormalRas\":[0.6,-0.3,0.74]}]'",
                  ras.x, ras.y, ras.z, cut);
    return std::string(text);
  };
  const std::string view =
      " --set /camera/width=96 --set /camera/height=96 --set /camera/azimuthDeg=30 --set /camera/elevationDeg=15 ";
  auto render = [&](const fs::path& file, const std::string& extra, const char* png) {
    const testing::CliRun r =
        runCli(dir, "render \"" + file.string() + "\" -o \"" + (dir / png).string() + "\"" + view + extra);
    EXPECT_EQ(r.code, 0) << r.err;
    return readPng(dir / png);
  };
  auto a = render(dir / "straight.nii.gz", seeds(centre, "keepBehind"), "a.png");
  auto b = render(oblique, seeds(centre + shift, "keepBehind"), "b.png");
  auto whole = render(dir / "straight.nii.gz", seeds(centre, "none"), "whole.png");
  ASSERT_TRUE(a.ok() && b.ok() && whole.ok());
  const ImageDifference same = compareImages(*a, *b), cut = compareImages(*a, *whole);
  std::printf("fixed RAS cut, straight vs oblique copy: psnr %.1f dB; cut vs uncut max %.3f\n", same.psnrDb,
              cut.maxAbs);
  EXPECT_GT(same.psnrDb, 40.0);
  EXPECT_GT(cut.maxAbs, 0.2);
  // `session` resolves the RAS normal into the oblique copy's volume frame: its RAS image is the same direction.
  const testing::CliRun s = runCli(dir, "session \"" + oblique.string() + "\" " + seeds(centre + shift, "keepFront"));
  ASSERT_EQ(s.code, 0) << s.err;
  const json sd = json::parse(s.out)["seeds"][0];
  ASSERT_TRUE(sd.contains("cutNormalMm")) << sd.dump();
  EXPECT_FALSE(sd.contains("cutNormalRas"));
  const glm::vec3 mm(sd["cutNormalMm"][0].get<float>(), sd["cutNormalMm"][1].get<float>(),
                     sd["cutNormalMm"][2].get<float>());
  const glm::vec3 ras = rasFromVolumeMmDirection(g, mm), want = glm::normalize(glm::vec3(0.6f, -0.3f, 0.74f));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(ras[i], want[i], 1e-4) << i;
}

// The cache + compositor path: ch2 and a flipped, permuted copy on disk give the same PNG.
TEST(CliWorld, FlippedCopyRendersLikeTheOriginal) {
  const fs::path ch2 = resolveAlias("ch2");
  if (ch2.empty() || !fs::exists(ch2)) GTEST_SKIP() << "ch2 not installed (mricron-data)";
  const fs::path dir = cliTestDir("seed_world_", true);
  auto vol = readVolume(ch2);
  ASSERT_TRUE(vol.ok());
  const fs::path copy = dir / "PSR.nii.gz";
  ASSERT_TRUE(writeVolume(reorderedVolume(*vol, {1, 2, 0}, {true, false, false}), copy).ok());
  const std::string view =
      " --set /camera/width=96 --set /camera/height=96 --set /camera/azimuthDeg=40 "
      "--set /camera/elevationDeg=20";
  ASSERT_EQ(runCli(dir, "render ch2 -o \"" + (dir / "a.png").string() + "\"" + view).code, 0);
  const testing::CliRun r =
      runCli(dir, "render \"" + copy.string() + "\" -o \"" + (dir / "b.png").string() + "\"" + view);
  ASSERT_EQ(r.code, 0) << r.err;
  auto a = readPng(dir / "a.png"), b = readPng(dir / "b.png");
  ASSERT_TRUE(a.ok() && b.ok());
  const ImageDifference d = compareImages(*a, *b);
  std::printf("ch2 vs PSR copy (cache + compositor): psnr %.1f dB, max %.4f\n", d.psnrDb, d.maxAbs);
  EXPECT_GT(d.psnrDb, 45.0);
  EXPECT_LT(d.fractionOver, 0.01);
}

}  // namespace
}  // namespace seed
