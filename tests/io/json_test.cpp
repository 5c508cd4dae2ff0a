#include "erd/io/json.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/test_util.h"

namespace erd::io {
namespace {

using erd::testing::throws_error;

::testing::AssertionResult rejects(std::string_view text, std::string_view part) {
  return throws_error([&] { parse_json(text, "t.json"); }, ErrorKind::kParse, part);
}

std::string parse_string(std::string_view json) { return parse_json(json, "t.json").as_string(); }

TEST(Json, ParsesEveryKindOfValue) {
  const JsonValue v =
      parse_json(R"({"n":null,"t":true,"f":false,"x":-1.5e3,"s":"hi","a":[1,[]],"o":{}})", "t");
  ASSERT_TRUE(v.is_object());
  EXPECT_TRUE(v.find("n")->is_null());
  EXPECT_TRUE(v.find("t")->as_bool());
  EXPECT_FALSE(v.find("f")->as_bool());
  EXPECT_EQ(v.find("x")->as_double(), -1500.0);
  EXPECT_EQ(v.find("s")->as_string(), "hi");
  ASSERT_EQ(v.find("a")->as_array().size(), 2u);
  EXPECT_TRUE(v.find("a")->as_array()[1].as_array().empty());
  EXPECT_TRUE(v.find("o")->as_object().empty());
  EXPECT_EQ(v.find("missing"), nullptr);
  EXPECT_EQ(v.find("s")->find("s"), nullptr);  // not an object
}

TEST(Json, KeepsObjectMembersInFileOrder) {
  const JsonValue v = parse_json(R"({"z":1,"a":2,"m":3})", "t");
  const auto& members = v.as_object();
  ASSERT_EQ(members.size(), 3u);
  EXPECT_EQ(members[0].first, "z");
  EXPECT_EQ(members[1].first, "a");
  EXPECT_EQ(members[2].first, "m");
  EXPECT_EQ(to_json(v), R"({"z":1,"a":2,"m":3})");
}

TEST(Json, AcceptsSurroundingWhitespaceButNoTrailingGarbage) {
  EXPECT_TRUE(parse_json(" \t\r\n{ \"a\" : [ 1 , 2 ] }\n\t \r", "t").is_object());
  EXPECT_TRUE(rejects("{} x", "t.json:1:4: expected end of input, got 'x'"));
  EXPECT_TRUE(rejects("{}{}", "expected end of input, got '{'"));
  EXPECT_TRUE(rejects("1 2", "expected end of input"));
  // Only the four JSON whitespace characters count: not a form feed, not a NUL.
  EXPECT_TRUE(rejects("{}\f", "got byte 0x0c"));
  EXPECT_TRUE(rejects(std::string_view("{}\0", 3), "got byte 0x00"));
  EXPECT_TRUE(rejects("", "expected a value, got end of input"));
  EXPECT_TRUE(rejects("   ", "expected a value, got end of input"));
}

TEST(Json, ReportsSourceLineAndColumn) {
  EXPECT_TRUE(rejects("{\n  \"a\": tru\n}", "t.json:2:8: expected 'true', got 't'"));
  EXPECT_TRUE(rejects("[1,\n2,\n]", "t.json:3:1: expected a value, got ']'"));
  try {
    parse_json("[", "config.json");
    FAIL() << "did not throw";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kParse);
    EXPECT_STREQ(e.what(), "config.json:1:2: expected a value, got end of input");
  }
}

TEST(Json, RejectsMalformedSyntax) {
  EXPECT_TRUE(rejects("[1,]", "expected a value, got ']'"));
  EXPECT_TRUE(rejects(R"({"a":1,})", "expected a string key, got '}'"));
  EXPECT_TRUE(rejects("{'a':1}", "expected a string key, got '''"));
  EXPECT_TRUE(rejects("{1:2}", "expected a string key, got '1'"));
  EXPECT_TRUE(rejects(R"({"a" 1})", "expected ':', got '1'"));
  EXPECT_TRUE(rejects("[1 2]", "expected ',' or ']', got '2'"));
  EXPECT_TRUE(rejects(R"({"a":1 "b":2})", "expected ',' or '}', got '\"'"));
  EXPECT_TRUE(rejects("nul", "expected 'null'"));
  EXPECT_TRUE(rejects("True", "expected a value, got 'T'"));
  EXPECT_TRUE(rejects("\"abc", "t.json:1:1: unterminated string"));
}

TEST(Json, DecodesEscapes) {
  EXPECT_EQ(parse_string(R"("\"\\\/\b\f\n\r\t")"), "\"\\/\b\f\n\r\t");
  EXPECT_EQ(parse_string(R"("\u0041\u00e9\u20AC")"), "A\xC3\xA9\xE2\x82\xAC");
  EXPECT_EQ(parse_string(R"("a\u0000b")"), std::string("a\0b", 3));
  EXPECT_TRUE(rejects(R"("\x")", "expected one of \" \\ / b f n r t u after a backslash"));
  EXPECT_TRUE(rejects(R"("\u12G4")", "expected 4 hex digits after \\u, got 'G'"));
  EXPECT_TRUE(rejects(R"("\u12")", "expected 4 hex digits after \\u, got '\"'"));
}

TEST(Json, JoinsSurrogatePairs) {
  // U+1F600 is D83D DE00 in UTF-16 and F0 9F 98 80 in UTF-8; U+10FFFF is the largest.
  EXPECT_EQ(parse_string(R"("\uD83D\uDE00")"), "\xF0\x9F\x98\x80");
  EXPECT_EQ(parse_string(R"("\ud83d\ude00")"), "\xF0\x9F\x98\x80");
  EXPECT_EQ(parse_string(R"("\uDBFF\uDFFF")"), "\xF4\x8F\xBF\xBF");
  EXPECT_TRUE(rejects(R"("\uDE00")", "lone low surrogate"));
  EXPECT_TRUE(rejects(R"("\uD83D")", "not followed by a low surrogate"));
  EXPECT_TRUE(rejects(R"("\uD83Dx")", "not followed by a low surrogate"));
  EXPECT_TRUE(rejects(R"("\uD83D\u0041")", "not followed by a low surrogate"));
  EXPECT_TRUE(rejects(R"("\uD83D\uD83D")", "not followed by a low surrogate"));
}

TEST(Json, ValidatesUtf8InStrings) {
  EXPECT_EQ(parse_string("\"\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80\""),
            "\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80");
  EXPECT_TRUE(rejects("\"\xC0\xAF\"", "t.json:1:2: invalid UTF-8 in string"));  // overlong '/'
  EXPECT_TRUE(rejects("\"\xE0\x80\xAF\"", "invalid UTF-8"));                    // overlong '/'
  EXPECT_TRUE(rejects("\"\xED\xA0\x80\"", "invalid UTF-8"));                    // encoded surrogate
  EXPECT_TRUE(rejects("\"\xF4\x90\x80\x80\"", "invalid UTF-8"));                // above U+10FFFF
  EXPECT_TRUE(rejects("\"\xE2\x82\"", "invalid UTF-8"));                        // truncated
  EXPECT_TRUE(rejects("\"a\x80\"", "t.json:1:3: invalid UTF-8"));  // lone continuation byte
  EXPECT_TRUE(rejects("\"\xFF\"", "invalid UTF-8"));
  EXPECT_TRUE(rejects("\xEF\xBB\xBF{}", "expected a value, got byte 0xef"));  // no BOM
}

TEST(Json, RejectsRawControlCharactersInStrings) {
  EXPECT_TRUE(rejects("\"a\nb\"", "t.json:1:3: expected a character (control characters"));
  EXPECT_TRUE(rejects("\"a\tb\"", "got a tab"));
  EXPECT_EQ(parse_string("\"a\x7f\""), "a\x7f");  // DEL is not a control character in JSON
}

TEST(Json, RejectsDuplicateKeys) {
  EXPECT_TRUE(rejects(R"({"a":1,"a":2})", "t.json:1:8: duplicate key \"a\""));
  EXPECT_TRUE(rejects(R"({"x":{"b":1,"c":2,"b":3}})", "duplicate key \"b\""));
  // Keys are compared after unescaping.
  EXPECT_TRUE(rejects(R"({"a":1,"\u0061":2})", "duplicate key \"a\""));
  EXPECT_TRUE(parse_json(R"({"a":{"a":1},"b":{"a":2}})", "t").is_object());
}

TEST(Json, LimitsNestingDepth) {
  const std::string ok = std::string(kJsonMaxDepth, '[') + std::string(kJsonMaxDepth, ']');
  EXPECT_TRUE(parse_json(ok, "t").is_array());
  const std::string deep =
      std::string(kJsonMaxDepth + 1, '[') + std::string(kJsonMaxDepth + 1, ']');
  EXPECT_TRUE(rejects(deep, "t.json:1:129: arrays and objects nested deeper than 128 levels"));
  std::string objects;
  for (int i = 0; i <= kJsonMaxDepth; ++i) objects += R"({"a":)";
  EXPECT_TRUE(rejects(objects, "nested deeper than 128"));
  // Far past the limit, the parser stops at the limit instead of overflowing the stack.
  EXPECT_TRUE(rejects(std::string(1'000'000, '['), "nested deeper than 128"));
}

TEST(Json, ParsesNumbersStrictly) {
  for (const char* ok : {"0", "-0", "7", "-12", "1.5", "0.25", "1e10", "1E-2", "-12.5e+3", "0e0"}) {
    EXPECT_TRUE(parse_json(ok, "t").is_number()) << ok;
  }
  EXPECT_TRUE(rejects("01", "expected no leading zero"));
  EXPECT_TRUE(rejects("-01", "expected no leading zero"));
  EXPECT_TRUE(rejects("-", "expected a digit, got end of input"));
  EXPECT_TRUE(rejects("-a", "expected a digit, got 'a'"));
  EXPECT_TRUE(rejects("1.", "expected a digit after '.'"));
  EXPECT_TRUE(rejects("1.e5", "expected a digit after '.'"));
  EXPECT_TRUE(rejects(".5", "expected a value, got '.'"));
  EXPECT_TRUE(rejects("+1", "expected a value, got '+'"));
  EXPECT_TRUE(rejects("1e", "expected a digit in the exponent"));
  EXPECT_TRUE(rejects("1e+", "expected a digit in the exponent"));
  EXPECT_TRUE(rejects("0x10", "expected end of input, got 'x'"));
  EXPECT_TRUE(rejects("NaN", "expected a value, got 'N'"));
  EXPECT_TRUE(rejects("-Infinity", "expected a digit, got 'I'"));
}

TEST(Json, KeepsTheNumberTokenBesideItsDouble) {
  const JsonValue v = parse_json("[1e3, 1.50, -0, 18446744073709551616, 0.1]", "t");
  const auto& a = v.as_array();
  EXPECT_EQ(a[0].number_text(), "1e3");
  EXPECT_EQ(a[0].as_double(), 1000.0);
  EXPECT_EQ(a[1].number_text(), "1.50");
  EXPECT_TRUE(std::signbit(a[2].as_double()));
  EXPECT_EQ(a[3].as_double(), 18446744073709551616.0);
  EXPECT_EQ(a[4].as_double(), 0.1);
  EXPECT_EQ(to_json(v), "[1e3,1.50,-0,18446744073709551616,0.1]");
}

TEST(Json, ReadsUint64OnlyFromPlainIntegers) {
  auto u64 = [](std::string_view text) { return parse_json(text, "t").as_uint64(); };
  EXPECT_EQ(u64("0"), 0u);
  EXPECT_EQ(u64("42"), 42u);
  EXPECT_EQ(u64("9007199254740993"), 9007199254740993u);  // 2^53 + 1: no double holds it
  EXPECT_EQ(u64("18446744073709551615"), std::numeric_limits<std::uint64_t>::max());
  EXPECT_EQ(u64("18446744073709551616"), std::nullopt);
  EXPECT_EQ(u64("99999999999999999999999"), std::nullopt);
  EXPECT_EQ(u64("-0"), std::nullopt);
  EXPECT_EQ(u64("-1"), std::nullopt);
  EXPECT_EQ(u64("1.0"), std::nullopt);
  EXPECT_EQ(u64("1e2"), std::nullopt);
  EXPECT_EQ(u64("1E2"), std::nullopt);
  EXPECT_EQ(u64("\"1\""), std::nullopt);
  EXPECT_EQ(u64("null"), std::nullopt);
}

TEST(Json, RejectsNumbersBeyondDoubleRangeAndFlushesTinyOnesToZero) {
  EXPECT_TRUE(rejects("[1e400]", "t.json:1:2: number 1e400 is beyond the range of a double"));
  EXPECT_TRUE(rejects("-1.5e309", "beyond the range"));
  EXPECT_TRUE(rejects(std::string(400, '9'), "beyond the range"));
  EXPECT_TRUE(rejects("1e99999999999999999999", "beyond the range"));
  EXPECT_EQ(parse_json("1e-400", "t").as_double(), 0.0);
  EXPECT_TRUE(std::signbit(parse_json("-1e-400", "t").as_double()));
  EXPECT_EQ(parse_json("0." + std::string(400, '0') + "1", "t").as_double(), 0.0);
  EXPECT_EQ(parse_json("1e-99999999999999999999", "t").as_double(), 0.0);
  EXPECT_EQ(parse_json("1000e-326", "t").as_double(), 1e-323);  // denormal, in range
}

TEST(Json, SerialisesCompactlyAndRoundTrips) {
  const std::string text =
      R"({"k":[null,true,false,-1.25e-7,"a\"b\\c\n\u0001é"],"o":{"x":{}},"e":[]})";
  EXPECT_EQ(to_json(parse_json(text, "t")), text);
  EXPECT_EQ(to_json(JsonValue::number(0.1)), "0.1");
  EXPECT_EQ(to_json(JsonValue::number(-0.0)), "-0");
  EXPECT_EQ(to_json(JsonValue::integer(-9007199254740993)), "-9007199254740993");
  const double third = 1.0 / 3.0;
  EXPECT_EQ(parse_json(to_json(JsonValue::number(third)), "t").as_double(), third);
  const JsonValue built = JsonValue::object(
      {{"name", JsonValue::string("tab\there")},
       {"dims", JsonValue::array({JsonValue::integer(2), JsonValue::number(1e300)})},
       {"ok", JsonValue::boolean(true)},
       {"none", JsonValue()}});
  EXPECT_EQ(to_json(built), R"({"name":"tab\there","dims":[2,1e+300],"ok":true,"none":null})");
  EXPECT_EQ(to_json(parse_json(to_json(built), "t")), to_json(built));
}

