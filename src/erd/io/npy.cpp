#include "erd/io/npy.h"

#include <zlib.h>

#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <set>

#include "erd/core/error.h"
#include "erd/io/atomic_file.h"

namespace erd::io {

// The raw data is copied with memcpy: on a big-endian host every value would need a swap,
// and no such host builds erd.
static_assert(std::endian::native == std::endian::little,
              "io/npy.cpp assumes a little-endian host");

namespace {

constexpr std::string_view kMagic = "\x93NUMPY";
// numpy pads the header so that the data starts on a multiple of 64 bytes (format.py,
// ARRAY_ALIGN), and leaves room for the first dimension to grow to 21 digits
// (GROWTH_AXIS_MAX_DIGITS); both are copied so that our files are np.save's bytes.
constexpr std::size_t kAlign = 64;
constexpr std::size_t kGrowthDigits = 21;
// No array erd exchanges comes near this; it keeps n * 8 far from overflow.
constexpr Index kMaxValues = Index{1} << 56;
constexpr std::uint32_t kZip32Max = 0xFFFFFFFFu;

std::size_t itemsize(NpyDtype d) { return d == NpyDtype::kFloat32 ? 4 : 8; }

Index checked_count(const std::vector<Index>& shape, const std::string& what) {
  Index n = 1;
  for (Index d : shape) {
    ERD_CHECK(d >= 0, ErrorKind::kInvalidArgument, what, ": negative dimension ", d);
    ERD_CHECK(d == 0 || n <= kMaxValues / d, ErrorKind::kInvalidArgument, what,
              ": more than 2^56 values");
    n *= d;
  }
  return n;
}

std::string shape_tuple(const std::vector<Index>& shape) {
  // Python's repr of a tuple: "()", "(3,)", "(2, 3)".
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(shape[i]);
  }
  if (shape.size() == 1) s += ",";
  return s + ")";
}

// The header's Python dict literal, as numpy writes it and as it may be written by hand:
// exactly the keys 'descr', 'fortran_order' and 'shape', single- or double-quoted strings,
// True/False, a tuple of non-negative integers, optional trailing commas, spaces and a final
// newline.
struct Header {
  std::string descr;
  bool fortran_order = false;
  std::vector<Index> shape;
};

class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& source) : s_(text), source_(source) {}

  Header parse() {
    Header h;
    std::set<std::string> seen;
    expect('{');
    while (true) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = string_literal();
      ERD_CHECK(seen.insert(key).second, ErrorKind::kParse, source_, ": header key '", key,
                "' given twice");
      expect(':');
      skip_space();
      if (key == "descr") {
        h.descr = string_literal();
      } else if (key == "fortran_order") {
        h.fortran_order = boolean();
      } else if (key == "shape") {
        h.shape = tuple();
      } else {
        fail("unexpected header key '" + key + "'; expected descr, fortran_order and shape");
      }
      skip_space();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      ERD_CHECK(peek() == '}', ErrorKind::kParse, source_, ": header: expected ',' or '}' at ",
                "byte ", i_, " of the header dict");
    }
    ++i_;
    skip_space();
    ERD_CHECK(i_ == s_.size(), ErrorKind::kParse, source_,
              ": header: unexpected characters after the dict's closing '}'");
    ERD_CHECK(seen.size() == 3, ErrorKind::kParse, source_,
              ": header lacks one of descr, fortran_order and shape");
    return h;
  }

 private:
  [[noreturn]] void fail(const std::string& what) const {
    throw Error(ErrorKind::kParse, source_ + ": header: " + what);
  }
  char peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void skip_space() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\n' || s_[i_] == '\t')) ++i_;
  }
  void expect(char c) {
    skip_space();
    if (peek() != c) fail(std::string("expected '") + c + "' at byte " + std::to_string(i_));
    ++i_;
  }
  std::string string_literal() {
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted string at byte " + std::to_string(i_));
    const std::size_t end = s_.find(q, i_ + 1);
    if (end == std::string_view::npos) fail("unterminated string");
    std::string out(s_.substr(i_ + 1, end - i_ - 1));
    i_ = end + 1;
    return out;
  }
  bool boolean() {
    for (const auto& [word, value] : {std::pair{"True", true}, std::pair{"False", false}}) {
      const std::string_view w = word;
      if (s_.substr(i_, w.size()) == w) {
        i_ += w.size();
        return value;
      }
    }
    fail("fortran_order: expected True or False");
  }
  std::vector<Index> tuple() {
    expect('(');
    std::vector<Index> out;
    while (true) {
      skip_space();
      if (peek() == ')') break;
      Index v = 0;
      const std::size_t start = i_;
      while (peek() >= '0' && peek() <= '9') {
        ERD_CHECK(v <= (kMaxValues - 9) / 10, ErrorKind::kParse, source_,
                  ": header: a dimension of the shape is too large");
        v = 10 * v + (s_[i_++] - '0');
      }
      if (i_ == start) fail("shape: expected a non-negative integer at byte " + std::to_string(i_));
      out.push_back(v);
      skip_space();
      if (peek() == ',') {
        ++i_;
        continue;
      }
      if (peek() != ')') fail("shape: expected ',' or ')' at byte " + std::to_string(i_));
    }
    ++i_;
    return out;
  }

  std::string_view s_;
  const std::string& source_;
  std::size_t i_ = 0;
};

