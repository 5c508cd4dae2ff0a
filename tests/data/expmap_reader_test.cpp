#include "erd/data/expmap_reader.h"

#include <zstd.h>

#include <cstdlib>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace erd::data {
namespace {

std::string parse_error(std::string_view text, Index cols = 99) {
  try {
    parse_expmap_text(text, "f.txt", cols);
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kParse);
    return e.what();
  }
  ADD_FAILURE() << "no error for: " << text.substr(0, 60);
  return "";
}

std::string line_of(Index n, const std::string& value = "0.1234567") {
  std::string s;
  for (Index i = 0; i < n; ++i) s += (i ? "," : "") + value;
  return s + "\n";
}

TEST(ExpmapReader, ParsesValuesInRowOrder) {
  const Frames f = parse_expmap_text("1.5,-2.25,0.0000001\n-0.0000000,3,4e-2\n", "f.txt", 3);
  ASSERT_EQ(f.rows(), 2);
  ASSERT_EQ(f.cols(), 3);
  EXPECT_EQ(f(0, 0), 1.5f);
  EXPECT_EQ(f(0, 1), -2.25f);
  EXPECT_EQ(f(0, 2), static_cast<float>(1e-7));
  EXPECT_EQ(f(1, 0), 0.0f);
  EXPECT_EQ(f(1, 1), 3.0f);
  EXPECT_EQ(f(1, 2), static_cast<float>(0.04));
}

TEST(ExpmapReader, RoundsLikeStrtodThenFloat) {
  // The reference parses to double and stores float32; every value must match that.
  std::mt19937 gen(11);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  std::string text;
  std::vector<float> expected;
  char buf[64];
  for (int i = 0; i < 99 * 200; ++i) {
    const int decimals = i % 4 == 0 ? 7 : (i % 4 == 1 ? 12 : (i % 4 == 2 ? 3 : 18));
    std::snprintf(buf, sizeof buf, "%.*f", decimals, u(gen) * (i % 7 == 0 ? 1e4 : 1.0));
    text += buf;
    text += (i % 99 == 98) ? '\n' : ',';
    expected.push_back(static_cast<float>(std::strtod(buf, nullptr)));
  }
  const Frames f = parse_expmap_text(text, "f.txt");
  ASSERT_EQ(f.rows(), 200);
  for (std::size_t i = 0; i < expected.size(); ++i) ASSERT_EQ(f.values()[i], expected[i]) << i;
}

TEST(ExpmapReader, AcceptsCrlfAndTrailingBlankLinesAndNoFinalNewline) {
  EXPECT_EQ(parse_expmap_text("1,2\r\n3,4\r\n\r\n\n", "f.txt", 2).rows(), 2);
  EXPECT_EQ(parse_expmap_text("1,2\n3,4", "f.txt", 2).rows(), 2);
}

TEST(ExpmapReader, TakesTheWidthFromTheFirstLineWhenAsked) {
  EXPECT_EQ(parse_expmap_text("1,2,3,4\n5,6,7,8\n", "f.txt", -1).cols(), 4);
  EXPECT_NE(
      parse_error("1,2,3,4\n5,6,7\n", -1).find("f.txt:2: expected 4 comma-separated values, got 3"),
      std::string::npos);
}

TEST(ExpmapReader, WrongColumnCountNamesFileLineAndCounts) {
  const std::string text = line_of(99) + line_of(98) + line_of(99);
  EXPECT_NE(parse_error(text).find("f.txt:2: expected 99 comma-separated values, got 98"),
            std::string::npos);
  EXPECT_NE(parse_error(line_of(99) + line_of(100))
                .find("f.txt:2: expected 99 comma-separated values, got 100"),
            std::string::npos);
}

TEST(ExpmapReader, GarbageIsAParseErrorWithTheToken) {
  std::string text = line_of(99);
  text += "0.1,abc" + line_of(97).insert(0, ",");
  const std::string msg = parse_error(text);
  EXPECT_NE(msg.find("f.txt:2: column 2: expected a number, got \"abc\""), std::string::npos)
      << msg;
  EXPECT_NE(parse_error("0.1,0.2x,0.3\n", 3).find("column 2: expected ',' or end of line"),
            std::string::npos);
  EXPECT_NE(parse_error("0.1,,0.3\n", 3).find("column 2: expected a number"), std::string::npos);
  EXPECT_NE(parse_error("0.1,0.2,\n", 3).find("column 3: expected a number after ','"),
            std::string::npos);
}

TEST(ExpmapReader, NanAndInfAreRejected) {
  for (const char* bad : {"nan", "NaN", "-inf", "Infinity"}) {
    const std::string msg = parse_error(std::string("0.5,") + bad + ",1\n", 3);
    EXPECT_NE(msg.find("NaN and Inf are not allowed"), std::string::npos) << bad << ": " << msg;
  }
  EXPECT_NE(parse_error("0.5,1e400,1\n", 3).find("out of the range"), std::string::npos);
}

TEST(ExpmapReader, EmptyFileIsAnError) {
  EXPECT_NE(parse_error("").find("f.txt: empty file"), std::string::npos);
  EXPECT_NE(parse_error("\n\n  \n").find("f.txt: empty file"), std::string::npos);
}

TEST(ExpmapReader, TruncatedLastLineIsAnError) {
  // Cut inside a number, and right after a comma.
  for (std::size_t cut : {25u, 30u}) {
    std::string text = line_of(99) + line_of(99);
    text.resize(text.size() - cut);
    const std::string msg = parse_error(text);
    EXPECT_NE(msg.find("f.txt:2: "), std::string::npos) << msg;
    EXPECT_NE(msg.find("truncated?"), std::string::npos) << msg;
  }
  EXPECT_NE(parse_error(line_of(99) + line_of(99).substr(0, 499))
                .find("expected 99 comma-separated values, got 50"),
            std::string::npos);
}

