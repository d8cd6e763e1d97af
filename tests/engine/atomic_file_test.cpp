// SPDX-License-Identifier: MIT
// The atomic writer and every engine writer on a failing disk: an injected write error, a real
// full 64 KiB tmpfs and a read-only one. Each failure keeps the earlier file, leaves no
// temporary behind and says why in errno's words.
#include "engine/base/atomic_file.h"

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "engine/io/image.h"
#include "engine/io/video_writer.h"
#include "engine/io/volume_io.h"
#include "engine/scene/session.h"
#include "engine/studies/accuracy.h"
#include "engine/studies/plot.h"
#include "engine/studies/scaling.h"
#include "engine/studies/tuning.h"
#include "tests/engine/small_disk.h"
#include "tests/test_temp_dir.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using testing::readText;
using testing::SmallDisk;
using testing::writeText;

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("seedlings_atomic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::set<std::string> namesIn(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.insert(e.path().filename().string());
  return out;
}

TEST(AtomicFile, WritesAndReplacesWithoutLeavingTemporaries) {
  const fs::path dir = freshDir("replace");
  ASSERT_TRUE(writeFileAtomic(dir / "a.txt", "first").ok());
  EXPECT_EQ(readText(dir / "a.txt"), "first");
  Result<AtomicFile> f = AtomicFile::create(dir / "a.txt");
  ASSERT_TRUE(f.ok()) << f.error().message();
  ASSERT_TRUE(f->write("sec").ok());
  ASSERT_TRUE(f->write("ond").ok());
  EXPECT_EQ(readText(dir / "a.txt"), "first");  // not yet committed: the old file is what is there
  EXPECT_EQ(namesIn(dir).size(), 2u);           // a.txt and its temporary
  ASSERT_TRUE(f->commit().ok());
  EXPECT_EQ(readText(dir / "a.txt"), "second");
  EXPECT_EQ(namesIn(dir), std::set<std::string>{"a.txt"});
}

TEST(AtomicFile, UncommittedWriteIsDiscarded) {
  const fs::path dir = freshDir("discard");
  writeText(dir / "a.txt", "earlier");
  {
    Result<AtomicFile> f = AtomicFile::create(dir / "a.txt");
    ASSERT_TRUE(f.ok());
    ASSERT_TRUE(f->write("half").ok());
  }
  EXPECT_EQ(readText(dir / "a.txt"), "earlier");
  EXPECT_EQ(namesIn(dir), std::set<std::string>{"a.txt"});
}

TEST(AtomicFile, InjectedWriteFailureKeepsTheEarlierFileAndNamesErrno) {
  const fs::path dir = freshDir("inject");
  const fs::path file = dir / "out.csv";
  writeText(file, "earlier");
  for (uint64_t before : {uint64_t(0), uint64_t(3)}) {
    detail::injectWriteFailureForTesting(ENOSPC, 1, before);
    Status st = writeFileAtomic(file, std::string(1000, 'x'));
    detail::injectWriteFailureForTesting(0);
    ASSERT_FALSE(st.ok()) << "bytes before the failure: " << before;
    EXPECT_EQ(st.error().message(), file.string() + ": no space left on device");
    EXPECT_EQ(readText(file), "earlier");
    EXPECT_EQ(namesIn(dir), std::set<std::string>{"out.csv"});
  }
  // The hook is spent: the next write goes through.
  ASSERT_TRUE(writeFileAtomic(file, "later").ok());
  EXPECT_EQ(readText(file), "later");
}

TEST(AtomicFile, AfterAFailedWriteCommitFailsToo) {
  const fs::path dir = freshDir("stream");
  writeText(dir / "g.csv", "earlier");
  Result<AtomicFile> f = AtomicFile::create(dir / "g.csv");
  ASSERT_TRUE(f.ok());
  ASSERT_TRUE(f->write("row 1\n").ok());
  detail::injectWriteFailureForTesting(EIO);
  EXPECT_FALSE(f->write("row 2\n").ok());
  detail::injectWriteFailureForTesting(0);
  EXPECT_FALSE(f->write("row 3\n").ok());
  Status st = f->commit();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().reason, "input/output error");
  EXPECT_EQ(readText(dir / "g.csv"), "earlier");
  EXPECT_EQ(namesIn(dir), std::set<std::string>{"g.csv"});
}

