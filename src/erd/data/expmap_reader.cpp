#include "erd/data/expmap_reader.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>

#include <zstd.h>

#include "erd/core/error.h"

namespace erd::data {
namespace {

// Exact powers of ten in double (10^22 is the largest exactly representable one).
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

std::string describe_token(const char* p, const char* line_end) {
  const char* e = p;
  while (e < line_end && *e != ',' && e - p < 24) ++e;
  return std::string(p, e);
}

struct LineContext {
  std::string_view source;
  Index line;
  bool unterminated;  // the last line, with no newline: a cut-off file looks like this
};

[[noreturn]] void fail(const LineContext& ctx, const std::string& what) {
  throw Error(ErrorKind::kParse, detail::concat(ctx.source, ":", ctx.line, ": ", what,
                                                ctx.unterminated ? " (the file ends inside this line: truncated?)" : ""));
}

// Parses one decimal at p (which is < end). Returns the position after it.
//
// Fast path (Clinger): with at most 19 significant digits, no exponent, a mantissa m below
// 2^53 and k <= 22 fraction digits, m and 10^k are exact doubles and one IEEE division
// gives the correctly rounded value, the same as strtod. Anything else goes to
// std::from_chars, which is also correctly rounded.
const char* parse_number(const char* p, const char* end, double* out, const LineContext& ctx,
                         Index column) {
  const char* token = p;
  bool negative = false;
  if (*p == '-' || *p == '+') {
    negative = *p == '-';
    ++p;
  }
  const char* digits_begin = p;
  std::uint64_t m = 0;
  int digits = 0;
  while (p < end && is_digit(*p)) {
    m = m * 10 + static_cast<std::uint64_t>(*p - '0');
    ++p;
    ++digits;
  }
  int frac = 0;
  if (p < end && *p == '.') {
    ++p;
    const char* frac_begin = p;
    while (p < end && is_digit(*p)) {
      m = m * 10 + static_cast<std::uint64_t>(*p - '0');
      ++p;
    }
    frac = static_cast<int>(p - frac_begin);
    digits += frac;
  }
  if (digits == 0) {
    const std::string tok = describe_token(token, end);
    const char c = digits_begin < end ? static_cast<char>(*digits_begin | 0x20) : '\0';
    if (c == 'n' || c == 'i') {
      fail(ctx, detail::concat("column ", column + 1, ": expected a finite number, got \"", tok,
                               "\" (NaN and Inf are not allowed)"));
    }
    fail(ctx, detail::concat("column ", column + 1, ": expected a number, got \"", tok, "\""));
  }
  const bool has_exponent = p < end && (*p == 'e' || *p == 'E');
  if (!has_exponent && digits <= 19 && m < (std::uint64_t{1} << 53) && frac <= 22) {
    const double v = static_cast<double>(m) / kPow10[frac];
    *out = negative ? -v : v;
    return p;
  }
  // Slow path: from_chars takes no leading '+'.
  const char* start = *token == '+' ? token + 1 : token;
  double v = 0.0;
  const auto [next, ec] = std::from_chars(start, end, v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc() && !std::isfinite(v))) {
    fail(ctx, detail::concat("column ", column + 1, ": value \"", describe_token(token, end),
                             "\" is out of the range of a double"));
  }
  if (ec != std::errc()) {
    fail(ctx, detail::concat("column ", column + 1, ": expected a number, got \"",
                             describe_token(token, end), "\""));
  }
  *out = v;
  return next;
}

bool is_blank(char c) { return c == ' ' || c == '\t'; }

// Parses the values of one line [p, line_end) into out (which has room for `cols` values
// when cols > 0). Returns the number of values found.
Index parse_line(const char* p, const char* line_end, float* out, Index cols,
                 const LineContext& ctx) {
  Index n = 0;
  while (true) {
    while (p < line_end && is_blank(*p)) ++p;
    if (p == line_end) {
      fail(ctx, n == 0 ? std::string("expected a number, got an empty line")
                       : detail::concat("column ", n + 1, ": expected a number after ','"));
    }
    double v = 0.0;
    p = parse_number(p, line_end, &v, ctx, n);
    if (cols > 0 && n >= cols) {
      // Count the rest for the message, without storing.
      Index extra = 1;
      for (const char* q = p; q < line_end; ++q) extra += *q == ',';
      fail(ctx, detail::concat("expected ", cols, " comma-separated values, got ", cols + extra));
    }
    out[n++] = static_cast<float>(v);
    while (p < line_end && is_blank(*p)) ++p;
    if (p == line_end) return n;
    if (*p != ',') {
      fail(ctx, detail::concat("column ", n, ": expected ',' or end of line after a number, got \"",
                               describe_token(p, line_end), "\""));
    }
    ++p;
  }
}

}  // namespace

