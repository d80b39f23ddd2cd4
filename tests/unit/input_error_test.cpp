// json_error_location: nlohmann's 1-based byte index of a parse error -> line:column of that byte.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "common/input_error.h"

namespace socnav {
namespace {

SourceLocation where_parse_fails(const std::string& text) {
  try {
    (void)nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    return json_error_location("f.json", text, e.byte);
  }
  ADD_FAILURE() << "parsed: " << text;
  return {};
}

TEST(JsonErrorLocation, PointsAtTheOffendingByte) {
  // The stray 'x' is line 3, column 8.
  SourceLocation at = where_parse_fails("{\n  \"a\": 1,\n  \"b\": x\n}\n");
  EXPECT_EQ(at.file, "f.json");
  EXPECT_EQ(at.line, 3);
  EXPECT_EQ(at.column, 8);
  EXPECT_EQ(at.str(), "f.json:3:8");
  at = where_parse_fails("[1,]");
  EXPECT_EQ(at.line, 1);
  EXPECT_EQ(at.column, 4);
}

}  // namespace
}  // namespace socnav
