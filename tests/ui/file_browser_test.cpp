// SPDX-License-Identifier: MIT
// The file browser's directory model (no ImGui) and its dialog in the headless frame loop.
#include "ui/file_browser.h"

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <imgui.h>

#include "tests/ui/headless.h"

namespace seed::ui {
namespace {

namespace fs = std::filesystem;

class Folder {
 public:
  explicit Folder(const std::string& name)
      : dir_(fs::temp_directory_path() / ("seedlings_browser_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  ~Folder() {
    std::error_code ec;
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add, ec);
    fs::remove_all(dir_, ec);
  }
  const fs::path& path() const { return dir_; }
  void file(const std::string& name, size_t bytes = 1) const { std::ofstream(dir_ / name) << std::string(bytes, 'x'); }
  void folder(const std::string& name) const { fs::create_directories(dir_ / name); }

 private:
  fs::path dir_;
};

std::vector<std::string> names(const FileBrowserState& s) {
  std::vector<std::string> out;
  for (const FileEntry& e : s.entries) out.push_back(e.name + (e.folder ? "/" : ""));
  return out;
}

TEST(FileBrowser, ListsFoldersAndTheFormatsWeRead) {
  Folder f("list");
  f.file("ch2.nii.gz");
  f.file("b.nrrd");
  f.file("s.json");
  f.file("notes.txt");
  f.file("render.png");
  f.file(".hidden.nii");
  f.folder("dicom");
  f.folder("Atlas");
  FileBrowserState s;
  ASSERT_TRUE(browseTo(s, f.path()));
  EXPECT_EQ(s.dir, f.path());
  EXPECT_EQ(names(s), (std::vector<std::string>{"Atlas/", "dicom/", "b.nrrd", "ch2.nii.gz", "s.json"}))
      << "folders first, names case-insensitively, text and images filtered out, hidden files hidden";
  s.filter = FileFilter::Sessions;
  refresh(s);
  EXPECT_EQ(names(s), (std::vector<std::string>{"Atlas/", "dicom/", "s.json"}));
  s.filter = FileFilter::Images;
  refresh(s);
  EXPECT_EQ(names(s), (std::vector<std::string>{"Atlas/", "dicom/", "render.png"}));
  s.filter = FileFilter::All;
  s.showHidden = true;
  refresh(s);
  EXPECT_EQ(s.entries.size(), 8u);
  EXPECT_EQ(s.entries[2].name, ".hidden.nii");
}

TEST(FileBrowser, SortsBySizeAndNameEitherWay) {
  Folder f("sort");
  f.file("a.nii", 30);
  f.file("B.nii", 10);
  f.file("c.nii", 20);
  f.folder("z");
  FileBrowserState s;
  s.sortBy = SortBy::Size;
  ASSERT_TRUE(browseTo(s, f.path()));
  EXPECT_EQ(names(s), (std::vector<std::string>{"z/", "B.nii", "c.nii", "a.nii"}));
  EXPECT_EQ(s.entries[1].sizeBytes, 10u);
  s.ascending = false;
  refresh(s);
  EXPECT_EQ(names(s), (std::vector<std::string>{"z/", "a.nii", "c.nii", "B.nii"})) << "folders stay first";
  s.sortBy = SortBy::Name;
  refresh(s);
  EXPECT_EQ(names(s), (std::vector<std::string>{"z/", "c.nii", "B.nii", "a.nii"}));
}

TEST(FileBrowser, ParentHomeAndTypedPaths) {
  Folder f("nav");
  f.folder("sub/deeper");
  f.file("sub/v.mha");
  FileBrowserState s;
  ASSERT_TRUE(browseTo(s, f.path() / "sub" / "deeper"));
  ASSERT_TRUE(goParent(s));
  EXPECT_EQ(s.dir, f.path() / "sub");
  ASSERT_GE(s.selected, 0);
  EXPECT_EQ(s.entries[size_t(s.selected)].name, "deeper") << "the folder we came from stays selected";
  EXPECT_EQ(submitPath(s, "deeper"), BrowserAction::None) << "a typed folder is entered";
  EXPECT_EQ(s.dir, f.path() / "sub" / "deeper");
  EXPECT_EQ(submitPath(s, "../v.mha"), BrowserAction::Chosen);
  EXPECT_EQ(s.chosen, f.path() / "sub" / "v.mha");
  EXPECT_EQ(submitPath(s, "missing.nii"), BrowserAction::None);
  EXPECT_NE(s.error.find("no such file"), std::string::npos) << s.error;
  const std::string home = std::getenv("HOME") ? std::getenv("HOME") : "";
  ::setenv("HOME", (f.path() / "sub").c_str(), 1);
  EXPECT_TRUE(goHome(s));
  EXPECT_EQ(s.dir, f.path() / "sub");
  ::setenv("HOME", home.c_str(), 1);
  ASSERT_TRUE(browseTo(s, "/"));
  EXPECT_FALSE(goParent(s)) << "the root has no parent";
  EXPECT_EQ(s.dir, fs::path("/"));
}

TEST(FileBrowser, ActivatingEntersFoldersAndChoosesFiles) {
  Folder f("activate");
  f.folder("series");
  f.file("s.json");
  {
    std::ofstream dcm(f.path() / "series" / "IM1", std::ios::binary);
    dcm << std::string(128, '\0') << "DICM";
  }
  FileBrowserState s;
  ASSERT_TRUE(browseTo(s, f.path()));
  ASSERT_EQ(names(s), (std::vector<std::string>{"series/", "s.json"}));
  select(s, 0);
  EXPECT_TRUE(s.dicomHere) << "the selected folder holds a DICOM file";
  EXPECT_EQ(chooseFolder(s), BrowserAction::Chosen);
  EXPECT_EQ(s.chosen, f.path() / "series");
  EXPECT_EQ(activate(s, 1), BrowserAction::Chosen);
  EXPECT_EQ(s.chosen, f.path() / "s.json");
  EXPECT_EQ(activate(s, 0), BrowserAction::None);
  EXPECT_EQ(s.dir, f.path() / "series");
  EXPECT_TRUE(names(s).empty()) << "IM1 has no extension: not listed, but the folder opens as DICOM";
  EXPECT_TRUE(s.dicomHere);
}

TEST(FileBrowser, SaveModeAsksBeforeOverwriting) {
  Folder f("save");
  f.file("old.json");
  FileBrowserState s;
  openFileBrowser(s, BrowserMode::Save, "Save", {FileFilter::Sessions}, f.path(), "new", ".json");
  EXPECT_TRUE(s.openRequested);
  EXPECT_EQ(submitPath(s, s.nameField), BrowserAction::Chosen) << "a new name is chosen at once";
  EXPECT_EQ(s.chosen, f.path() / "new.json") << "the extension is added";
  select(s, 0);
  EXPECT_EQ(s.nameField, "old.json") << "a click on a file takes its name";
  EXPECT_EQ(submitPath(s, s.nameField), BrowserAction::None);
  EXPECT_TRUE(s.confirmOverwrite);
  EXPECT_EQ(confirmOverwrite(s, false), BrowserAction::None);
  EXPECT_EQ(submitPath(s, "old.json"), BrowserAction::None);
  EXPECT_EQ(confirmOverwrite(s, true), BrowserAction::Chosen);
  EXPECT_EQ(s.chosen, f.path() / "old.json");
  EXPECT_EQ(submitPath(s, "nowhere/x.json"), BrowserAction::None);
  EXPECT_NE(s.error.find("no such folder"), std::string::npos) << s.error;
}

TEST(FileBrowser, HostileNamesAreListedAndShownSafely) {
  Folder f("hostile");
  const std::vector<std::string> hostile = {
      "a##b.nii",      "100%s.nii",      "new\nline.nii", "bad\xff\xfe.nii",
      "tab\there.nii", "  spaces  .nii", "-rf.nii",       "\xc3\xa9t\xc3\xa9.nii"};
  for (const std::string& n : hostile) f.file(n);
  FileBrowserState s;
  ASSERT_TRUE(browseTo(s, f.path()));
  EXPECT_EQ(s.entries.size(), hostile.size());
  for (const FileEntry& e : s.entries) {
    EXPECT_TRUE(fs::exists(s.dir / e.name)) << "names are kept as the bytes on disk";
    const std::string shown = displayName(e.name);
    EXPECT_EQ(shown.find("##"), std::string::npos) << shown;
    for (char c : shown) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << shown;
  }
  EXPECT_EQ(displayName("bad\xff\xfe.nii"), "bad??.nii");
  EXPECT_EQ(displayName("new\nline"), "new?line");
  EXPECT_EQ(displayName("a##b"), "a# #b");
  EXPECT_EQ(displayName("\xc3\xa9t\xc3\xa9"), "\xc3\xa9t\xc3\xa9") << "valid UTF-8 kept";
  EXPECT_EQ(displayName("\xe0\x80\x80"), "???") << "an overlong encoding is not valid";
}

TEST(FileBrowser, AnUnreadableFolderSaysWhyAndKeepsTheListing) {
  Folder f("unreadable");
  f.folder("locked");
  f.file("keep.nii");
  FileBrowserState s;
  s.filter = FileFilter::All;  // "loop" has no extension
  ASSERT_TRUE(browseTo(s, f.path()));
  std::vector<std::string> before = names(s);
  std::string error;
  EXPECT_TRUE(listFolder(f.path() / "missing", FileFilter::All, false, error).empty());
  EXPECT_NE(error.find("missing"), std::string::npos);
  EXPECT_FALSE(browseTo(s, f.path() / "missing"));
  EXPECT_EQ(s.dir, f.path());
  EXPECT_EQ(names(s), before);
  EXPECT_NE(s.error.find("cannot list"), std::string::npos) << s.error;
  // A link loop and a dangling link: listed as unreadable, and the loop cannot be entered (root too).
  fs::create_symlink("loop", f.path() / "loop");
  fs::create_symlink("nowhere.nii", f.path() / "dangling.nii");
  ASSERT_TRUE(browseTo(s, f.path()));
  int unreadable = 0;
  for (const FileEntry& e : s.entries) unreadable += e.unreadable;
  EXPECT_EQ(unreadable, 2) << "loop and dangling.nii";
  for (int i = 0; i < int(s.entries.size()); ++i)
    if (s.entries[size_t(i)].name == "dangling.nii") {
      EXPECT_EQ(activate(s, i), BrowserAction::None) << "an unreadable file is not chosen";
      EXPECT_NE(s.error.find("cannot be read"), std::string::npos) << s.error;
    }
  EXPECT_FALSE(browseTo(s, f.path() / "loop"));
  EXPECT_NE(s.error.find("symbolic links"), std::string::npos) << s.error;
  EXPECT_EQ(s.dir, f.path());
  EXPECT_FALSE(browseTo(s, f.path() / "keep.nii")) << "a file is not a folder";
  EXPECT_NE(s.error.find("Not a directory"), std::string::npos) << s.error;
  EXPECT_EQ(names(s).size(), before.size() + 2);
  fs::permissions(f.path() / "locked", fs::perms::none);
  if (::geteuid() == 0) GTEST_SKIP() << "root reads any folder: the permission case needs a normal user";
  EXPECT_FALSE(browseTo(s, f.path() / "locked"));
  EXPECT_NE(s.error.find("ermission denied"), std::string::npos) << s.error;
  EXPECT_EQ(s.dir, f.path());
}

TEST(FileBrowser, ARootKeepsTheBrowserInside) {
  Folder f("root");
  f.folder("in");
  FileBrowserState s;
  s.root = f.path();
  ASSERT_TRUE(browseTo(s, f.path() / "in"));
  EXPECT_TRUE(goParent(s));
  EXPECT_FALSE(goParent(s)) << "above the root";
  EXPECT_EQ(s.dir, f.path());
  EXPECT_EQ(submitPath(s, "/"), BrowserAction::None);
  EXPECT_EQ(s.dir, f.path());
  EXPECT_NE(s.error.find("outside"), std::string::npos);
}

// The dialog, drawn headless: a click on a row selects it, a double click opens it, keys move.
class FileBrowserDialog : public Headless {};

TEST_F(FileBrowserDialog, ClicksAndKeysDriveTheModel) {
  Folder f("dialog");
  f.file("a.nii");
  f.file("b.nii");
  f.folder("sub");
  FileBrowserState s;
  openFileBrowser(s, BrowserMode::Open, "Open", {FileFilter::Openable}, f.path());
  BrowserAction got = BrowserAction::None;
  auto draw = [&] {
    const BrowserAction a = drawFileBrowser("files", s);
    if (a != BrowserAction::None) got = a;
    return a != BrowserAction::None;
  };
  ImGuiIO& io = ImGui::GetIO();
  io.KeyMap[ImGuiKey_DownArrow] = 1;
  io.KeyMap[ImGuiKey_UpArrow] = 2;
  io.KeyMap[ImGuiKey_Enter] = 3;
  io.KeyMap[ImGuiKey_Escape] = 4;
  mouse(ImVec2(-10, -10), false);
  frame(draw);
  frame(draw);
  ASSERT_TRUE(s.isOpen);
  const ImVec2 row = centre(item("b.nii##row"));
  mouse(row, false);
  frame(draw);
  mouse(row, true);
  frame(draw);
  mouse(row, false);
  frame(draw);
  ASSERT_GE(s.selected, 0);
  EXPECT_EQ(s.entries[size_t(s.selected)].name, "b.nii");
  io.KeysDown[2] = true;  // Up: a.nii
  frame(draw);
  io.KeysDown[2] = false;
  frame(draw);
  EXPECT_EQ(s.entries[size_t(s.selected)].name, "a.nii");
  io.KeysDown[3] = true;  // Enter opens it
  frame(draw);
  io.KeysDown[3] = false;
  EXPECT_EQ(got, BrowserAction::Chosen);
  EXPECT_EQ(s.chosen, f.path() / "a.nii");
  frame(draw);
  EXPECT_FALSE(s.isOpen);
}

}  // namespace
}  // namespace seed::ui
