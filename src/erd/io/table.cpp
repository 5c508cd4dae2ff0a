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

}  // namespace erd::io