// Little-endian fields of a zip archive, bounds-checked: a truncated archive is an error
// naming the record being read, never a read past the end.
class Bytes {
 public:
  Bytes(std::string_view b, const std::string& source) : b_(b), source_(source) {}
  std::uint64_t le(std::size_t offset, int width, const char* what) const {
    ERD_CHECK(offset <= b_.size() && static_cast<std::size_t>(width) <= b_.size() - offset,
              ErrorKind::kParse, source_, ": truncated zip archive (", what, " at byte ", offset,
              " of ", b_.size(), ")");
    std::uint64_t v = 0;
    for (int k = width - 1; k >= 0; --k)
      v = (v << 8) | static_cast<unsigned char>(b_[offset + static_cast<std::size_t>(k)]);
    return v;
  }
  std::string_view range(std::uint64_t offset, std::uint64_t size, const char* what) const {
    ERD_CHECK(offset <= b_.size() && size <= b_.size() - offset, ErrorKind::kParse, source_,
              ": truncated zip archive (", what, ": ", size, " bytes at byte ", offset, " of ",
              b_.size(), ")");
    return b_.substr(offset, size);
  }
  std::size_t size() const { return b_.size(); }

 private:
  std::string_view b_;
  const std::string& source_;
};

void put_le(std::string& out, std::uint64_t v, int width) {
  for (int k = 0; k < width; ++k) out += static_cast<char>((v >> (8 * k)) & 0xFF);
}

std::uint32_t crc_of(std::string_view data) {
  uLong crc = crc32(0L, Z_NULL, 0);
  // zlib takes the length as uInt: feed it in pieces below 4 GiB.
  for (std::size_t done = 0; done < data.size();) {
    const std::size_t n = std::min<std::size_t>(data.size() - done, 1u << 30);
    crc = crc32(crc, reinterpret_cast<const Bytef*>(data.data() + done), static_cast<uInt>(n));
    done += n;
  }
  return static_cast<std::uint32_t>(crc);
}

std::string inflate_raw(std::string_view in, std::uint64_t expected, const std::string& what) {
  std::string out(expected, '\0');
  z_stream z{};
  // Negative window bits: a raw deflate stream, as zip stores it (no zlib header).
  ERD_CHECK(inflateInit2(&z, -MAX_WBITS) == Z_OK, ErrorKind::kInternal, what,
            ": zlib inflateInit2 failed");
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
  z.avail_in = static_cast<uInt>(std::min<std::size_t>(in.size(), kZip32Max));
  z.next_out = reinterpret_cast<Bytef*>(out.data());
  z.avail_out = static_cast<uInt>(std::min<std::uint64_t>(expected, kZip32Max));
  const int rc = inflate(&z, Z_FINISH);
  const std::uint64_t produced = z.total_out;
  inflateEnd(&z);
  ERD_CHECK(rc == Z_STREAM_END && produced == expected, ErrorKind::kParse, what,
            ": the deflate stream is corrupt or does not hold the ", expected,
            " bytes the archive lists (zlib: ", rc == Z_STREAM_END ? "ended early" : "error ",
            rc == Z_STREAM_END ? "" : std::to_string(rc), ")");
  return out;
}

