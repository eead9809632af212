#include "cablelash/io/json_reader.hpp"

#include <string>

#include <gtest/gtest.h>

#include "error_message.hpp"

namespace cablelash {
namespace {

using testing::data_error;

TEST(JsonReader, ReadsWhatTheLibraryReads) {
  const std::string text = R"({"m": 1.5, "c_r": 2, "list": [1, -2, 3e-7, true, null, "s"], "o": {"k": "v"}})";
  EXPECT_EQ(parse_json_strict(text, "a.json"), nlohmann::json::parse(text));
}

TEST(JsonReader, SyntaxErrorsNameLineAndColumn) {
  // After the comma a key must follow; the parser stops at the '}' on line 3.
  const std::string msg = data_error([] { (void)parse_json_strict("{\n  \"m\": 1,\n}", "p.json"); });
  EXPECT_EQ(msg.rfind("p.json:3:1: ", 0), 0u) << msg;
  EXPECT_EQ(msg.find("json.exception"), std::string::npos) << msg;
}

TEST(JsonReader, NumberOverflowIsADataErrorWithItsPosition) {
  const std::string msg = data_error([] { (void)parse_json_strict("{\"m\": 1e309}", "p.json"); });
  EXPECT_EQ(msg.rfind("p.json:1:7: ", 0), 0u) << msg;  // where 1e309 starts
  EXPECT_NE(msg.find("1e309"), std::string::npos) << msg;
  EXPECT_NE(msg.find("overflow"), std::string::npos) << msg;
}

TEST(JsonReader, DuplicateKeysAreRefusedWithTheirPath) {
  EXPECT_EQ(data_error([] { (void)parse_json_strict(R"({"m": 1, "m": 2})", "p.json"); }), "p.json: /m: duplicate key");
  EXPECT_EQ(data_error([] { (void)parse_json_strict(R"({"plant": {"a/b": 1, "a/b": 2}})", "s.json"); }),
            "s.json: /plant/a~1b: duplicate key");
  EXPECT_EQ(data_error([] { (void)parse_json_strict(R"([{}, {"x": 0, "x": 0}])", "s.json"); }),
            "s.json: /1/x: duplicate key");
}

TEST(JsonReader, DeepNestingIsRefused) {
  const std::string deep = std::string(100000, '[') + std::string(100000, ']');
  EXPECT_NE(data_error([&] { (void)parse_json_strict(deep, "d.json"); }).find("nesting deeper than 64"),
            std::string::npos);
  const std::string ok = std::string(kMaxJsonDepth, '[') + std::string(kMaxJsonDepth, ']');
  EXPECT_NO_THROW((void)parse_json_strict(ok, "d.json"));
}

TEST(JsonReader, EmptyAndTrailingGarbage) {
  EXPECT_EQ(data_error([] { (void)parse_json_strict("", "e.json"); }).rfind("e.json:1:1: ", 0), 0u);
  EXPECT_EQ(data_error([] { (void)parse_json_strict("{} x", "e.json"); }).rfind("e.json:1:4: ", 0), 0u);
}

TEST(JsonReader, TextPositionCountsLinesAndBytes) {
  const std::string t = "ab\ncd\n\nef";
  EXPECT_EQ(text_position(t, 0).line, 1u);
  EXPECT_EQ(text_position(t, 4).line, 2u);
  EXPECT_EQ(text_position(t, 4).column, 2u);
  EXPECT_EQ(text_position(t, 7).line, 4u);
  EXPECT_EQ(text_position(t, 7).column, 1u);
  EXPECT_EQ(text_position(t, 1000).line, 4u);  // past the end: the end
}

}  // namespace
}  // namespace cablelash