TEST(Json, BuildersRejectValuesJsonCannotHold) {
  EXPECT_TRUE(throws_error([] { JsonValue::number(std::nan("")); }, ErrorKind::kInvalidArgument,
                           "has no JSON form"));
  EXPECT_TRUE(throws_error([] { JsonValue::number(HUGE_VAL); }, ErrorKind::kInvalidArgument,
                           "has no JSON form"));
  EXPECT_TRUE(throws_error(
      [] {
        JsonValue::object({{"a", JsonValue()}, {"b", JsonValue()}, {"a", JsonValue()}});
      },
      ErrorKind::kInvalidArgument, "duplicate key \"a\""));
  EXPECT_TRUE(throws_error([] { JsonValue::number_token("01"); }, ErrorKind::kInvalidArgument,
                           "is not a JSON number"));
  EXPECT_TRUE(throws_error([] { JsonValue::number_token(""); }, ErrorKind::kInvalidArgument,
                           "is not a JSON number"));
  EXPECT_TRUE(throws_error([] { JsonValue::number_token("1e999"); }, ErrorKind::kInvalidArgument,
                           "beyond the range"));
  EXPECT_EQ(JsonValue::number_token("18446744073709551615").as_uint64(),
            std::numeric_limits<std::uint64_t>::max());
}

