// SPDX-License-Identifier: MIT
// seedlings-cli on a full disk (a 64 KiB tmpfs, root only), under `ulimit -v`, killed in the
// middle of a recording, and two processes writing the same output name at once.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "tests/app/cli_test_util.h"
#include "tests/engine/small_disk.h"

namespace seed {
namespace {

namespace fs = std::filesystem;
using testing::CliRun;
using testing::SmallDisk;

const std::string kPhantom = std::string(SEEDLINGS_SOURCE_DIR) + "/assets/sessions/phantom.json";
// 32x32 pixels of a 48^3 phantom: each run takes well under a second.
// The shipped phantom session seeds the 128^3 phantom's root; (20, 21, 5) is the 48^3 one's.
const std::string kSmall =
    " --set /camera/width=32 --set /camera/height=32 --set /dataset/phantom/size=48 --set "
    "/seedlings/0/growth/seedVoxel=[20,21,5]";

fs::path testDir() { return testing::cliTestDir("seedlings_cli_robust_", true); }

bool contains(const std::string& text, const std::string& words) { return text.find(words) != std::string::npos; }

struct Output {
  std::string flag, name;
};

TEST(CliWrites, EveryGrowAndRenderOutputOnAFullDiskExitsTwoAndKeepsTheEarlierFile) {
  const fs::path dir = testDir();
  for (const Output& o :
       {Output{"grow --mask", "m.nii.gz"}, Output{"grow --csv", "g.csv"}, Output{"grow --video", "g.mp4"},
        Output{"render -o", "x.png"}, Output{"session -o", "t.json"}}) {
    SCOPED_TRACE(o.flag);
    SmallDisk disk("cli");
    if (!disk.ok()) GTEST_SKIP() << disk.why();
    const fs::path file = disk.dir() / o.name;
    testing::writeText(file, "earlier");
    disk.fill();
    const std::string command = o.flag.substr(0, o.flag.find(' '));
    const std::string flag = o.flag.substr(o.flag.find(' ') + 1);
    const CliRun r = testing::runCli(dir, command + " phantom" + kSmall + " " + flag + " \"" + file.string() + "\"");
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(contains(r.err, file.string() + ": no space left on device")) << r.err;
    EXPECT_EQ(testing::readText(file), "earlier");
    EXPECT_EQ(disk.names(), std::set<std::string>{o.name});  // no temporary left behind
  }
}

TEST(CliWrites, ReadOnlyFolderExitsTwoAndSaysSo) {
  const fs::path dir = testDir();
  SmallDisk disk("cliro");
  if (!disk.ok()) GTEST_SKIP() << disk.why();
  testing::writeText(disk.dir() / "x.png", "earlier");
  ASSERT_TRUE(disk.makeReadOnly());
  const CliRun r = testing::runCli(dir, "render phantom" + kSmall + " -o \"" + (disk.dir() / "x.png").string() + "\"");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, (disk.dir() / "x.png").string() + ": read-only file system")) << r.err;
  EXPECT_EQ(testing::readText(disk.dir() / "x.png"), "earlier");
}

TEST(CliWrites, TwoProcessesWritingOneNameNeverMix) {
  // A composite and a MIP render race for one PNG, and two grows of different lengths for one
  // mask, five times each: both processes finish and the file is one of the two whole outputs.
  // (Not the CSV: its timing columns differ from run to run.)
  const fs::path dir = testDir();
  struct Race {
    std::string name, a, b;
  };
  const std::string cli = std::string("\"") + SEEDLINGS_CLI + "\" ";
  const std::string session = "phantom" + kSmall;
  for (const Race& race : {Race{"x.png", "render " + session, "render " + session + " --mip"},
                           Race{"m.nii", "grow " + session + " --steps 200", "grow " + session + " --steps 400"}}) {
    SCOPED_TRACE(race.name);
    const std::string flag = race.name == "x.png" ? " -o " : " --mask ";
    ASSERT_EQ(testing::runCli(dir, race.a + flag + "\"" + (dir / ("a_" + race.name)).string() + "\"").code, 0);
    ASSERT_EQ(testing::runCli(dir, race.b + flag + "\"" + (dir / ("b_" + race.name)).string() + "\"").code, 0);
    const std::string a = testing::readText(dir / ("a_" + race.name)), b = testing::readText(dir / ("b_" + race.name));
    ASSERT_NE(a, b);
    const fs::path target = dir / race.name;
    for (int round = 0; round < 5; ++round) {
      const std::string both = "(" + cli + race.a + flag + "\"" + target.string() + "\" >/dev/null 2>\"" +
                               (dir / "err_a").string() + "\"; echo $? > \"" + (dir / "rc_a").string() + "\") & (" +
                               cli + race.b + flag + "\"" + target.string() + "\" >/dev/null 2>\"" +
                               (dir / "err_b").string() + "\"; echo $? > \"" + (dir / "rc_b").string() + "\") & wait";
      ASSERT_EQ(std::system(("bash -c '" + both + "'").c_str()), 0);
      EXPECT_EQ(testing::slurp(dir / "rc_a"), "0\n") << testing::slurp(dir / "err_a");
      EXPECT_EQ(testing::slurp(dir / "rc_b"), "0\n") << testing::slurp(dir / "err_b");
      const std::string got = testing::readText(target);
      EXPECT_TRUE(got == a || got == b) << "round " << round << ": " << got.size() << " bytes, a mix";
    }
    for (const auto& e : fs::directory_iterator(dir))
      EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos) << e.path();
  }
}

