// SPDX-License-Identifier: MIT
#pragma once
// A file browser of our own (Debian has no ImGui one): a directory model (listing, filters,
// sorting, parent, home, typed paths; no ImGui, testable headless) and a modal dialog drawing it,
// in Open mode (a file, or a folder as a DICOM series) or Save mode (a name, overwrite asked).
// Names are kept as the bytes on disk; only their display is cleaned (control bytes and invalid
// UTF-8 shown as '?'). GUI thread only; listing a folder is one directory scan.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace seed::ui {

// What a listing shows besides folders (which always show).
enum class FileFilter { Openable, Volumes, Sessions, Masks, Images, All };
const char* fileFilterName(FileFilter filter);  // "volumes and sessions", ..., "all files"
bool passesFilter(const std::string& name, FileFilter filter);

enum class SortBy { Name, Size, Modified };

struct FileEntry {
  std::string name;  // the file name on disk (any bytes but '/' and NUL)
  bool folder = false;
  bool unreadable = false;  // its type or size could not be read (a dangling link, no permission)
  uint64_t sizeBytes = 0;   // 0 for folders
  int64_t modifiedS = 0;    // seconds since the epoch, 0 when unknown
  bool operator==(const FileEntry&) const = default;
};

// The entries of `dir` that pass `filter` (folders always; names starting with '.' only with
// showHidden), unsorted; `error` set (and nothing listed) when the folder cannot be read.
std::vector<FileEntry> listFolder(const std::filesystem::path& dir, FileFilter filter, bool showHidden,
                                  std::string& error);
// Folders first, then by `by` (ties by name), ascending or not. Names compare case-insensitively.
void sortEntries(std::vector<FileEntry>& entries, SortBy by, bool ascending);
// `name` as shown: control bytes, invalid UTF-8 and "##" (ImGui's ID marker) made visible.
std::string displayName(const std::string& name);
std::string sizeText(uint64_t bytes);       // "812 B", "4.1 KB", "2.3 MB"
std::string modifiedText(int64_t seconds);  // local "2026-12-20 10:41", empty for 0

enum class BrowserMode { Open, Save };
enum class BrowserAction { None, Chosen, Cancelled };

struct FileBrowserState {
  BrowserMode mode = BrowserMode::Open;
  std::string title = "Open";
  std::vector<FileFilter> filters{FileFilter::Openable};  // offered; the first is the default
  std::string extension;                                  // Save: appended to a typed name with no extension (".json")
  std::filesystem::path dir;
  std::vector<FileEntry> entries;  // the listing of dir, filtered and sorted
  FileFilter filter = FileFilter::Openable;
  SortBy sortBy = SortBy::Name;
  bool ascending = true, showHidden = false;
  int selected = -1;       // index into entries
  std::string pathField;   // the folder field (Enter goes there, or opens a typed file)
  std::string nameField;   // Save: the file name
  std::string error;       // why the last step failed; the listing stays as it was
  bool dicomHere = false;  // the selected folder (or dir, when none) looks like a DICOM series
  bool confirmOverwrite = false;
  bool scrollToSelected = false;  // a key moved the selection: the view scrolls to it
  std::filesystem::path chosen;   // set with BrowserAction::Chosen
  bool openRequested = false, isOpen = false;
  // When set, the browser stays inside this folder (parent, home and typed paths outside it are
  // refused): the monkey test's sandbox ($SEEDLINGS_FILE_ROOT in the workbench).
  std::filesystem::path root;
};

// Model steps (no ImGui). browseTo lists `dir` (made absolute): on error the state keeps its
// old folder and listing and says why in `error`.
bool browseTo(FileBrowserState& s, const std::filesystem::path& dir);
void refresh(FileBrowserState& s);  // lists dir again with the current filter, sort, hidden flag
bool goParent(FileBrowserState& s);
bool goHome(FileBrowserState& s);             // $HOME, else the current folder
void select(FileBrowserState& s, int index);  // also judges dicomHere
// Entry `index`: a folder is entered; a file is chosen (Open) or put in the name field (Save).
BrowserAction activate(FileBrowserState& s, int index);
// A typed path, absolute or relative to dir: a folder is entered; Open: an existing file is
// chosen, a missing one is an error; Save: a file in an existing folder is chosen, or asks to
// overwrite when it exists (confirmOverwrite), a folder that does not exist is an error.
BrowserAction submitPath(FileBrowserState& s, const std::string& typed);
// Open: the selected folder, else dir, as a DICOM series (chosen = that folder).
BrowserAction chooseFolder(FileBrowserState& s);
// Save: the overwrite question's answer.
BrowserAction confirmOverwrite(FileBrowserState& s, bool yes);

// Opens the dialog from the next drawFileBrowser on: mode, title, filters, start folder (kept
// from the last time when empty or unreadable) and, for Save, the proposed name.
void openFileBrowser(FileBrowserState& s, BrowserMode mode, const std::string& title, std::vector<FileFilter> filters,
                     const std::filesystem::path& startDir, const std::string& name = {},
                     const std::string& extension = {});
// Draws the modal dialog while it is open (call every frame, inside a window). Keys when no text
// field is active: Up/Down select, Enter activates, Backspace goes to the parent folder.
BrowserAction drawFileBrowser(const char* id, FileBrowserState& s);

}  // namespace seed::ui
