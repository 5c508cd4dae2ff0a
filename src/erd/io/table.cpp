#include "erd/io/table.h"

#include <array>
#include <charconv>
#include <cmath>

#include "erd/core/error.h"

namespace erd::io {

std::string to_markdown(const Table& table) {
  auto line = [](const std::vector<std::string>& cells) {
    std::string s = "|";
    for (const auto& c : cells) s += " " + c + " |";
    return s + "\n";
  };
  std::string out = line(table.header);
  out += "|";
  // Columns headed by a number (horizons, counts) hold numbers: right-aligned.
  for (const auto& h : table.header) {
    const bool numeric = !h.empty() && h.find_first_not_of("0123456789.") == std::string::npos;
    out += numeric ? "---:|" : "---|";
  }
  out += "\n";
  for (const auto& r : table.rows) out += line(r);
  return out;
}

std::string to_csv(const Table& table) {
  auto cell = [](const std::string& c) {
    if (c.find_first_of(",\"\n\r") == std::string::npos) return c;
    std::string q = "\"";
    for (char ch : c) {
      if (ch == '"') q += '"';
      q += ch;
    }
    return q + "\"";
  };
  auto line = [&](const std::vector<std::string>& cells) {
    std::string s;
    for (std::size_t i = 0; i < cells.size(); ++i) s += (i ? "," : "") + cell(cells[i]);
    return s + "\n";
  };
  std::string out = line(table.header);
  for (const auto& r : table.rows) out += line(r);
  return out;
}

std::string format_fixed(double value, int decimals) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  std::array<char, 64> buf{};
  const auto [end, ec] =
      std::to_chars(buf.data(), buf.data() + buf.size(), value, std::chars_format::fixed, decimals);
  ERD_CHECK(ec == std::errc(), ErrorKind::kInternal, "format_fixed: value does not fit");
  return std::string(buf.data(), end);
}

std::string format_shortest(double value) {
  if (!std::isfinite(value)) return std::isnan(value) ? "nan" : (value > 0 ? "inf" : "-inf");
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), value);
  ERD_CHECK(ec == std::errc(), ErrorKind::kInternal, "format_shortest: value does not fit");
  return std::string(buf.data(), end);
}

std::string json_string(std::string_view s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\r':
        out += "\\r";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          static const char* hex = "0123456789abcdef";
          out += "\\u00";
          out += hex[(c >> 4) & 0xf];
          out += hex[c & 0xf];
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

Table parse_csv(std::string_view text, std::string_view source) {
  Table table;
  std::size_t pos = 0, line = 1;
  bool header_seen = false;
  while (pos < text.size()) {
    if (!header_seen && text[pos] == '#') {  // provenance lines
      const std::size_t nl = text.find('\n', pos);
      pos = nl == std::string_view::npos ? text.size() : nl + 1;
      ++line;
      continue;
    }
    const std::size_t row_line = line;
    std::vector<std::string> cells(1);
    bool quoted = false, ended = false;
    while (pos < text.size() && !ended) {
      const char c = text[pos++];
      if (quoted) {
        if (c == '"') {
          if (pos < text.size() && text[pos] == '"') {
            cells.back() += '"';
            ++pos;
          } else {
            quoted = false;
          }
        } else {
          if (c == '\n') ++line;
          cells.back() += c;
        }
      } else if (c == '"' && cells.back().empty()) {
        quoted = true;
      } else if (c == ',') {
        cells.emplace_back();
      } else if (c == '\n') {
        ended = true;
        ++line;
      } else if (c != '\r' || (pos < text.size() && text[pos] != '\n')) {
        cells.back() += c;
      }
    }
    ERD_CHECK(!quoted, ErrorKind::kParse, source, ":", row_line, ": a quoted cell is not closed");
    if (cells.size() == 1 && cells[0].empty()) continue;  // blank line
    if (!header_seen) {
      table.header = std::move(cells);
      header_seen = true;
      continue;
    }
    ERD_CHECK(cells.size() == table.header.size(), ErrorKind::kParse, source, ":", row_line,
              ": expected ", table.header.size(), " cells as in the header, got ", cells.size());
    table.rows.push_back(std::move(cells));
  }
  ERD_CHECK(header_seen, ErrorKind::kParse, source, ": no header line");
  return table;
}

}  // namespace erd::io
