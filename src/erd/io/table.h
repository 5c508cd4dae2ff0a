// File: io/table.h
//
// A plain text table (header + rows of cells) and its Markdown and CSV forms, plus
// locale-independent number formatting: results files must read the same on every
// machine, so numbers never go through printf's locale.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace erd::io {

struct Table {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
};

std::string to_markdown(const Table& table);
// RFC 4180: cells with a comma, quote or newline are quoted, quotes doubled.
std::string to_csv(const Table& table);
// The reverse of to_csv, for erd's own CSV files: lines starting with '#' before the header
// (provenance) are skipped, CRLF is accepted, and a row whose cell count differs from the
// header's, or an unterminated quote, throws kParse naming `source` and the line.
Table parse_csv(std::string_view text, std::string_view source);

// Fixed-point with `decimals` digits after the point, C locale ("0.39", "-1.50").
std::string format_fixed(double value, int decimals);
// Shortest form that reads back to the same double (for CSV and JSON).
std::string format_shortest(double value);
// A JSON string literal, quotes included.
std::string json_string(std::string_view s);

}  // namespace erd::io
