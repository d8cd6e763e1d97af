// SPDX-License-Identifier: MIT
// A pre-check of DICOM element lengths, run on every file of a folder before GDCM sees it. GDCM
// allocates an element's declared length before reading it, so a 700-byte file that claims a
// 540 MB value costs 540 MB (found by fuzzing). This walk reads only element headers (tag, VR,
// length), enters sequences and items, skips values by seeking, and reports the first element
// that claims more bytes than the file holds after it. It also compares the uncompressed pixel
// data's length with Rows x Columns x samples x bits x frames: GDCM zero-pads a slice whose
// Rows claim more than its pixel data holds.
#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <utility>

#include "engine/io/volume_io.h"

namespace seed::detail {
namespace {

namespace fs = std::filesystem;

enum class Walk { Ok, Bad, Unparseable };

struct Reader {
  std::ifstream in;
  uint64_t size = 0;
  std::string field;  // the element a Bad walk names, when one is to blame
  bool read(uint64_t pos, void* out, size_t n) {
    if (pos + n > size) return false;
    in.seekg(std::streamoff(pos));
    return bool(in.read(static_cast<char*>(out), std::streamsize(n)));
  }
};

uint16_t u16(const uint8_t* p, bool big) { return big ? uint16_t(p[0] << 8 | p[1]) : uint16_t(p[1] << 8 | p[0]); }
uint32_t u32(const uint8_t* p, bool big) {
  return big ? uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | p[3]
             : uint32_t(p[3]) << 24 | uint32_t(p[2]) << 16 | uint32_t(p[1]) << 8 | p[0];
}

// VRs with a 2-byte reserved field and a 4-byte length in explicit encodings.
bool longVr(char a, char b) {
  static constexpr std::array<const char*, 13> kLong = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ",
                                                        "SV", "UC", "UN", "UR", "UT", "UV"};
  for (const char* v : kLong)
    if (v[0] == a && v[1] == b) return true;
  return false;
}

// The VRs of DICOM PS3.5 6.2; anything else in an explicit header means a different encoding.
bool knownVr(char a, char b) {
  static constexpr std::array<const char*, 34> kVrs = {
      "AE", "AS", "AT", "CS", "DA", "DS", "DT", "FL", "FD", "IS", "LO", "LT", "OB", "OD", "OF", "OL", "OV",
      "OW", "PN", "SH", "SL", "SQ", "SS", "ST", "SV", "TM", "UC", "UI", "UL", "UN", "UR", "US", "UT", "UV"};
  for (const char* v : kVrs)
    if (v[0] == a && v[1] == b) return true;
  return false;
}

std::string tagText(uint16_t g, uint16_t e) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "(%04x,%04x)", g, e);
  return buf;
}