TEST(Json, AccessorsRejectTheWrongKind) {
  const JsonValue v = parse_json(R"({"s":"x"})", "t");
  EXPECT_TRUE(throws_error([&] { v.as_array(); }, ErrorKind::kInvalidArgument,
                           "JSON value is an object, expected an array"));
  EXPECT_TRUE(throws_error([&] { v.find("s")->as_double(); }, ErrorKind::kInvalidArgument,
                           "JSON value is a string, expected a number"));
  EXPECT_TRUE(throws_error([&] { JsonValue().as_bool(); }, ErrorKind::kInvalidArgument,
                           "JSON value is null, expected a boolean"));
}

TEST(Utf8, FindsTheFirstInvalidByte) {
  EXPECT_EQ(find_invalid_utf8(""), std::nullopt);
  EXPECT_EQ(find_invalid_utf8("plain ascii"), std::nullopt);
  EXPECT_EQ(find_invalid_utf8("\xC3\xA9\xE2\x82\xAC\xF0\x9F\x98\x80\xF4\x8F\xBF\xBF"),
            std::nullopt);
  EXPECT_EQ(find_invalid_utf8("ab\xFF"), 2u);
  EXPECT_EQ(find_invalid_utf8("\xC3\xA9\xC1\xBF"), 2u);   // overlong two-byte form
  EXPECT_EQ(find_invalid_utf8("a\xED\xBF\xBF"), 1u);      // encoded low surrogate
  EXPECT_EQ(find_invalid_utf8("a\xF0\x8F\xBF\xBF"), 1u);  // overlong four-byte form
  EXPECT_EQ(find_invalid_utf8("a\xF5\x80\x80\x80"), 1u);
  EXPECT_EQ(find_invalid_utf8("abc\xF0\x9F\x98"), 3u);  // truncated at the end
}

}  // namespace
}  // namespace erd::io