TEST(AtomicFile, TwoInterleavedWritersOfOneNameNeverMix) {
  const fs::path dir = freshDir("two");
  const std::string a(5000, 'a'), b(7000, 'b');
  Result<AtomicFile> fa = AtomicFile::create(dir / "x");
  Result<AtomicFile> fb = AtomicFile::create(dir / "x");
  ASSERT_TRUE(fa.ok() && fb.ok());
  for (size_t i = 0; i < 5; ++i) {
    ASSERT_TRUE(fa->write(std::string_view(a).substr(i * 1000, 1000)).ok());
    ASSERT_TRUE(fb->write(std::string_view(b).substr(i * 1400, 1400)).ok());
  }
  ASSERT_TRUE(fb->commit().ok());
  EXPECT_EQ(readText(dir / "x"), b);
  ASSERT_TRUE(fa->commit().ok());
  EXPECT_EQ(readText(dir / "x"), a);  // the last rename wins, whole
  EXPECT_EQ(namesIn(dir), std::set<std::string>{"x"});
}

// Runs `work` in a child process, which `work` ends with killSelf(): SIGKILL, as a user's
// `kill -9` or the OOM killer sends it, so no destructor runs and its temporaries stay.
void runAndKill(const std::function<void()>& work) {
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    work();
    ::_exit(3);  // work() did not reach killSelf()
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "child status " << status;
}

void killSelf() { ::kill(::getpid(), SIGKILL); }

void age(const fs::path& path, std::chrono::seconds by) {
  fs::last_write_time(path, fs::file_time_type::clock::now() - by);
}

TEST(AtomicFile, AKilledWritersTemporariesGoWithTheNextWriteOfTheirName) {
  const fs::path dir = freshDir("killed");
  writeText(dir / "a.txt", "earlier");
  runAndKill([&] {
    Result<AtomicFile> a = AtomicFile::create(dir / "a.txt");
    Result<AtomicFile> b = AtomicFile::create(dir / "b.txt");
    Result<AtomicPath> nifti = AtomicPath::reserve(dir / "m.nii.gz", ".nii.gz");
    Result<fs::path> series = reserveTemporaryDirectory(dir / "series");
    if (!a || !b || !nifti || !series || !a->write("half of the new").ok()) return;
    std::ofstream(*series / "IM0001.dcm") << "slice";
    killSelf();  // mid-write: a's temporary is open
  });
  EXPECT_EQ(readText(dir / "a.txt"), "earlier") << "a killed writer never touches the target";
  std::set<std::string> left = namesIn(dir);
  ASSERT_EQ(left.size(), 5u);  // a.txt and the four temporaries
  for (const std::string& name : left) age(dir / name, std::chrono::hours(1));
  // Not a killed writer's: a live writer's (the parent of this test), a fresh one of a dead PID,
  // and names that only look alike.
  const std::string live = "a.txt.tmp." + std::to_string(::getppid()) + ".0badcafe";
  std::string young;
  runAndKill([&] {
    Result<AtomicFile> a = AtomicFile::create(dir / "a.txt");
    if (a) killSelf();
  });
  for (const std::string& name : namesIn(dir))
    if (!left.count(name)) young = name;
  ASSERT_FALSE(young.empty());
  for (const std::string& name : {live, std::string("a.txt.tmp.1.nothex00"), std::string("a.txt.tmp.txt"),
                                  std::string("a.txt.tmp.77.0badcafe~")}) {
    writeText(dir / name, "not stale");
    age(dir / name, std::chrono::hours(1));
  }
  const std::set<std::string> kept = {live, young, "a.txt.tmp.1.nothex00", "a.txt.tmp.txt", "a.txt.tmp.77.0badcafe~"};

  ASSERT_TRUE(writeFileAtomic(dir / "a.txt", "new").ok());
  EXPECT_EQ(readText(dir / "a.txt"), "new");
  ASSERT_TRUE(AtomicPath::reserve(dir / "m.nii.gz", ".nii.gz").ok());  // gone again with its object
  Result<fs::path> series = reserveTemporaryDirectory(dir / "series");
  ASSERT_TRUE(series.ok());
  fs::remove(*series);
  std::set<std::string> expected = kept;
  expected.insert("a.txt");
  for (const std::string& name : left)
    if (name.rfind("b.txt", 0) == 0) expected.insert(name);  // b.txt was not written again
  EXPECT_EQ(namesIn(dir), expected);
  ASSERT_TRUE(writeFileAtomic(dir / "b.txt", "b").ok());
  expected.erase(std::find_if(expected.begin(), expected.end(), [](auto& n) { return n.rfind("b.txt.", 0) == 0; }));
  expected.insert("b.txt");
  EXPECT_EQ(namesIn(dir), expected) << "b.txt's own write removes its temporary from the listing";
}

