// SPDX-License-Identifier: MIT
#include "engine/scene/json_limits.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "engine/scene/session.h"
#include "engine/scene/session_json.h"

namespace seed {
namespace {

namespace fs = std::filesystem;

std::string nested(int depth, char open = '[', char close = ']') {
  return std::string(size_t(depth), open) + std::string(size_t(depth), close);
}

TEST(JsonLimits, DepthAtTheLimitPassesOneMoreIsRefusedWithItsPlace) {
  EXPECT_FALSE(checkJsonLimits(nested(64), "f").has_value());
  const auto e = checkJsonLimits(nested(65), "f");
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->message(), "f: line 1, column 65: nesting deeper than 64 levels");
  // Objects count like arrays, mixed.
  std::string mixed;
  for (int i = 0; i < 40; ++i) mixed += "{\"a\":[";
  EXPECT_TRUE(checkJsonLimits(mixed, "f").has_value());
}

TEST(JsonLimits, BracketsInsideStringsDoNotCount) {
  const std::string text = "{\"a\": \"" + std::string(1000, '[') + "\\\"" + std::string(1000, '{') + "\"}";
  EXPECT_FALSE(checkJsonLimits(text, "f").has_value());
  // An escaped quote does not end the string: the brackets after it are still inside.
  EXPECT_FALSE(checkJsonLimits("[\"\\\"" + std::string(100, '[') + "\"]", "f").has_value());
}

TEST(JsonLimits, SequentialNestingIsNotDepth) {
  std::string text = "[";
  for (int i = 0; i < 1000; ++i) text += nested(10) + ",";
  text += "1]";
  EXPECT_FALSE(checkJsonLimits(text, "f").has_value());
}

TEST(JsonLimits, SizeLimit) {
  JsonLimits small;
  small.maxBytes = 10;
  EXPECT_FALSE(checkJsonLimits("[1,2,3,4]", "f", small).has_value());
  const auto e = checkJsonLimits("[1,2,3,4,5]", "f", small);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->reason, "file is 11 bytes, over the limit of 10 bytes for a JSON file");
}

fs::path writeTemp(const std::string& name, const std::string& text) {
  const fs::path file = fs::temp_directory_path() / ("seedlings_json_limits_" + std::to_string(::getpid()) + name);
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

TEST(JsonLimits, DeeplyNestedSessionIsRefusedNotAStackOverflow) {
  // 200k levels overflowed the parser's recursion (exit 139) before the check.
  const fs::path file = writeTemp("deep.json", "{\"camera\": " + nested(200000) + "}");
  Result<Session> s = loadSession(file);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().file, file.string());
  EXPECT_NE(s.error().reason.find("nesting deeper than 64 levels"), std::string::npos) << s.error().reason;
  fs::remove(file);
}

TEST(JsonLimits, HugeSessionIsRefusedBeforeReading) {
  const fs::path file = writeTemp("huge.json", "");
  fs::resize_file(file, (uint64_t(16) << 20) + 1);  // sparse: no 16 MiB written
  Result<Session> s = loadSession(file);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().reason, "file is 16777217 bytes, over the limit of 16777216 bytes for a JSON file");
  fs::remove(file);
}

TEST(JsonLimits, DeepOverrideValueIsRefused) {
  nlohmann::json j = nlohmann::json::object();
  Status st = applyOverride(j, "/camera=" + nested(100000));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.error().file, "--set");
  EXPECT_EQ(st.error().field, "/camera");
}

}  // namespace
}  // namespace seed