struct CentralEntry {
  std::string name;
  std::uint16_t flags = 0, method = 0;
  std::uint32_t crc = 0;
  std::uint64_t compressed = 0, uncompressed = 0, local_offset = 0;
};

// The central directory's entries (APPNOTE 4.3.12-4.3.16), with zip64 sizes and offsets.
std::vector<CentralEntry> central_directory(const Bytes& b, const std::string& source) {
  ERD_CHECK(b.size() >= 22, ErrorKind::kParse, source, ": ", b.size(),
            " bytes, too short for a zip archive (an .npz is one)");
  // The end record sits in the last 22 + 65535 bytes (its comment is at most 65535 long).
  std::size_t eocd = std::string_view::npos;
  const std::size_t lowest = b.size() > 22 + 65535 ? b.size() - 22 - 65535 : 0;
  for (std::size_t at = b.size() - 22 + 1; at-- > lowest;) {
    if (b.le(at, 4, "end record") == 0x06054b50) {
      eocd = at;
      break;
    }
  }
  ERD_CHECK(eocd != std::string_view::npos, ErrorKind::kParse, source,
            ": no zip end-of-central-directory record; expected an .npz (zip) archive");
  std::uint64_t entries = b.le(eocd + 10, 2, "end record");
  std::uint64_t cd_offset = b.le(eocd + 16, 4, "end record");
  if (entries == 0xFFFF || cd_offset == kZip32Max) {
    ERD_CHECK(eocd >= 20 && b.le(eocd - 20, 4, "zip64 locator") == 0x07064b50, ErrorKind::kParse,
              source, ": the end record points to a zip64 record that is not there");
    const std::uint64_t z64 = b.le(eocd - 20 + 8, 8, "zip64 locator");
    ERD_CHECK(b.le(z64, 4, "zip64 end record") == 0x06064b50, ErrorKind::kParse, source,
              ": no zip64 end record at byte ", z64);
    entries = b.le(z64 + 32, 8, "zip64 end record");
    cd_offset = b.le(z64 + 48, 8, "zip64 end record");
  }
  std::vector<CentralEntry> out;
  std::uint64_t at = cd_offset;
  for (std::uint64_t e = 0; e < entries; ++e) {
    ERD_CHECK(b.le(at, 4, "central directory") == 0x02014b50, ErrorKind::kParse, source,
              ": central directory entry ", e, " at byte ", at, " has no entry signature");
    CentralEntry c;
    c.flags = static_cast<std::uint16_t>(b.le(at + 8, 2, "central directory"));
    c.method = static_cast<std::uint16_t>(b.le(at + 10, 2, "central directory"));
    c.crc = static_cast<std::uint32_t>(b.le(at + 16, 4, "central directory"));
    c.compressed = b.le(at + 20, 4, "central directory");
    c.uncompressed = b.le(at + 24, 4, "central directory");
    const std::uint64_t name_len = b.le(at + 28, 2, "central directory");
    const std::uint64_t extra_len = b.le(at + 30, 2, "central directory");
    const std::uint64_t comment_len = b.le(at + 32, 2, "central directory");
    c.local_offset = b.le(at + 42, 4, "central directory");
    c.name = std::string(b.range(at + 46, name_len, "entry name"));
    // Zip64 extra field (id 1): the 8-byte values of the fields saturated above, in order.
    const std::string_view extra = b.range(at + 46 + name_len, extra_len, "extra field");
    const Bytes x(extra, source);
    for (std::size_t p = 0; p + 4 <= extra.size();) {
      const std::uint64_t id = x.le(p, 2, "extra field");
      const std::uint64_t len = x.le(p + 2, 2, "extra field");
      if (id == 1) {
        std::size_t q = p + 4;
        for (std::uint64_t* field : {&c.uncompressed, &c.compressed, &c.local_offset}) {
          if (*field != kZip32Max) continue;
          *field = x.le(q, 8, "zip64 extra field");
          q += 8;
        }
      }
      p += 4 + len;
    }
    out.push_back(std::move(c));
    at += 46 + name_len + extra_len + comment_len;
  }
  return out;
}

}  // namespace

