#include "propsense/train/json_text.h"

#include <gtest/gtest.h>

#include <cstdint>

namespace propsense::json_text {
namespace {

std::string ParseError(const std::string& text) {
  try {
    Parse(text, "f.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "(parsed)";
}

TEST(JsonText, OutOfRangeNumberNamesLineColumnAndKeyPath) {
  EXPECT_EQ(ParseError("{\n  \"a\": {\"b\": [1, 2, 1e400]}\n}"),
            "f.json:2:21: a.b[2]: number '1e400' is out of range, expected a number of magnitude "
            "at most 1.7976931348623157e308");
  EXPECT_EQ(ParseError("[-1e309]").substr(0, 15), "f.json:1:2: [0]");
}

// 1e-400 would read as 0: refused at the literal (first occurrence as a whole token, not
// inside 11e-400), naming its key path; a subnormal and a written zero are kept.
TEST(JsonText, UnderflowingNumberIsRefusedWhereItIs) {
  EXPECT_EQ(ParseError("{\n \"x\": 11e-4000,\n \"y\": [0.5, 1e-400]\n}"),
            "f.json:2:7: x: number '11e-4000' is too small (it would read as 0), expected 0 or "
            "a number of magnitude at least 4.9406564584124654e-324");
  const std::string e = ParseError("{\"a\": 2, \"b\": {\"c\": [3, -1e-400]}}");
  EXPECT_EQ(e.rfind("f.json:1:25: b.c[1]: number '-1e-400' is too small", 0), 0u) << e;
  EXPECT_EQ(Parse("[0.0, 0e-5, -0.0, 5e-324]", "f.json"),
            nlohmann::json::parse("[0.0, 0e-5, -0.0, 5e-324]"));
}

TEST(JsonText, SyntaxErrorNamesLineAndColumn) {
  const std::string e = ParseError("{\n \"a\": 1,\n \"b\": tru\n}");
  EXPECT_EQ(e.rfind("f.json:3:", 0), 0u) << e;
  EXPECT_NE(e.find("b: invalid JSON: syntax error"), std::string::npos) << e;
  EXPECT_NE(ParseError("").find("f.json:1:1: invalid JSON"), std::string::npos);
}

TEST(JsonText, ParsesWhatNlohmannParses) {
  const std::string text = R"({"a": [1, -2, 3.5, "x", null, true, {"b": {}}], "c": 18446744073709551615})";
  EXPECT_EQ(Parse(text, "f.json"), nlohmann::json::parse(text));
}

TEST(JsonText, IntegersNarrowOnlyWhenTheyFit) {
  using nlohmann::json;
  EXPECT_EQ(IntegerAs<int>(json(2147483647)), 2147483647);
  EXPECT_FALSE(IntegerAs<int>(json(2147483648LL)));
  EXPECT_FALSE(IntegerAs<int>(json(4294967301ULL)));  // not 5
  EXPECT_EQ(IntegerAs<int>(json(-2147483648LL)), -2147483647 - 1);
  EXPECT_FALSE(IntegerAs<int>(json(-2147483649LL)));
  EXPECT_FALSE(IntegerAs<std::uint64_t>(json(-1)));
  EXPECT_EQ(IntegerAs<std::uint64_t>(json(18446744073709551615ULL)), 18446744073709551615ULL);
  EXPECT_FALSE(IntegerAs<std::int64_t>(json(18446744073709551615ULL)));
  EXPECT_FALSE(IntegerAs<int>(json(2.0)));
  EXPECT_EQ(IntegerRange<int>(), "[-2147483648, 2147483647]");
}

}  // namespace
}  // namespace propsense::json_text