// Walks from `pos`. The file meta group (0002) is explicit little endian (implicit with
// `implicitMeta`); after it, `explicitVr` and `bigEndian` apply unless the meta group's transfer
// syntax says otherwise.
Walk walk(Reader& r, uint64_t pos, bool explicitVr, bool bigEndian, std::string& why, bool implicitMeta = false) {
  constexpr uint32_t kUndefined = 0xffffffffu;
  bool encapsulated = false;  // inside undefined-length pixel data: items are fragments
  std::string syntax;
  uint64_t metaEnd = 0;  // where (0002,0000), the meta group's length, says the group ends
  bool inMeta = false;   // the last element read belongs to the meta group
  // The image pixel module: the first Rows, Columns, ... seen (nested icon images come later in
  // tag order), and the last defined-length pixel data (the image's own ends the data set).
  uint64_t rows = 0, columns = 0, samples = 1, bits = 0, frames = 1;
  bool seen[5] = {};  // rows, columns, bits, samples, frames
  int64_t pixelBytes = -1;
  while (pos + 8 <= r.size) {
    uint8_t h[12];
    if (!r.read(pos, h, 8)) return Walk::Unparseable;
    const bool meta = u16(h, false) == 0x0002;
    inMeta = meta;
    const bool big = !meta && bigEndian;
    const uint16_t group = u16(h, big), element = u16(h + 2, big);
    uint32_t length;
    uint64_t header = 8;
    if (group == 0xfffe) {  // item and delimiters: no VR in any encoding
      length = u32(h + 4, big);
      if (element == 0xe000 && encapsulated) {
        if (length == kUndefined || length > r.size - pos - 8) {
          why = "pixel data fragment at byte " + std::to_string(pos) + " claims " + std::to_string(length) +
                " bytes, the file holds " + std::to_string(r.size - pos - 8) + " after it";
          return Walk::Bad;
        }
        pos += 8 + length;
      } else {
        if (element == 0xe0dd) encapsulated = false;
        pos += 8;  // enter the item, or step over the delimiter
      }
      continue;
    }
    const bool explicitHere = (meta && !implicitMeta) || explicitVr;
    if (explicitHere) {
      const char a = char(h[4]), b = char(h[5]);
      if (!knownVr(a, b)) return Walk::Unparseable;
      if (longVr(a, b)) {
        if (!r.read(pos + 8, h + 8, 4)) return Walk::Unparseable;
        length = u32(h + 8, big);
        header = 12;
      } else {
        length = u16(h + 6, big);
      }
    } else {
      length = u32(h + 4, big);
    }
    if (length == kUndefined) {  // a sequence, or encapsulated pixel data: enter it
      if (group == 0x7fe0 && element == 0x0010) encapsulated = true;
      pos += header;
      continue;
    }
    if (length > r.size - pos - header) {
      why = "element " + tagText(group, element) + " at byte " + std::to_string(pos) + " claims " +
            std::to_string(length) + " bytes, the file holds " + std::to_string(r.size - pos - header) + " after it";
      return Walk::Bad;
    }
    if (meta && element == 0x0000 && length == 4) {  // group length: GDCM reads that far
      uint8_t v[4];
      if (!r.read(pos + header, v, 4)) return Walk::Unparseable;
      metaEnd = pos + header + 4 + u32(v, false);
      if (metaEnd > r.size) {
        why = "file meta group length " + std::to_string(u32(v, false)) + " at byte " + std::to_string(pos) +
              " runs past the end of the file (" + std::to_string(r.size - pos - header - 4) + " bytes after it)";
        return Walk::Bad;
      }
    }
    if (!meta && group == 0x0028) {
      uint8_t v[16] = {};
      if (length == 2 && r.read(pos + header, v, 2)) {
        const int which = element == 0x0010   ? 0
                          : element == 0x0011 ? 1
                          : element == 0x0100 ? 2
                          : element == 0x0002 ? 3
                                              : -1;
        uint64_t* const slots[4] = {&rows, &columns, &bits, &samples};
        if (which >= 0 && !seen[which]) {
          *slots[which] = u16(v, big);
          seen[which] = true;
        }
      } else if (element == 0x0008 && !seen[4] && length < sizeof v && r.read(pos + header, v, length)) {
        frames = std::max<uint64_t>(1, std::strtoull(reinterpret_cast<const char*>(v), nullptr, 10));  // IS text
        seen[4] = true;
      }
    }
    if (group == 0x7fe0 && element == 0x0010) pixelBytes = int64_t(length);
    if (meta && element == 0x0010 && length <= 64) {  // transfer syntax UID
      syntax.resize(length);
      if (!r.read(pos + header, syntax.data(), length)) return Walk::Unparseable;
      while (!syntax.empty() && (syntax.back() == '\0' || syntax.back() == ' ')) syntax.pop_back();
      explicitVr = syntax != "1.2.840.10008.1.2";
      bigEndian = syntax == "1.2.840.10008.1.2.2";
    }
    // Sequences with a defined length are entered too: their items' elements claim lengths of
    // their own. Explicit VR names them; implicit VR shows an item tag where the value starts.
    bool sequence = explicitHere && h[4] == 'S' && h[5] == 'Q';
    if (!explicitHere && length >= 8) {
      uint8_t next[4];
      sequence = r.read(pos + header, next, 4) && u16(next, big) == 0xfffe && u16(next + 2, big) == 0xe000;
    }
    pos += header + (sequence ? 0 : length);
  }
  // GDCM asserts (aborting the process) when the file ends with the meta group, or inside the
  // header of a meta element (found by fuzzing): a DICOM file holds a data set after its meta.
  if (inMeta && pos + 8 > r.size) {
    why = "file ends with its file meta group: no data set follows";
    return Walk::Bad;
  }
  if (pos < r.size && pos + 8 > r.size) {
    uint8_t g[2];
    if (r.read(pos, g, std::min<uint64_t>(2, r.size - pos)) && (r.size - pos < 2 || u16(g, false) == 0x0002)) {
      why = "file ends inside the header of a file meta element at byte " + std::to_string(pos);
      return Walk::Bad;
    }
  }
  // Uncompressed syntaxes only (implicit, explicit little and big endian); encapsulated pixel
  // data has undefined length and is left to the codec.
  const bool uncompressed = syntax.empty() || syntax == "1.2.840.10008.1.2" || syntax == "1.2.840.10008.1.2.1" ||
                            syntax == "1.2.840.10008.1.2.2";
  if (uncompressed && pixelBytes >= 0 && rows > 0 && columns > 0 && bits > 0) {
    // Each factor is below 2^16 except frames (IS text, any size): 128 bits hold the product.
    const unsigned __int128 bitCount =
        (unsigned __int128)(rows * columns) * samples * bits * std::min<uint64_t>(frames, uint64_t(1) << 40);
    const bool huge = bitCount / 8 > (unsigned __int128)(uint64_t(1) << 62);
    const uint64_t need = huge ? 0 : uint64_t((bitCount + 7) / 8);
    if (huge || need > uint64_t(pixelBytes)) {
      r.field = "Rows (0028,0010)";
      why = std::to_string(rows) + " rows x " + std::to_string(columns) + " columns x " + std::to_string(samples) +
            " samples x " + std::to_string(bits) + " bits x " + std::to_string(frames) + " frames need " +
            (huge ? std::string("more") : std::to_string(need)) + " bytes of pixel data; (7fe0,0010) holds " +
            std::to_string(pixelBytes);
      return Walk::Bad;
    }
  }
  return Walk::Ok;
}

}  // namespace

