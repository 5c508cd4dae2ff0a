#include "erd/data/expmap_reader.h"

#include <fcntl.h>
#include <unistd.h>
#include <zstd.h>
#include <zstd_errors.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <memory>

#include <sys/mman.h>
#include <sys/stat.h>

#include "erd/core/error.h"
#include "erd/core/memory.h"

namespace erd::data {
namespace {

// Exact powers of ten in double (10^22 is the largest exactly representable one).
constexpr double kPow10[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                             1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};

bool is_digit(char c) { return static_cast<unsigned char>(c - '0') < 10; }

// SWAR digit handling on 8 ASCII bytes, first character in the lowest byte (the
// technique of simdjson and fast_float, Lemire 2018).
bool all_digits8(std::uint64_t v) {
  return ((v & 0xF0F0F0F0F0F0F0F0ull) |
          (((v + 0x0606060606060606ull) & 0xF0F0F0F0F0F0F0F0ull) >> 4)) == 0x3333333333333333ull;
}
std::uint64_t parse_digits8(std::uint64_t v) {
  constexpr std::uint64_t kMask = 0x000000FF000000FFull;
  constexpr std::uint64_t kMul1 = 0x000F424000000064ull;  // 100 + (1000000 << 32)
  constexpr std::uint64_t kMul2 = 0x0000271000000001ull;  // 1 + (10000 << 32)
  v -= 0x3030303030303030ull;
  v = (v * 10) + (v >> 8);
  return (((v & kMask) * kMul1) + (((v >> 16) & kMask) * kMul2)) >> 32;
}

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
  throw Error(
      ErrorKind::kParse,
      detail::concat(ctx.source, ":", ctx.line, ": ", what,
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
  // Branch-free sign: in motion data the sign is a coin flip, which a branch mispredicts.
  const bool negative = *p == '-';
  p += static_cast<int>(negative) | static_cast<int>(*p == '+');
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
    // The release writes exactly 7 decimals: take them in one 8-byte step when they are
    // followed by a non-digit (the separator), and fall through to the loop otherwise.
    if (std::endian::native == std::endian::little && end - p >= 8 && !is_digit(p[7])) {
      std::uint64_t chunk = 0;
      std::memcpy(&chunk, p, 8);
      // Drop the separator byte (the highest, little-endian) and put a leading '0' in
      // front, so the 8 bytes read as the 7 digits' value.
      chunk = (chunk << 8) | 0x30;
      if (all_digits8(chunk)) {
        m = m * 10000000 + parse_digits8(chunk);
        p += 7;
      }
    }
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
    // The data are float32 (as the reference loads them): a finite double beyond float's
    // range would become infinite.
    if (std::isinf(static_cast<float>(v))) {
      fail(ctx, detail::concat("column ", n + 1, ": value ", v, " is out of the range of a float"));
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
  // Whether the last line had its line break (a file cut off mid-line has none).
  const bool last_terminated = end < text.data() + text.size() && (*end == '\n' || *end == '\r');
  ERD_CHECK(end > p, ErrorKind::kParse, source_name, ": empty file, expected lines of ",
            cols > 0 ? std::to_string(cols) : std::string("comma-separated"), " values");
  const char* first_nl =
      static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
  if (cols < 0)
    cols = std::count(p, first_nl ? first_nl : end, ',') + 1;  // the first line fixes the width
  // Size the buffer from the first line's length (lines of one file are nearly equal in
  // length) rather than counting lines, which would read the whole text twice.
  const std::size_t first_len = static_cast<std::size_t>((first_nl ? first_nl : end) - p) + 1;
  const std::size_t rows_guess = static_cast<std::size_t>(end - p) / first_len * 9 / 8 + 8;
  FloatBuffer values;  // not zeroed: every value is parsed
  // Never more than the text can hold (a value takes at least two bytes, "0,"): a file with
  // one enormous first line must not reserve nine times its size.
  const std::size_t text_values = static_cast<std::size_t>(end - p) / 2 + 1;
  values.reserve(std::min(rows_guess * static_cast<std::size_t>(cols), text_values));
  Index rows = 0;
  while (p < end) {
    const char* nl =
        static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    const char* line_end = nl ? nl : end;
    const char* next = nl ? nl + 1 : end;
    if (line_end > p && line_end[-1] == '\r') --line_end;
    const LineContext ctx{source_name, rows + 1, nl == nullptr && !last_terminated};
    const std::size_t at = values.size();
    values.resize(at + static_cast<std::size_t>(cols));
    const Index n = parse_line(p, line_end, values.data() + at, cols, ctx);
    if (n != cols) fail(ctx, detail::concat("expected ", cols, " comma-separated values, got ", n));
    ++rows;
    p = next;
  }
  return Frames(rows, cols, std::move(values));
}

TextBuffer decompress_zstd(std::string_view raw, std::string_view name, std::size_t max_bytes) {
  // The frame header records the size when the file was compressed in one go (the zstd
  // CLI does): then one call decodes into an exact buffer. That size is outside input, so
  // it is trusted only up to the limit; several frames, frames without a size, or a size
  // that the data does not fill take the streaming path, which grows with what actually
  // decompresses.
  const unsigned long long size = ZSTD_getFrameContentSize(raw.data(), raw.size());
  ERD_CHECK(size != ZSTD_CONTENTSIZE_ERROR, ErrorKind::kParse, name,
            ": not a zstd file (bad frame header)");
  ERD_CHECK(size == ZSTD_CONTENTSIZE_UNKNOWN || size <= max_bytes, ErrorKind::kParse, name,
            ": the zstd header announces ", size, " bytes, more than the ", max_bytes,
            "-byte limit of a motion text");
  // No zstd data expands more than 32768-fold (a 4-byte RLE block holds at most 128 KiB), so
  // a larger announcement is a lie, found before a buffer is sized from it.
  ERD_CHECK(size == ZSTD_CONTENTSIZE_UNKNOWN || size / 32768 <= raw.size(), ErrorKind::kParse, name,
            ": the zstd header announces ", size, " bytes, more than ", raw.size(),
            " bytes of zstd data can hold (corrupt or truncated)");
  std::unique_ptr<ZSTD_DCtx, std::size_t (*)(ZSTD_DCtx*)> ctx(ZSTD_createDCtx(), &ZSTD_freeDCtx);
  // The streaming decoder allocates the window the frame header asks for; a window larger
  // than the output limit (or zstd's default 2^27) is refused instead.
  int window_log = 10;
  while (window_log < 27 && (std::size_t{1} << window_log) < max_bytes) ++window_log;
  ZSTD_DCtx_setParameter(ctx.get(), ZSTD_d_windowLogMax, window_log);
  TextBuffer out;
  if (size != ZSTD_CONTENTSIZE_UNKNOWN && size > 0) {
    out.data.reset(new char[size]);
    const std::size_t got =
        ZSTD_decompressDCtx(ctx.get(), out.data.get(), size, raw.data(), raw.size());
    if (!ZSTD_isError(got) && got == size) {
      out.size = size;
      return out;
    }
    ERD_CHECK(ZSTD_isError(got) && ZSTD_getErrorCode(got) == ZSTD_error_dstSize_tooSmall,
              ErrorKind::kParse, name, ": corrupt or truncated zstd data",
              ZSTD_isError(got) ? std::string(": ") + ZSTD_getErrorName(got) : std::string());
    ZSTD_DCtx_reset(ctx.get(), ZSTD_reset_session_only);
  }
  std::string text;
  ZSTD_inBuffer in{raw.data(), raw.size(), 0};
  const std::size_t chunk_size = ZSTD_DStreamOutSize();
  std::unique_ptr<char[]> chunk(new char[chunk_size]);  // not zeroed: zstd writes before we read
  std::size_t left = 1;
  while (in.pos < in.size || left != 0) {
    ZSTD_outBuffer buf{chunk.get(), chunk_size, 0};
    left = ZSTD_decompressStream(ctx.get(), &buf, &in);
    ERD_CHECK(!ZSTD_isError(left), ErrorKind::kParse, name,
              ": corrupt zstd data: ", ZSTD_getErrorName(left));
    ERD_CHECK(buf.pos > 0 || in.pos < in.size || left == 0, ErrorKind::kParse, name,
              ": truncated zstd data (the last frame is incomplete)");
    ERD_CHECK(text.size() + buf.pos <= max_bytes, ErrorKind::kParse, name,
              ": decompresses to more than the ", max_bytes, "-byte limit of a motion text");
    text.append(chunk.get(), buf.pos);
  }
  out.data.reset(new char[text.size()]);
  std::memcpy(out.data.get(), text.data(), text.size());
  out.size = text.size();
  return out;
}

namespace {

// The bytes of a file without copies: plain files are mapped (the parser reads the page
// cache directly), .zst files are decompressed once into an uninitialised buffer.
class FileText {
 public:
  explicit FileText(const std::filesystem::path& path);
  ~FileText();
  FileText(const FileText&) = delete;
  FileText& operator=(const FileText&) = delete;
  std::string_view view() const { return text_; }

 private:
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  TextBuffer decompressed_;
  std::string_view text_;
};

FileText::FileText(const std::filesystem::path& path) {
  const std::string name = path.string();
  const int fd = ::open(name.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) {
    const int err = errno;
    ERD_CHECK(err != ENOENT, ErrorKind::kNotFound, name, ": no such file");
    throw Error(ErrorKind::kIo, detail::concat(name, ": cannot open: ", std::strerror(err)));
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(ErrorKind::kIo, detail::concat(name, ": not a regular file"));
  }
  map_size_ = static_cast<std::size_t>(st.st_size);
  if (map_size_ > 0) {
    map_ = ::mmap(nullptr, map_size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
    if (map_ == MAP_FAILED) {
      map_ = nullptr;
      const int err = errno;
      ::close(fd);
      throw Error(ErrorKind::kIo, detail::concat(name, ": cannot map: ", std::strerror(err)));
    }
    ::madvise(map_, map_size_, MADV_SEQUENTIAL);
  }
  ::close(fd);
  const std::string_view raw(static_cast<const char*>(map_), map_size_);
  if (path.extension() != ".zst") {
    text_ = raw;
    return;
  }
  decompressed_ = decompress_zstd(raw, name);
  text_ = decompressed_.view();
}

FileText::~FileText() {
  if (map_) ::munmap(map_, map_size_);
}

}  // namespace

std::string read_text_file(const std::filesystem::path& path) {
  return std::string(FileText(path).view());
}

Frames read_expmap_file(const std::filesystem::path& path, Index cols) {
  const FileText text(path);
  return parse_expmap_text(text.view(), path.string(), cols);
}

}  // namespace erd::data