NpyArray NpyArray::from_f32(std::vector<Index> shape, std::vector<float> values) {
  const Index n = checked_count(shape, "NpyArray::from_f32");
  ERD_CHECK(static_cast<Index>(values.size()) == n, ErrorKind::kShape,
            "NpyArray::from_f32: ", values.size(), " values for shape ", shape_tuple(shape),
            ", expected ", n);
  NpyArray a;
  a.dtype = NpyDtype::kFloat32;
  a.shape = std::move(shape);
  a.f32 = std::move(values);
  return a;
}

NpyArray NpyArray::from_f64(std::vector<Index> shape, std::vector<double> values) {
  const Index n = checked_count(shape, "NpyArray::from_f64");
  ERD_CHECK(static_cast<Index>(values.size()) == n, ErrorKind::kShape,
            "NpyArray::from_f64: ", values.size(), " values for shape ", shape_tuple(shape),
            ", expected ", n);
  NpyArray a;
  a.dtype = NpyDtype::kFloat64;
  a.shape = std::move(shape);
  a.f64 = std::move(values);
  return a;
}

Index NpyArray::size() const {
  Index n = 1;
  for (Index d : shape) n *= d;
  return n;
}

std::string NpyArray::shape_string() const {
  std::string s = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + "]";
}

std::string encode_npy(const NpyArray& array) {
  const Index n = checked_count(array.shape, "encode_npy");
  const bool f32 = array.dtype == NpyDtype::kFloat32;
  const std::size_t held = f32 ? array.f32.size() : array.f64.size();
  ERD_CHECK(static_cast<Index>(held) == n, ErrorKind::kShape, "encode_npy: ", held,
            " values for shape ", array.shape_string(), ", expected ", n);
  std::string dict = std::string("{'descr': '") + (f32 ? "<f4" : "<f8") +
                     "', 'fortran_order': False, 'shape': " + shape_tuple(array.shape) + ", }";
  if (!array.shape.empty())
    dict.append(kGrowthDigits - std::to_string(array.shape.front()).size(), ' ');
  // Version 1.0 holds the header length in 2 bytes; 2.0 in 4, for headers numpy cannot fit.
  const bool v2 = dict.size() + 1 + kMagic.size() + 4 > 65535;
  const std::size_t prefix = kMagic.size() + 2 + (v2 ? 4 : 2);
  const std::size_t pad = kAlign - (prefix + dict.size() + 1) % kAlign;
  dict.append(pad == kAlign ? 0 : pad, ' ');
  dict += '\n';
  std::string out(kMagic);
  out += static_cast<char>(v2 ? 2 : 1);
  out += '\0';
  put_le(out, dict.size(), v2 ? 4 : 2);
  out += dict;
  const std::size_t bytes = static_cast<std::size_t>(n) * itemsize(array.dtype);
  const std::size_t at = out.size();
  out.resize(at + bytes);
  if (bytes > 0)
    std::memcpy(out.data() + at,
                f32 ? static_cast<const void*>(array.f32.data())
                    : static_cast<const void*>(array.f64.data()),
                bytes);
  return out;
}