TEST(ExpmapReader, BlankLineInsideTheFileIsAnError) {
  EXPECT_NE(parse_error("1,2\n\n3,4\n", 2).find("f.txt:2: expected a number, got an empty line"),
            std::string::npos);
}

TEST(ExpmapReader, ReadsPlainAndZstdFilesAlike) {
  erd::testing::TempDir tmp;
  const std::string text = erd::testing::synthetic_h36m_text(40, 0.0);
  erd::testing::write_text(tmp.path() / "a.txt", text);
  std::string packed(ZSTD_compressBound(text.size()), '\0');
  packed.resize(ZSTD_compress(packed.data(), packed.size(), text.data(), text.size(), 3));
  erd::testing::write_text(tmp.path() / "a.txt.zst", packed);
  const Frames plain = read_expmap_file(tmp.path() / "a.txt");
  EXPECT_EQ(plain.rows(), 40);
  EXPECT_EQ(plain, read_expmap_file(tmp.path() / "a.txt.zst"));

  // A cut-off compressed file and a non-zstd file are errors that name the file.
  erd::testing::write_text(tmp.path() / "cut.txt.zst", packed.substr(0, packed.size() / 2));
  try {
    read_expmap_file(tmp.path() / "cut.txt.zst");
    ADD_FAILURE() << "truncated zstd accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("cut.txt.zst"), std::string::npos) << e.what();
  }
  erd::testing::write_text(tmp.path() / "bad.txt.zst", "this is not zstd");
  EXPECT_THROW(read_expmap_file(tmp.path() / "bad.txt.zst"), Error);
}

TEST(ExpmapReader, SurvivesAdversarialText) {
  // A NUL byte inside a number.
  std::string nul = line_of(3);
  nul[4] = '\0';
  EXPECT_NE(parse_error(nul, 3).find("f.txt:1:"), std::string::npos);
  // A number with 10,000 digits after the point parses to its float; one with 10,000 digits
  // before it is out of float range.
  const std::string long_fraction = "0." + std::string(10000, '1');
  const Frames f = parse_expmap_text(long_fraction + "\n", "f.txt", 1);
  EXPECT_EQ(f(0, 0), static_cast<float>(1.0 / 9.0));
  EXPECT_NE(parse_error("1" + std::string(10000, '0') + "\n", 1).find("f.txt:1:"),
            std::string::npos);
  // A line of a million values where 99 are expected: one error, no giant allocation first.
  EXPECT_NE(parse_error(line_of(1000000)).find("f.txt:1: expected 99 comma-separated values"),
            std::string::npos);
  // A file that ends mid-number, and CRLF with a final line that has no newline.
  EXPECT_NE(parse_error(line_of(3) + "0.1,0.", 3).find("f.txt:2:"), std::string::npos);
  EXPECT_EQ(parse_expmap_text("1,2\r\n3,4", "f.txt", 2).rows(), 2);
}

TEST(ExpmapReader, ValuesBeyondFloatRangeAreAParseError) {
  // Found by fuzz_expmap_text: a 119-digit integer is a finite double but an infinite float.
  const auto fixture =
      std::filesystem::path(ERD_SOURCE_DIR) / "tests/fixtures/fuzz/expmap_float_overflow.txt";
  EXPECT_TRUE(testing::throws_error(
      [&] { parse_expmap_text(read_text_file(fixture), "o.txt", -1); }, ErrorKind::kParse,
      "o.txt:1: column 2: value 1.11111e+118 is out of the range of a float"));
  EXPECT_EQ(parse_expmap_text("3.4028234e38\n", "f.txt", 1)(0, 0),
            std::numeric_limits<float>::max());
}

TEST(ExpmapReader, ZstdHeaderAnnouncingTooMuchIsRefusedBeforeAllocating) {
  // A frame header (RFC 8878 3.1.1) that claims 2^40 bytes of content, followed by no data:
  // magic, descriptor 0xC0 (8-byte content size, no single segment), window 0x58, the size.
  std::string frame = {'\x28', '\xB5', '\x2F', '\xFD', '\xC0', '\x58'};
  for (int k = 0; k < 8; ++k) frame += static_cast<char>(((1ull << 40) >> (8 * k)) & 0xFF);
  ASSERT_EQ(ZSTD_getFrameContentSize(frame.data(), frame.size()), 1ull << 40);
  EXPECT_TRUE(testing::throws_error([&] { decompress_zstd(frame, "big.txt.zst"); },
                                    ErrorKind::kParse, "more than the 1073741824-byte limit"));
  // Within the limit but more than 14 bytes of zstd data can hold: refused the same way.
  std::string small = frame;
  for (int k = 0; k < 8; ++k) small[6 + k] = static_cast<char>(((1ull << 24) >> (8 * k)) & 0xFF);
  EXPECT_TRUE(testing::throws_error([&] { decompress_zstd(small, "lie.txt.zst"); },
                                    ErrorKind::kParse, "more than 14 bytes of zstd data can hold"));
  EXPECT_TRUE(testing::throws_error([&] { decompress_zstd("not zstd at all", "x.txt.zst"); },
                                    ErrorKind::kParse, "x.txt.zst: not a zstd file"));
}

TEST(ExpmapReader, MissingFileIsNotFound) {
  try {
    read_expmap_file("/nonexistent/S5/walking_1.txt");
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNotFound);
    EXPECT_NE(std::string(e.what()).find("/nonexistent/S5/walking_1.txt"), std::string::npos);
  }
}

}  // namespace
}  // namespace erd::data
