// SPDX-License-Identifier: MIT
// DICOM folders with several series: list them, pick one by UID (or the largest), and keep
// GDCM's own messages off the terminal. ITK (and GDCM) headers stay in the ITK files.
#include "engine/io/volume_io_itk_dicom.h"

#include <gdcmIPPSorter.h>
#include <gdcmReader.h>
#include <gdcmScanner.h>
#include <gdcmSequenceOfItems.h>
#include <gdcmTrace.h>
#include <itkGDCMImageIO.h>
#include <itkGDCMSeriesFileNames.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <set>
#include <sstream>

#include "engine/io/file_kinds.h"
#include "engine/io/isolated_read.h"

namespace seed {
namespace fs = std::filesystem;

fs::path gdcmLogFile() {
  if (const char* p = std::getenv("SEEDLINGS_GDCM_LOG"); p && *p) return p;
  if (const char* state = std::getenv("XDG_STATE_HOME"); state && *state)
    return fs::path(state) / "seedlings" / "gdcm.log";
  if (const char* home = std::getenv("HOME"); home && *home)
    return fs::path(home) / ".local" / "state" / "seedlings" / "gdcm.log";
  return fs::temp_directory_path() / "seedlings-gdcm.log";
}

namespace detail {
namespace {

// DICOM strings are padded with spaces or NULs; control characters never belong in a listing.
std::string cleaned(std::string s) {
  for (char& c : s)
    if (static_cast<unsigned char>(c) < 0x20) c = ' ';
  const size_t a = s.find_first_not_of(' ');
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(' ') - a + 1);
}

std::string tag(itk::GDCMImageIO& io, const char* key) {
  std::string v;
  return io.GetValueFromTag(key, v) ? cleaned(v) : std::string();
}

// Fields of the series list as the child process sends it: unit and record separators.
constexpr char kField = '\x1f', kRecord = '\x1e';

std::string encode(const std::vector<ScannedSeries>& all) {
  std::string out;
  for (const ScannedSeries& s : all) {
    const DicomSeries& d = s.info;
    for (const std::string& f : {d.uid, d.description, d.modality, std::to_string(d.slices), std::to_string(d.dims.x),
                                 std::to_string(d.dims.y), std::to_string(d.dims.z)})
      out += f + kField;
    out += kRecord;
  }
  return out;
}

std::vector<std::string> split(const std::string& s, char by) {
  std::vector<std::string> out;
  size_t at = 0;
  for (size_t next; (next = s.find(by, at)) != std::string::npos; at = next + 1) out.push_back(s.substr(at, next - at));
  return out;
}

std::optional<std::vector<DicomSeries>> decode(const std::string& text) {
  std::vector<DicomSeries> out;
  for (const std::string& record : split(text, kRecord)) {
    const std::vector<std::string> f = split(record, kField);
    if (f.size() != 7) return std::nullopt;
    DicomSeries d{f[0], f[1], f[2], std::atoi(f[3].c_str()), {}};
    d.dims = glm::ivec3(std::atoi(f[4].c_str()), std::atoi(f[5].c_str()), std::atoi(f[6].c_str()));
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace

void routeGdcmMessages() {
  static std::once_flag once;
  std::call_once(once, [] {
    static std::ofstream log;
    std::error_code ec;
    const fs::path file = gdcmLogFile();
    fs::create_directories(file.parent_path(), ec);
    log.open(file, std::ios::app);
    // Unbuffered: an isolated reader leaves by _exit, which flushes nothing. Without a log file,
    // GDCM is silenced rather than allowed onto the terminal.
    log << std::unitbuf;
    gdcm::Trace::SetStream(log);
    if (!log) {
      gdcm::Trace::SetWarning(false);
      gdcm::Trace::SetError(false);
    }
    gdcm::Trace::SetDebug(false);
  });
}

Result<std::vector<ScannedSeries>> scanDicomSeries(const fs::path& dir) {
  const std::string name = dir.string();
  // GDCM reads every file of the folder and allocates what each element claims: check first.
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
    if (it->is_regular_file(ec))
      if (auto e = checkDicomElementLengths(it->path())) return *e;
  auto names = itk::GDCMSeriesFileNames::New();
  names->SetUseSeriesDetails(true);
  names->SetDirectory(name);
  const std::vector<std::string> ids = names->GetSeriesUIDs();
  if (ids.empty()) return Error{name, "", "directory holds no DICOM series"};
  std::vector<ScannedSeries> all;
  std::map<std::string, int> uidCount;
  std::vector<std::string> gdcmIds;
  for (const std::string& id : ids) {
    ScannedSeries s;
    s.files = names->GetFileNames(id);
    if (s.files.empty()) continue;
    auto io = itk::GDCMImageIO::New();
    io->SetFileName(s.files.front());
    try {
      io->ReadImageInformation();
    } catch (const itk::ExceptionObject& e) {
      return Error{s.files.front(), "header", std::string("cannot read DICOM header: ") + e.GetDescription()};
    }
    s.info.uid = tag(*io, "0020|000e");
    s.info.description = tag(*io, "0008|103e");
    s.info.modality = tag(*io, "0008|0060");
    s.info.slices = int(s.files.size());
    s.info.dims = glm::ivec3(int(io->GetDimensions(0)), int(io->GetDimensions(1)), int(s.files.size()));
    ++uidCount[s.info.uid];
    gdcmIds.push_back(cleaned(id));
    all.push_back(std::move(s));
  }
  if (all.empty()) return Error{name, "", "DICOM series has no readable slices"};
  // GDCM's scan leaves out a file it cannot parse (a slice cut short in a copy): the series would
  // load without it, an end slice silently. A DICOM file (DICM preamble) in no series that GDCM
  // cannot read is refused by name; readable ones (reports, DICOMDIR) are fine to leave out.
  std::set<fs::path> placed;
  for (const ScannedSeries& s : all)
    for (const std::string& f : s.files) placed.insert(fs::weakly_canonical(f, ec));
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_regular_file(ec) || placed.count(fs::weakly_canonical(it->path(), ec))) continue;
    if (!hasDicomPreamble(it->path())) continue;
    gdcm::Reader reader;
    reader.SetFileName(it->path().c_str());
    const std::string hint = ": the series would load without it; remove it from " + name + " to read the rest";
    if (!reader.Read())
      return Error{it->path().string(), "", "a DICOM file that cannot be parsed (truncated or corrupt?)" + hint};
    // Parsed, yet of a series it is not a slice of: cut short between two elements (no pixel data).
    // A DICOMDIR (Media Storage SOP Class 1.2.840.10008.1.3.10) belongs to no series.
    const gdcm::DataSet& meta = reader.GetFile().GetHeader();
    const gdcm::Tag storageClass(0x0002, 0x0002);
    if (meta.FindDataElement(storageClass) && meta.GetDataElement(storageClass).GetByteValue()) {
      const gdcm::ByteValue* c = meta.GetDataElement(storageClass).GetByteValue();
      if (cleaned(std::string(c->GetPointer(), c->GetLength())) == "1.2.840.10008.1.3.10") continue;
    }
    const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
    const gdcm::Tag seriesUid(0x0020, 0x000e);
    // Every DICOM information object has a Series Instance UID (type 1): a file cut before it.
    if (!ds.FindDataElement(seriesUid) || ds.GetDataElement(seriesUid).IsEmpty())
      return Error{it->path().string(), "Series Instance UID (0020,000E)",
                   "missing: a DICOM file cut short or corrupt?" + hint};
    const gdcm::ByteValue* bv = ds.GetDataElement(seriesUid).GetByteValue();
    const std::string uid = bv ? cleaned(std::string(bv->GetPointer(), bv->GetLength())) : "";
    for (const ScannedSeries& s : all)
      if (!uid.empty() && s.info.uid == uid)
        return Error{
            it->path().string(), "",
            "a file of series " + uid + " that cannot be read as one of its slices (truncated or corrupt?)" + hint};
  }
  // A UID shared by series of several geometries (or none): GDCM's identifier tells them apart.
  for (size_t i = 0; i < all.size(); ++i)
    if (all[i].info.uid.empty() || uidCount[all[i].info.uid] > 1) all[i].info.uid = gdcmIds[i];
  std::stable_sort(all.begin(), all.end(),
                   [](const ScannedSeries& a, const ScannedSeries& b) { return a.info.slices > b.info.slices; });
  return all;
}

Result<std::vector<std::string>> dicomSeriesFiles(const fs::path& dir, const std::string& uid) {
  Result<std::vector<ScannedSeries>> all = scanDicomSeries(dir);
  if (!all) return all.error();
  if (uid.empty()) return all->front().files;
  std::string known;
  for (const ScannedSeries& s : *all) {
    if (s.info.uid == uid) return s.files;
    known += (known.empty() ? "" : ", ") + s.info.uid;
  }
  return Error{dir.string(), "series", "no series \"" + uid + "\" in this folder (have: " + known + ")"};
}

Result<std::vector<std::string>> dicomSeriesOfFile(const fs::path& file) {
  if (auto e = checkDicomElementLengths(file)) return *e;
  std::error_code ec;
  const fs::path self = fs::weakly_canonical(file, ec);
  Result<std::vector<ScannedSeries>> all = scanDicomSeries(file.parent_path().empty() ? "." : file.parent_path());
  if (all)
    for (const ScannedSeries& s : *all)
      for (const std::string& f : s.files)
        if (fs::weakly_canonical(f, ec) == self) return s.files;
  return std::vector<std::string>{file.string()};
}

namespace {

std::string elementText(const gdcm::DataSet& ds, uint16_t group, uint16_t element) {
  const gdcm::Tag t(group, element);
  if (!ds.FindDataElement(t)) return {};
  const gdcm::ByteValue* bv = ds.GetDataElement(t).GetByteValue();
  return bv ? cleaned(std::string(bv->GetPointer(), bv->GetLength())) : std::string();
}

}  // namespace

Result<std::vector<std::string>> dicomDirFiles(const fs::path& dicomdir, const std::string& uid) {
  const std::string name = dicomdir.string();
  if (auto e = checkDicomElementLengths(dicomdir)) return *e;
  gdcm::Reader reader;
  reader.SetFileName(name.c_str());
  if (!reader.Read()) return Error{name, "", "not a readable DICOMDIR (GDCM cannot parse it)"};
  const gdcm::DataSet& ds = reader.GetFile().GetDataSet();
  const gdcm::Tag recordsTag(0x0004, 0x1220);  // DirectoryRecordSequence
  if (!ds.FindDataElement(recordsTag))
    return Error{name, "(0004,1220)", "a DICOMDIR needs a directory record sequence; this file has none"};
  gdcm::SmartPointer<gdcm::SequenceOfItems> records = ds.GetDataElement(recordsTag).GetValueAsSQ();
  if (!records) return Error{name, "(0004,1220)", "the directory record sequence cannot be read"};
  // Records come in tree order (PATIENT, STUDY, SERIES, IMAGE, IMAGE, ..., SERIES, ...).
  std::map<std::string, std::vector<std::string>> bySeries;
  std::vector<std::string> order;
  std::string series;
  for (size_t i = 1; i <= records->GetNumberOfItems(); ++i) {
    const gdcm::DataSet& item = records->GetItem(i).GetNestedDataSet();
    const std::string type = elementText(item, 0x0004, 0x1430);
    if (type == "SERIES") {
      series = elementText(item, 0x0020, 0x000e);
      if (!bySeries.count(series)) order.push_back(series);
      bySeries[series];
    }
    if (type != "IMAGE") continue;
    std::string id = elementText(item, 0x0004, 0x1500);  // ReferencedFileID, components split by '\'
    if (id.empty()) continue;
    fs::path path = dicomdir.parent_path();
    for (size_t at = 0, next; at <= id.size(); at = next + 1) {
      next = id.find('\\', at);
      if (next == std::string::npos) next = id.size();
      const std::string part = id.substr(at, next - at);
      if (part == ".." || part == "." || part.empty())
        return Error{name, "(0004,1500)", "a referenced file ID must name files below the DICOMDIR, got " + id};
      path /= part;
    }
    if (!bySeries.count(series)) order.push_back(series);
    bySeries[series].push_back(path.string());
  }
  std::string chosen;
  size_t most = 0;
  std::string known;
  for (const std::string& s : order) {
    known += (known.empty() ? "" : ", ") + s;
    if (bySeries[s].size() > most) most = bySeries[s].size(), chosen = s;
  }
  if (!uid.empty()) {
    if (!bySeries.count(uid))
      return Error{name, "series", "no series \"" + uid + "\" in this DICOMDIR (have: " + known + ")"};
    chosen = uid;
  }
  std::vector<std::string> files = bySeries[chosen];
  if (files.empty()) return Error{name, "", "the DICOMDIR references no image files"};
  std::error_code ec;
  for (const std::string& f : files) {
    if (!fs::is_regular_file(f, ec)) return Error{f, "", "no such file (referenced by the DICOMDIR " + name + ")"};
    if (auto e = checkDicomElementLengths(f)) return *e;
  }
  if (files.size() > 1) {
    gdcm::IPPSorter sorter;
    sorter.SetComputeZSpacing(false);
    if (sorter.Sort(files)) files = sorter.GetFilenames();
  }
  return files;
}

}  // namespace detail

namespace detail {

std::optional<Error> checkSliceSpacing(const std::string& name, const std::vector<std::string>& files) {
  if (files.size() < 3) return std::nullopt;
  const gdcm::Tag ipp(0x0020, 0x0032), iop(0x0020, 0x0037);
  gdcm::Scanner scanner;
  scanner.AddTag(ipp);
  scanner.AddTag(iop);
  if (!scanner.Scan(files)) return std::nullopt;  // ITK reports unreadable files itself
  auto numbers = [](const char* text, int count, double* out) {
    if (!text) return false;
    std::string t(text);
    std::replace(t.begin(), t.end(), '\\', ' ');
    std::istringstream in(t);
    for (int i = 0; i < count; ++i)
      if (!(in >> out[i]) || !std::isfinite(out[i])) return false;
    return true;
  };
  double o0[6];
  if (!numbers(scanner.GetValue(files.front().c_str(), iop), 6, o0)) return std::nullopt;
  const glm::dvec3 row(o0[0], o0[1], o0[2]), col(o0[3], o0[4], o0[5]);
  const glm::dvec3 normal = glm::cross(row, col);
  if (!(glm::length(normal) > 0.5)) return std::nullopt;  // ITK refuses such orientations
  struct Slice {
    double at;
    const std::string* file;
  };
  std::vector<Slice> slices;
  for (const std::string& f : files) {
    double p[3], o[6];
    if (!numbers(scanner.GetValue(f.c_str(), ipp), 3, p) || !numbers(scanner.GetValue(f.c_str(), iop), 6, o))
      return std::nullopt;
    for (int i = 0; i < 6; ++i)
      if (std::abs(o[i] - o0[i]) > 1e-3)
        return Error{f, "Image Orientation (Patient) (0020,0037)",
                     "differs from the series' first slice " + files.front() + ": the slices are not one volume"};
    slices.push_back({glm::dot(glm::dvec3(p[0], p[1], p[2]), normal), &f});
  }
  std::sort(slices.begin(), slices.end(), [](const Slice& a, const Slice& b) { return a.at < b.at; });
  std::vector<double> steps;
  for (size_t i = 1; i < slices.size(); ++i) steps.push_back(slices[i].at - slices[i - 1].at);
  std::vector<double> sorted = steps;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double usual = sorted[sorted.size() / 2];
  // DICOM positions carry about 16 characters of decimals: 1% of the spacing (at least 0.01 mm)
  // is far above their rounding and far below a missing slice.
  const double tolerance = std::max(0.01, 0.01 * usual);
  for (size_t i = 0; i < steps.size(); ++i) {
    if (std::abs(steps[i] - usual) <= tolerance) continue;
    char text[400];
    std::snprintf(text, sizeof text,
                  "slices %zu and %zu of %zu (%s and %s) lie %.4g mm apart along the slice normal, the others "
                  "%.4g mm: %s",
                  i, i + 1, slices.size(), slices[i].file->c_str(), slices[i + 1].file->c_str(), steps[i], usual,
                  steps[i] < tolerance ? "two slices at one position (a duplicate or a second series?)"
                                       : "a slice is missing or the series is not evenly spaced");
    return Error{name, "Image Position (Patient) (0020,0032)", text};
  }
  return std::nullopt;
}

}  // namespace detail

Result<std::vector<DicomSeries>> listDicomSeries(const fs::path& dir, const ReadOptions& options) {
  auto here = [&]() -> Result<std::string> {
    try {
      detail::registerItkFactories();
      Result<std::vector<detail::ScannedSeries>> all = detail::scanDicomSeries(dir);
      if (!all) return all.error();
      return detail::encode(*all);
    } catch (const itk::ExceptionObject& e) {
      return Error{dir.string(), "", std::string("ITK: ") + e.GetDescription()};
    } catch (const std::bad_alloc&) {
      return Error{dir.string(), "", "out of memory while reading"};
    } catch (const std::exception& e) {
      return Error{dir.string(), "", e.what()};
    }
  };
  Result<std::string> text = options.isolateItk
                                 ? textInChildProcess(dir.string(), here, uint64_t(1) << 31, options.itkTimeoutSeconds)
                                 : here();
  if (!text) return text.error();
  std::optional<std::vector<DicomSeries>> out = detail::decode(*text);
  if (!out || out->empty()) return Error{dir.string(), "", "the series list came back broken"};
  return *out;
}

}  // namespace seed