NpyArray decode_npy(std::string_view bytes, const std::string& source) {
  ERD_CHECK(bytes.size() >= kMagic.size() + 4 && bytes.substr(0, kMagic.size()) == kMagic,
            ErrorKind::kParse, source,
            ": not a numpy .npy file (expected the magic \\x93NUMPY at its start)");
  const int major = static_cast<unsigned char>(bytes[6]);
  const int minor = static_cast<unsigned char>(bytes[7]);
  ERD_CHECK((major == 1 || major == 2 || major == 3) && minor == 0, ErrorKind::kParse, source,
            ": .npy format version ", major, ".", minor, "; expected 1.0, 2.0 or 3.0");
  const std::size_t len_bytes = major == 1 ? 2 : 4;
  ERD_CHECK(bytes.size() >= 8 + len_bytes, ErrorKind::kParse, source, ": truncated .npy header");
  std::size_t header_len = 0;
  for (std::size_t k = len_bytes; k-- > 0;)
    header_len = (header_len << 8) | static_cast<unsigned char>(bytes[8 + k]);
  const std::size_t data_at = 8 + len_bytes + header_len;
  ERD_CHECK(data_at <= bytes.size(), ErrorKind::kParse, source, ": the .npy header claims ",
            header_len, " bytes, the file has ", bytes.size() - 8 - len_bytes, " after it");
  const Header h = HeaderParser(bytes.substr(8 + len_bytes, header_len), source).parse();
  NpyArray a;
  if (h.descr == "<f4") {
    a.dtype = NpyDtype::kFloat32;
  } else if (h.descr == "<f8") {
    a.dtype = NpyDtype::kFloat64;
  } else {
    throw Error(ErrorKind::kParse, source + ": dtype '" + h.descr +
                                       "'; expected little-endian float32 '<f4' or float64 "
                                       "'<f8' (numpy: a.astype('<f4'))");
  }
  ERD_CHECK(!h.fortran_order, ErrorKind::kParse, source,
            ": the array is in Fortran order; expected C order (numpy: np.ascontiguousarray(a))");
  a.shape = h.shape;
  const Index n = checked_count(a.shape, source);
  const std::size_t want = static_cast<std::size_t>(n) * itemsize(a.dtype);
  ERD_CHECK(bytes.size() - data_at == want, ErrorKind::kParse, source, ": ", bytes.size() - data_at,
            " bytes of data after the header, expected ", want, " for ", h.descr, " of shape ",
            a.shape_string());
  if (a.dtype == NpyDtype::kFloat32) {
    a.f32.resize(static_cast<std::size_t>(n));
    if (want > 0) std::memcpy(a.f32.data(), bytes.data() + data_at, want);
  } else {
    a.f64.resize(static_cast<std::size_t>(n));
    if (want > 0) std::memcpy(a.f64.data(), bytes.data() + data_at, want);
  }
  return a;
}

void write_npy(const std::filesystem::path& path, const NpyArray& array) {
  write_file_atomic(path, encode_npy(array));
}

NpyArray read_npy(const std::filesystem::path& path) {
  return decode_npy(read_file_bytes(path), path.string());
}