TEST(AtomicFile, MissingFolderNamesTheFile) {
  const fs::path file = freshDir("missing") / "no" / "such" / "x.png";
  Status st = writeFileAtomic(file, "x");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), file.string() + ": no such file or directory");
}

TEST(AtomicFile, ReadOnlyFolderKeepsTheEarlierFile) {
  SmallDisk disk("ro");
  fs::path dir;
  std::string expected;
  if (disk.ok()) {  // root: a read-only mount (root ignores permission bits)
    writeText(disk.dir() / "s.json", "earlier");
    ASSERT_TRUE(disk.makeReadOnly());
    dir = disk.dir();
    expected = "read-only file system";
  } else {
    dir = freshDir("ro");
    writeText(dir / "s.json", "earlier");
    ASSERT_EQ(::chmod(dir.c_str(), 0555), 0);
    expected = "permission denied";
  }
  Status st = writeFileAtomic(dir / "s.json", "later");
  if (!disk.ok()) ::chmod(dir.c_str(), 0755);
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), (dir / "s.json").string() + ": " + expected);
  EXPECT_EQ(readText(dir / "s.json"), "earlier");
  // A library writer reports the same cause.
  Result<AtomicPath> p = AtomicPath::reserve(dir / "m.nii.gz", ".nii.gz");
  ASSERT_FALSE(p.ok());
  EXPECT_EQ(p.error().reason, expected);
}

// A 48^3 volume of random bytes: incompressible, bigger than the whole 64 KiB disk.
Volume noiseVolume() {
  VolumeGeometry g;
  g.dims = {48, 48, 48};
  std::mt19937 rng(7);
  std::vector<uint8_t> bytes(size_t(g.voxelCount()));
  for (uint8_t& b : bytes) b = uint8_t(rng());
  return Volume(g, ScalarType::U8, std::move(bytes), "noise");
}

Image noiseImage(int size) {
  Image img(size, size);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(0, 1);
  for (glm::vec4& p : img.pixels) p = glm::vec4(u(rng), u(rng), u(rng), 1);
  return img;
}

struct Writer {
  std::string target;
  std::function<Status(const fs::path&)> write;
};

std::vector<Writer> everyWriter() {
  const auto volume = std::make_shared<const Volume>(noiseVolume());
  std::vector<Writer> w;
  w.push_back({"image.png", [](const fs::path& f) { return writePng(noiseImage(96), f); }});
  for (const char* ext : {".nii", ".nii.gz", ".nrrd", ".mha", ".den"})
    w.push_back({std::string("mask") + ext, [volume](const fs::path& f) { return writeVolume(*volume, f); }});
  w.push_back({"session.json", [](const fs::path& f) { return saveSession(Session{}, f); }});
  w.push_back({"plot.png", [](const fs::path& f) {
                 LinePlot plot;
                 plot.title = "t";
                 plot.series.push_back({"s", {{0, 0}, {1, 1}, {2, 4}}});
                 return writeLinePlot(plot, f);
               }});
  w.push_back({"video.mp4", [](const fs::path& f) -> Status {
                 Result<VideoWriter> v = VideoWriter::open(f, 96, 96, 30.0);
                 if (!v) return v.error();
                 for (int i = 0; i < 10; ++i)
                   if (Status st = v->write(noiseImage(96)); !st) return st;
                 return v->finish();
               }});
  return w;
}