Frames parse_expmap_text(std::string_view text, std::string_view source_name, Index cols) {
  const char* p = text.data();
  const char* end = p + text.size();
  // Trailing blank lines (and a final newline) are not frames.
  while (end > p && (end[-1] == '\n' || end[-1] == '\r' || is_blank(end[-1]))) --end;
  ERD_CHECK(end > p, ErrorKind::kParse, source_name, ": empty file, expected lines of ",
            cols > 0 ? std::to_string(cols) : std::string("comma-separated"), " values");

  std::vector<float> values;
  std::vector<float> line_buffer;
  if (cols > 0) {
    // A Human3.6M line is about 10.6 bytes per value; reserving avoids regrowth.
    values.reserve(static_cast<std::size_t>(text.size() / 10 + static_cast<std::size_t>(cols)));
  }
  Index line = 0;
  Index rows = 0;
  while (p < end) {
    ++line;
    const char* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* line_end = nl ? nl : end;
    const char* next = nl ? nl + 1 : end;
    if (line_end > p && line_end[-1] == '\r') --line_end;
    const LineContext ctx{source_name, line, nl == nullptr};
    if (cols < 0) {
      // First line fixes the width.
      Index commas = 0;
      for (const char* q = p; q < line_end; ++q) commas += *q == ',';
      cols = commas + 1;
      values.reserve(static_cast<std::size_t>(text.size() / 10 + static_cast<std::size_t>(cols)));
    }
    const std::size_t at = values.size();
    values.resize(at + static_cast<std::size_t>(cols));
    const Index n = parse_line(p, line_end, values.data() + at, cols, ctx);
    if (n != cols) {
      fail(ctx, detail::concat("expected ", cols, " comma-separated values, got ", n));
    }
    ++rows;
    p = next;
  }
  return Frames(rows, cols, std::move(values));
}

std::string read_text_file(const std::filesystem::path& path) {
  const std::string name = path.string();
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(name.c_str(), "rb"), &std::fclose);
  if (!file) {
    ERD_CHECK(std::filesystem::exists(path), ErrorKind::kNotFound, name, ": no such file");
    throw Error(ErrorKind::kIo, detail::concat(name, ": cannot open: ", std::strerror(errno)));
  }
  std::string raw;
  std::fseek(file.get(), 0, SEEK_END);
  const long size = std::ftell(file.get());
  ERD_CHECK(size >= 0, ErrorKind::kIo, name, ": cannot determine the file size");
  std::fseek(file.get(), 0, SEEK_SET);
  raw.resize(static_cast<std::size_t>(size));
  ERD_CHECK(std::fread(raw.data(), 1, raw.size(), file.get()) == raw.size(), ErrorKind::kIo, name,
            ": read failed");
  if (path.extension() != ".zst") return raw;

  // Streaming decompression: it works whether or not the frame header records the size.
  std::string text;
  const unsigned long long expected = ZSTD_getFrameContentSize(raw.data(), raw.size());
  ERD_CHECK(expected != ZSTD_CONTENTSIZE_ERROR, ErrorKind::kParse, name,
            ": not a zstd file (bad frame header)");
  if (expected != ZSTD_CONTENTSIZE_UNKNOWN) text.reserve(static_cast<std::size_t>(expected));
  std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> ctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  ZSTD_inBuffer in{raw.data(), raw.size(), 0};
  std::vector<char> chunk(ZSTD_DStreamOutSize());
  std::size_t last = 1;
  while (in.pos < in.size) {
    ZSTD_outBuffer out{chunk.data(), chunk.size(), 0};
    last = ZSTD_decompressStream(ctx.get(), &out, &in);
    ERD_CHECK(!ZSTD_isError(last), ErrorKind::kParse, name, ": corrupt zstd data: ",
              ZSTD_getErrorName(last));
    text.append(chunk.data(), out.pos);
  }
  // Drain what the decoder still holds for the last frame.
  while (last != 0) {
    ZSTD_outBuffer out{chunk.data(), chunk.size(), 0};
    last = ZSTD_decompressStream(ctx.get(), &out, &in);
    ERD_CHECK(!ZSTD_isError(last), ErrorKind::kParse, name, ": corrupt zstd data: ",
              ZSTD_getErrorName(last));
    ERD_CHECK(out.pos > 0 || last == 0, ErrorKind::kParse, name,
              ": truncated zstd data (the last frame is incomplete)");
    text.append(chunk.data(), out.pos);
  }
  return text;
}

Frames read_expmap_file(const std::filesystem::path& path, Index cols) {
  const std::string text = read_text_file(path);
  return parse_expmap_text(text, path.string(), cols);
}

}  // namespace erd::data
