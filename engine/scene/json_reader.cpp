// SPDX-License-Identifier: MIT
#include "engine/scene/json_reader.h"

#include "engine/scene/json_limits.h"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <fstream>
#include <regex>
#include <sstream>

namespace seed::detail {
namespace {

// One-line form: {"a": 1, "b": [1, 2]}.
void writeInline(const json& j, std::string& out) {
  if (j.is_object()) {
    out += '{';
    bool first = true;
    for (const auto& [key, value] : j.items()) {
      out += first ? "" : ", ";
      first = false;
      out += json(key).dump() + ": ";
      writeInline(value, out);
    }
    out += '}';
  } else if (j.is_array()) {
    out += '[';
    for (size_t i = 0; i < j.size(); ++i) {
      out += i ? ", " : "";
      writeInline(j[i], out);
    }
    out += ']';
  } else {
    out += j.dump();
  }
}

// Scalars, arrays of scalars, and small objects of those (points, lights) fit on one line.
bool fitsOnOneLine(const json& j) {
  if (j.is_primitive()) return true;
  auto flat = [](const json& x) {
    return x.is_primitive() ||
           (x.is_array() && std::all_of(x.begin(), x.end(), [](const json& e) { return e.is_primitive(); }));
  };
  if (j.is_array()) return flat(j);
  if (!std::all_of(j.begin(), j.end(), flat)) return false;
  std::string s;
  writeInline(j, s);
  return s.size() <= 96;
}

// Two-space indented JSON that keeps points and vectors on one line, so session files stay
// short enough to edit by hand. Same value as dump(2).
void writePretty(const json& j, int indent, std::string& out) {
  if (fitsOnOneLine(j) || j.empty()) return writeInline(j, out);
  const std::string pad(size_t(indent + 2), ' ');
  const bool object = j.is_object();
  out += object ? "{\n" : "[\n";
  size_t i = 0;
  for (auto it = j.begin(); it != j.end(); ++it, ++i) {
    out += pad;
    if (object) out += json(it.key()).dump() + ": ";
    writePretty(*it, indent + 2, out);
    out += i + 1 < j.size() ? ",\n" : "\n";
  }
  out += std::string(size_t(indent), ' ') + (object ? "}" : "]");
}

}  // namespace

// The shortest decimal that reads back as `f`, as a double, so files show 0.04 and not
// 0.039999999105930328 while sessionFromJson(toJson(s)) stays exact.
json num(float f) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, f);
  const double d = std::strtod(std::string(buf, res.ptr).c_str(), nullptr);
  return float(d) == f ? json(d) : json(double(f));
}

std::string fmtNumber(double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string shortDump(const json& j) {
  std::string s = j.dump();
  if (s.size() > 40) s = s.substr(0, 37) + "...";
  return s;
}

std::string escapeToken(const std::string& key) {
  std::string out;
  for (char c : key) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

// nlohmann's what() is "[json.exception.type_error.302] message"; users need the message.
std::string jsonReason(const std::exception& e) {
  std::string w = e.what();
  if (!w.empty() && w[0] == '[') {
    auto close = w.find("] ");
    if (close != std::string::npos) w = w.substr(close + 2);
  }
  return w;
}

Result<json> readJsonFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return Error{file.string(), "", std::string("cannot open: ") + std::strerror(errno)};
  std::error_code ec;
  const uint64_t bytes = std::filesystem::file_size(file, ec);
  if (auto e = checkJsonSize(ec ? 0 : bytes, file.string())) return *e;  // before reading it all
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  if (auto e = checkJsonLimits(text, file.string())) return *e;
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    const std::string w = jsonReason(e);
    static const std::regex kLocated(R"(line (\d+), column (\d+): (.*))");
    std::smatch m;
    if (std::regex_search(w, m, kLocated))
      return Error{file.string(), "", "line " + m[1].str() + ", column " + m[2].str() + ": " + m[3].str()};
    // No location in the message: derive it from the byte offset.
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    return Error{file.string(), "", "line " + std::to_string(line) + ", column " + std::to_string(column) + ": " + w};
  } catch (const std::exception& e) {
    return Error{file.string(), "", jsonReason(e)};
  }
}

std::string prettyJson(const json& j) {
  std::string text;
  writePretty(j, 0, text);
  return text;
}

}  // namespace seed::detail