TEST(AtomicFile, EveryWriterOnAFullDiskKeepsTheEarlierFileAndSaysSo) {
  for (const Writer& w : everyWriter()) {
    SCOPED_TRACE(w.target);
    SmallDisk disk("full");
    if (!disk.ok()) GTEST_SKIP() << disk.why();
    const fs::path file = disk.dir() / w.target;
    writeText(file, "earlier");
    disk.fill();
    Status st = w.write(file);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().message(), file.string() + ": no space left on device");
    EXPECT_EQ(readText(file), "earlier");
    EXPECT_EQ(disk.names(), std::set<std::string>{w.target});
  }
}

TEST(AtomicFile, EveryWriterOnAReadOnlyDiskKeepsTheEarlierFile) {
  for (const Writer& w : everyWriter()) {
    SCOPED_TRACE(w.target);
    SmallDisk disk("rofull");
    if (!disk.ok()) GTEST_SKIP() << disk.why();
    const fs::path file = disk.dir() / w.target;
    writeText(file, "earlier");
    ASSERT_TRUE(disk.makeReadOnly());
    Status st = w.write(file);
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().message(), file.string() + ": read-only file system");
    EXPECT_EQ(readText(file), "earlier");
  }
}

TEST(AtomicFile, WritersStillWriteWhenThereIsRoom) {
  // The same writers on a roomy folder: the check above is not passing because nothing works.
  const fs::path dir = freshDir("roomy");
  for (const Writer& w : everyWriter()) {
    SCOPED_TRACE(w.target);
    Status st = w.write(dir / w.target);
    ASSERT_TRUE(st.ok()) << st.error().message();
    EXPECT_GT(fs::file_size(dir / w.target), 0u);
  }
  EXPECT_EQ(namesIn(dir).size(), everyWriter().size());
}

// A recording stopped before its first frame says so and keeps the earlier file and no temporary.
TEST(AtomicFile, AVideoWithNoFrameSaysNothingWasRecorded) {
  const fs::path dir = testing::testTempDir("video_no_frame");
  const fs::path file = dir / "g.mp4";
  { std::ofstream(file) << "earlier"; }
  Result<VideoWriter> v = VideoWriter::open(file, 32, 32, 30.0);
  ASSERT_TRUE(v.ok()) << v.error().message();
  const Status st = v->finish();
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().file, file.string());
  EXPECT_NE(st.error().reason.find("nothing recorded"), std::string::npos) << st.error().message();
  v = Result<VideoWriter>(Error{"", "", "closed"});  // the writer goes, with its temporary
  std::ifstream in(file);
  std::string kept;
  std::getline(in, kept);
  EXPECT_EQ(kept, "earlier");
  int entries = 0;
  for (const auto& e : fs::directory_iterator(dir)) entries += e.path() != file;
  EXPECT_EQ(entries, 0) << "a temporary was left";
  fs::remove_all(dir);
}

TEST(AtomicFile, DicomSeriesOnAFullDiskLeavesNothing) {
  SmallDisk disk("dicom", 256);
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  disk.fill();
  Status st = writeVolume(noiseVolume(), disk.dir() / "m.dcmdir");
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().message(), (disk.dir() / "m.dcmdir").string() + ": no space left on device");
  EXPECT_TRUE(disk.names().empty());
}

TEST(AtomicFile, ReportFoldersOnAFullDisk) {
  // The study writers (tune, accuracy, scaling) fill a folder with several files.
  const std::vector<std::pair<std::string, std::function<Status(const fs::path&)>>> writers = {
      {"results.csv", [](const fs::path& d) { return writeTuneResults(std::vector<TuneRow>(3), d); }},
      {"accuracy.md", [](const fs::path& d) { return writeAccuracyReport(AccuracyReport{}, d); }},
      {"scaling.md", [](const fs::path& d) { return writeScalingReport(ScalingReport{}, d); }}};
  for (const auto& [name, write] : writers) {
    SCOPED_TRACE(name);
    SmallDisk disk("report");
    if (!disk.ok()) GTEST_SKIP() << disk.why();
    writeText(disk.dir() / name, "earlier");
    disk.fill();
    Status st = write(disk.dir());
    ASSERT_FALSE(st.ok());
    EXPECT_EQ(st.error().reason, "no space left on device");
    EXPECT_EQ(readText(disk.dir() / name), "earlier");
    EXPECT_EQ(disk.names(), std::set<std::string>{name});
  }
}

}  // namespace
}  // namespace seed