std::string encode_npz(const std::vector<NpzMember>& members) {
  std::set<std::string> names;
  std::string out, central;
  // 1980-01-01 00:00, the earliest DOS date: the archive's bytes do not depend on the clock.
  constexpr std::uint16_t kDosDate = (0 << 9) | (1 << 5) | 1;
  for (const auto& m : members) {
    ERD_CHECK(!m.name.empty() && names.insert(m.name).second, ErrorKind::kInvalidArgument,
              "encode_npz: member names must be unique and non-empty (\"", m.name, "\")");
    const std::string file = m.name + ".npy";
    const std::string data = encode_npy(m.array);
    ERD_CHECK(data.size() < kZip32Max && out.size() < kZip32Max, ErrorKind::kInvalidArgument,
              "encode_npz: ", file,
              " ends beyond 4 GiB into the archive; erd writes no zip64 "
              "records (split the arrays over several files)");
    const std::uint32_t crc = crc_of(data);
    const auto header = [&](std::string& to, bool local) {
      put_le(to, local ? 0x04034b50 : 0x02014b50, 4);
      if (!local) put_le(to, 20, 2);  // version made by: 2.0
      put_le(to, 20, 2);              // version needed: 2.0 (plain stored data)
      put_le(to, 0, 2);               // flags
      put_le(to, 0, 2);               // method: stored
      put_le(to, 0, 2);               // time
      put_le(to, kDosDate, 2);
      put_le(to, crc, 4);
      put_le(to, data.size(), 4);
      put_le(to, data.size(), 4);
      put_le(to, file.size(), 2);
      put_le(to, 0, 2);  // extra length
      if (!local) {
        put_le(to, 0, 2);  // comment length
        put_le(to, 0, 2);  // disk
        put_le(to, 0, 2);  // internal attributes
        put_le(to, 0, 4);  // external attributes
        put_le(to, out.size(), 4);
      }
      to += file;
    };
    header(central, false);
    header(out, true);
    out += data;
  }
  ERD_CHECK(out.size() < kZip32Max && members.size() < 0xFFFF, ErrorKind::kInvalidArgument,
            "encode_npz: the archive exceeds 4 GiB or 65535 members; erd writes no zip64 records");
  const std::size_t cd_offset = out.size();
  out += central;
  put_le(out, 0x06054b50, 4);
  put_le(out, 0, 2);
  put_le(out, 0, 2);
  put_le(out, members.size(), 2);
  put_le(out, members.size(), 2);
  put_le(out, central.size(), 4);
  put_le(out, cd_offset, 4);
  put_le(out, 0, 2);
  return out;
}

std::vector<NpzMember> decode_npz(std::string_view bytes, const std::string& source) {
  const Bytes b(bytes, source);
  std::vector<NpzMember> out;
  std::set<std::string> names;
  for (const CentralEntry& c : central_directory(b, source)) {
    const std::string what = source + ": member " + c.name;
    ERD_CHECK(c.name.size() > 4 && c.name.ends_with(".npy"), ErrorKind::kParse, what,
              ": expected only .npy members in an .npz archive");
    ERD_CHECK((c.flags & 1) == 0, ErrorKind::kParse, what, ": encrypted; expected plain data");
    ERD_CHECK(c.method == 0 || c.method == 8, ErrorKind::kParse, what, ": compression method ",
              c.method, "; expected 0 (stored, np.savez) or 8 (deflate, np.savez_compressed)");
    ERD_CHECK(b.le(c.local_offset, 4, "local header") == 0x04034b50, ErrorKind::kParse, what,
              ": no local file header at byte ", c.local_offset);
    // The local header's name and extra field need not match the central ones in length
    // (np.savez writes a zip64 extra field only there).
    const std::uint64_t data_at = c.local_offset + 30 +
                                  b.le(c.local_offset + 26, 2, "local header") +
                                  b.le(c.local_offset + 28, 2, "local header");
    const std::string_view stored = b.range(data_at, c.compressed, "member data");
    std::string inflated;
    std::string_view data = stored;
    if (c.method == 8) {
      inflated = inflate_raw(stored, c.uncompressed, what);
      data = inflated;
    }
    ERD_CHECK(data.size() == c.uncompressed, ErrorKind::kParse, what, ": ", data.size(),
              " bytes stored, the archive lists ", c.uncompressed);
    ERD_CHECK(crc_of(data) == c.crc, ErrorKind::kParse, what,
              ": CRC-32 mismatch, the archive is corrupt");
    std::string name = c.name.substr(0, c.name.size() - 4);
    ERD_CHECK(names.insert(name).second, ErrorKind::kParse, what, ": the name appears twice");
    out.push_back({std::move(name), decode_npy(data, what)});
  }
  return out;
}

void write_npz(const std::filesystem::path& path, const std::vector<NpzMember>& members) {
  write_file_atomic(path, encode_npz(members));
}

std::vector<NpzMember> read_npz(const std::filesystem::path& path) {
  return decode_npz(read_file_bytes(path), path.string());
}

}  // namespace erd::io
