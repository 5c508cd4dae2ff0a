// File: io/json.h
//
// A small, strict JSON (RFC 8259) document model: enough for safetensors headers and the
// JSON-inside-JSON configuration strings stored in their metadata (docs/spec/formats.md 1.2, 1.5).
// It is strict where lenient parsers are dangerous: duplicate keys, invalid UTF-8, lone
// surrogates and trailing garbage are errors, and nesting is capped at kJsonMaxDepth so
// hostile input cannot exhaust the stack. Objects keep their members in file order, and
// numbers keep the exact token they were written as, so integers beyond 2^53 (offsets,
// shapes) survive without passing through a double.
//
//   const io::JsonValue v = io::parse_json(R"({"shape":[2,3]})", "config.json");
//   const std::uint64_t rows = *v.find("shape")->as_array()[0].as_uint64();
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace erd::io {

// Arrays and objects nested deeper than this are rejected by parse_json.
inline constexpr int kJsonMaxDepth = 128;

class JsonValue {
 public:
  enum class Kind { kNull, kBool, kNumber, kString, kArray, kObject };
  using Array = std::vector<JsonValue>;
  using Member = std::pair<std::string, JsonValue>;
  using Object = std::vector<Member>;

  JsonValue() = default;  // null

  static JsonValue boolean(bool value);
  // Printed in the shortest form that reads back to the same double. JSON has no NaN or
  // infinity, so those throw kInvalidArgument.
  static JsonValue number(double value);
  static JsonValue integer(std::int64_t value);
  // A number kept exactly as written, e.g. "1e3" or "18446744073709551616". Throws
  // kInvalidArgument unless `token` is a JSON number that fits in a double.
  static JsonValue number_token(std::string_view token);
  // `value` must be valid UTF-8 for to_json to produce valid JSON.
  static JsonValue string(std::string value);
  static JsonValue array(Array items);
  // Throws kInvalidArgument on a duplicate key: parse_json would reject the output.
  static JsonValue object(Object members);

  Kind kind() const { return static_cast<Kind>(value_.index()); }
  bool is_null() const { return kind() == Kind::kNull; }
  bool is_bool() const { return kind() == Kind::kBool; }
  bool is_number() const { return kind() == Kind::kNumber; }
  bool is_string() const { return kind() == Kind::kString; }
  bool is_array() const { return kind() == Kind::kArray; }
  bool is_object() const { return kind() == Kind::kObject; }

  // These throw kInvalidArgument when the value is of another kind.
  bool as_bool() const;
  double as_double() const;
  const std::string& number_text() const;  // the token as written
  const std::string& as_string() const;
  const Array& as_array() const;
  const Object& as_object() const;

  // The number as an unsigned integer when it is written as one: digits only, no sign,
  // fraction, exponent or leading zero, and at most 2^64 - 1. nullopt otherwise, and for
  // values that are not numbers.
  std::optional<std::uint64_t> as_uint64() const;

  // The member named `key` of an object; nullptr when absent or not an object.
  const JsonValue* find(std::string_view key) const;

 private:
  struct Number {
    std::string text;
    double value = 0.0;
  };
  // The order of the alternatives matches Kind.
  std::variant<std::monostate, bool, Number, std::string, Array, Object> value_;
};

// Parses one JSON value surrounded by optional JSON whitespace (space, tab, LF, CR).
// Errors are kParse and read `<source_name>:<line>:<column>: expected ..., got ...`, with
// 1-based line and column counted in bytes.
JsonValue parse_json(std::string_view text, std::string_view source_name);

// "null", "a boolean", "a number", "a string", "an array", "an object": for messages.
std::string_view json_kind_name(JsonValue::Kind kind);

// Compact form: no whitespace, members in order, numbers as their token.
std::string to_json(const JsonValue& value);

// Reading the JSON forms erd writes (model configurations, data-set indexes): a required
// member and a non-negative integer below 2^40, each failing with kParse naming the source
// and the key.
const JsonValue& json_member(const JsonValue& obj, std::string_view key, const std::string& source);
std::int64_t json_index(const JsonValue& v, std::string_view key, const std::string& source);

// The byte offset of the first byte that is not part of a well-formed UTF-8 sequence
// (RFC 3629: no overlong forms, no surrogates, nothing above U+10FFFF); nullopt if all
// of `text` is valid.
std::optional<std::size_t> find_invalid_utf8(std::string_view text);

}  // namespace erd::io