std::optional<Error> checkDicomElementLengths(const fs::path& file) {
  Reader r;
  std::error_code ec;
  r.size = fs::file_size(file, ec);
  if (ec) return std::nullopt;  // GDCM will say what is wrong with it
  r.in.open(file, std::ios::binary);
  if (!r.in) return std::nullopt;
  std::string why;
  uint8_t magic[4] = {};
  if (r.read(128, magic, 4) && magic[0] == 'D' && magic[1] == 'I' && magic[2] == 'C' && magic[3] == 'M') {
    // GDCM reads the meta group as explicit VR and, when that fails, again as implicit VR
    // ("compat"), allocating as it goes: both readings must be safe (found by fuzzing).
    const Walk explicitLe = walk(r, 132, true, false, why);
    if (explicitLe == Walk::Bad) return Error{file.string(), r.field, why};
    r.field.clear();
    if (explicitLe == Walk::Unparseable && walk(r, 132, false, false, why, /*implicitMeta=*/true) == Walk::Bad)
      return Error{file.string(), r.field, why + " (read as implicit VR, as GDCM retries)"};
    return std::nullopt;
  }
  // No preamble: only files that start like a data set (group 0002 or 0008) are judged, and only
  // when no encoding reads them cleanly.
  uint8_t first[2] = {};
  if (!r.read(0, first, 2) || (u16(first, false) != 0x0002 && u16(first, false) != 0x0008)) return std::nullopt;
  std::string whyImplicit, whyExplicit;
  const Walk implicit = walk(r, 0, false, false, whyImplicit);
  const std::string fieldImplicit = std::exchange(r.field, {});
  const Walk explicitLe = walk(r, 0, true, false, whyExplicit);
  if (implicit == Walk::Ok || explicitLe == Walk::Ok) return std::nullopt;
  if (implicit == Walk::Bad) return Error{file.string(), fieldImplicit, whyImplicit};
  if (explicitLe == Walk::Bad) return Error{file.string(), r.field, whyExplicit};
  return std::nullopt;
}

}  // namespace seed::detail