// The `.tmp.` names in `dir`.
std::set<std::string> temporariesIn(const fs::path& dir) {
  std::set<std::string> out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) out.insert(e.path().filename().string());
  return out;
}

TEST(CliWrites, AKilledRecordingKeepsTheEarlierVideoAndTheNextOneClearsItsTemporary) {
  // `kill -9` in the middle of `grow --video`: the earlier g.mp4 is kept byte for byte and only
  // the recording's temporary is left; once it is old (15 min, aged here) and its PID gone, the
  // next recording of g.mp4 removes it and leaves a good video.
  const fs::path dir = testDir();
  const fs::path video = dir / "g.mp4";
  testing::writeText(video, "earlier");
  const std::string args = "grow phantom" + testing::smallPhantomFlags(128, 128, 96) + " --steps 1000000 --video \"" +
                           video.string() + "\" >/dev/null 2>&1";
  const pid_t cli = ::fork();
  ASSERT_GE(cli, 0);
  if (cli == 0) {
    ::execl("/bin/sh", "sh", "-c", ("exec \"" + std::string(SEEDLINGS_CLI) + "\" " + args).c_str(), nullptr);
    ::_exit(127);
  }
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool recording = false;
  while (!recording && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    for (const std::string& name : temporariesIn(dir)) recording |= fs::file_size(dir / name) > 0;
  }
  ::kill(cli, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(cli, &status, 0), cli);
  ASSERT_TRUE(recording) << "no frame was written in 120 s";
  ASSERT_TRUE(WIFSIGNALED(status)) << "the recording ended before the kill: " << status;
  EXPECT_EQ(testing::readText(video), "earlier");
  const std::set<std::string> left = temporariesIn(dir);
  ASSERT_EQ(left.size(), 1u);
  EXPECT_EQ(left.begin()->rfind("g.tmp." + std::to_string(cli) + ".", 0), 0u) << *left.begin();
  fs::last_write_time(dir / *left.begin(), fs::file_time_type::clock::now() - std::chrono::hours(1));
  const CliRun again = testing::runCli(dir, "grow phantom" + kSmall + " --steps 50 --video \"" + video.string() + "\"");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_NE(testing::readText(video), "earlier");
  EXPECT_EQ(temporariesIn(dir), std::set<std::string>{});
}

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;  // the sanitizers reserve terabytes of shadow address space
#else
constexpr bool kSanitized = false;
#endif

// Runs the CLI with the address space limited to `kib` KiB, as `ulimit -v` does.
CliRun runLimited(const fs::path& dir, unsigned kib, const std::string& args) {
  const std::string cmd = "bash -c 'ulimit -v " + std::to_string(kib) + "; exec \"" + SEEDLINGS_CLI + "\" " + args +
                          "' >\"" + (dir / "stdout").string() + "\" 2>\"" + (dir / "stderr").string() + "\"";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = testing::slurp(dir / "stdout");
  r.err = testing::slurp(dir / "stderr");
  return r;
}

TEST(CliMemory, RenderAndGrowUnderUlimitNameTheStageAndExitTwo) {
  if (kSanitized) GTEST_SKIP() << "ulimit -v cannot apply to a sanitizer build (shadow memory)";
  const fs::path dir = testDir();
  // A 200^3 phantom loads in 400 MB. Its sampler holds nothing per voxel (it read 128 MB of floats
  // and gradients before), so it renders; growing also needs the vesselness field (4 B/voxel,
  // 32 MB, and the filter's scratch), which does not fit beside the phantom's own buffers.
  const std::string big = "phantom --set /dataset/phantom/size=200 --set /camera/width=64 --set /camera/height=64";
  const CliRun rendered = runLimited(dir, 400000, "render " + big + " -o \"" + (dir / "x.png").string() + "\"");
  EXPECT_EQ(rendered.code, 0) << rendered.err;
  const std::string args = "grow " + big + " --mask \"" + (dir / "m.nii.gz").string() + "\"";
  SCOPED_TRACE(args);
  const CliRun r = runLimited(dir, 400000, args);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(contains(r.err, "out of memory")) << r.err;
  EXPECT_TRUE(contains(r.err, "memory budget of 4096 MiB")) << r.err;
  EXPECT_FALSE(contains(r.err, "terminate called")) << r.err;
  EXPECT_FALSE(contains(r.err, "internal error")) << r.err;
  // The stage is the field between the file and the reason.
  EXPECT_TRUE(contains(r.err, "phantom: vesselness: out of memory")) << r.err;
}

TEST(CliMemory, ShippedSessionsUnderUlimit) {
  // The two commands: grow phantom.json --mask and render ch2.json at 400 MB.
  if (kSanitized) GTEST_SKIP() << "ulimit -v cannot apply to a sanitizer build (shadow memory)";
  const fs::path dir = testDir();
  const std::string ch2 = std::string(SEEDLINGS_SOURCE_DIR) + "/assets/sessions/ch2.json";
  for (const std::string& args : {"grow \"" + kPhantom + "\" --mask \"" + (dir / "m.nii.gz").string() + "\"",
                                  "render \"" + ch2 + "\" -o \"" + (dir / "x.png").string() + "\""}) {
    SCOPED_TRACE(args);
    const CliRun r = runLimited(dir, 400000, args);
    EXPECT_TRUE(r.code == 0 || r.code == 2) << r.err;
    if (r.code == 2) {
      EXPECT_TRUE(contains(r.err, "out of memory")) << r.err;
    }
    EXPECT_FALSE(contains(r.err, "terminate called")) << r.err;
  }
}

}  // namespace
}  // namespace seed
