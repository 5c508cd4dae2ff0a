// io/npy.h against numpy's own files (tests/fixtures/npy/, written by
// tools/reference/npy_fixtures.py with Debian's numpy; the values follow the formulas listed
// there), round trips of our own writes, and every refusal with its message.
#include "erd/io/npy.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/test_util.h"

namespace erd::io {
namespace {

using erd::testing::throws_error;

const std::filesystem::path kDir = std::filesystem::path(ERD_SOURCE_DIR) / "tests/fixtures/npy";

std::vector<float> halves(Index n) {  // 0.5 * i - 1, exact in float32
  std::vector<float> v;
  for (Index i = 0; i < n; ++i) v.push_back(0.5f * static_cast<float>(i) - 1.0f);
  return v;
}

std::vector<double> sevenths(Index n) {  // i / 7 in double, as numpy computes it
  std::vector<double> v;
  for (Index i = 0; i < n; ++i) v.push_back(static_cast<double>(i) / 7.0);
  return v;
}

TEST(Npy, ReadsNumpysFloat32AndFloat64FilesOfEveryRank) {
  const NpyArray a = read_npy(kDir / "f32_2x3.npy");
  EXPECT_EQ(a.dtype, NpyDtype::kFloat32);
  EXPECT_EQ(a.shape, (std::vector<Index>{2, 3}));
  EXPECT_EQ(a.f32, halves(6));
  const NpyArray b = read_npy(kDir / "f64_2x3x4.npy");
  EXPECT_EQ(b.dtype, NpyDtype::kFloat64);
  EXPECT_EQ(b.shape, (std::vector<Index>{2, 3, 4}));
  EXPECT_EQ(b.f64, sevenths(24)) << "bit for bit";
  const NpyArray s = read_npy(kDir / "f32_scalar.npy");
  EXPECT_TRUE(s.shape.empty());
  EXPECT_EQ(s.f32, std::vector<float>{2.5f});
  const NpyArray e = read_npy(kDir / "f32_0x3.npy");
  EXPECT_EQ(e.shape, (std::vector<Index>{0, 3}));
  EXPECT_TRUE(e.f32.empty());
}

TEST(Npy, ReadsHeaderVersions2And3) {
  const NpyArray v2 = read_npy(kDir / "f64_v2.npy");
  EXPECT_EQ(v2.shape, std::vector<Index>{5});
  EXPECT_EQ(v2.f64, sevenths(5));
  const NpyArray v3 = read_npy(kDir / "f32_v3.npy");
  EXPECT_EQ(v3.f32, halves(4));
}

TEST(Npy, WritesNpSavesBytesExactly) {
  for (const char* name : {"f32_2x3.npy", "f64_2x3x4.npy", "f32_scalar.npy", "f32_0x3.npy"}) {
    const std::string numpy = erd::testing::read_text(kDir / name);
    EXPECT_EQ(encode_npy(decode_npy(numpy, name)), numpy) << name;
  }
}

TEST(Npy, RoundTripsItsOwnFilesOfAnyRank) {
  erd::testing::TempDir tmp;
  const std::vector<NpyArray> arrays = {
      NpyArray::from_f32({}, {7.25f}), NpyArray::from_f32({4}, halves(4)),
      NpyArray::from_f64({2, 3, 2, 2}, sevenths(24)), NpyArray::from_f32({3, 0, 2}, {})};
  for (std::size_t i = 0; i < arrays.size(); ++i) {
    const auto path = tmp.path() / ("a" + std::to_string(i) + ".npy");
    write_npy(path, arrays[i]);
    const NpyArray back = read_npy(path);
    EXPECT_EQ(back.dtype, arrays[i].dtype) << i;
    EXPECT_EQ(back.shape, arrays[i].shape) << i;
    EXPECT_EQ(back.f32, arrays[i].f32) << i;
    EXPECT_EQ(back.f64, arrays[i].f64) << i;
    EXPECT_EQ(std::filesystem::file_size(path) % 64, (back.size() * (i == 2 ? 8 : 4)) % 64)
        << "the data starts 64-byte aligned, as numpy's";
  }
}

TEST(Npy, RefusesWhatItDoesNotModelNamingTheFile) {
  EXPECT_TRUE(throws_error([] { read_npy(kDir / "fortran.npy"); }, ErrorKind::kParse,
                           "fortran.npy: the array is in Fortran order; expected C order"));
  EXPECT_TRUE(throws_error([] { read_npy(kDir / "big_endian.npy"); }, ErrorKind::kParse,
                           "big_endian.npy: dtype '>f4'; expected little-endian float32"));
  EXPECT_TRUE(throws_error([] { read_npy(kDir / "int32.npy"); }, ErrorKind::kParse,
                           "int32.npy: dtype '<i4'"));
  EXPECT_TRUE(throws_error([] { read_npy(kDir / "absent.npy"); }, ErrorKind::kNotFound,
                           "absent.npy: no such file"));
  EXPECT_TRUE(throws_error([] { decode_npy("hello", "x.npy"); }, ErrorKind::kParse,
                           "x.npy: not a numpy .npy file"));
  std::string good = encode_npy(NpyArray::from_f32({2}, {1.0f, 2.0f}));
  std::string v9 = good;
  v9[6] = 9;
  EXPECT_TRUE(throws_error([&] { decode_npy(v9, "v.npy"); }, ErrorKind::kParse,
                           "v.npy: .npy format version 9.0; expected 1.0, 2.0 or 3.0"));
  EXPECT_TRUE(throws_error([&] { decode_npy(good.substr(0, good.size() - 1), "t.npy"); },
                           ErrorKind::kParse,
                           "t.npy: 7 bytes of data after the header, expected 8"));
  std::string key = good;
  key.replace(key.find("descr"), 5, "dtype");
  EXPECT_TRUE(throws_error([&] { decode_npy(key, "k.npy"); }, ErrorKind::kParse,
                           "unexpected header key 'dtype'"));
  EXPECT_TRUE(throws_error(
      [] {
        NpyArray::from_f32({2, 2}, {1.0f});
      },
      ErrorKind::kShape, "1 values for shape (2, 2), expected 4"));
}

TEST(Npz, ReadsNpSavezAndSavezCompressed) {
  for (const char* name : {"pair.npz", "pair_deflate.npz"}) {
    const std::vector<NpzMember> m = read_npz(kDir / name);
    ASSERT_EQ(m.size(), 2u) << name;
    EXPECT_EQ(m[0].name, "a");
    EXPECT_EQ(m[0].array.shape, (std::vector<Index>{2, 3}));
    EXPECT_EQ(m[0].array.f32, halves(6)) << name;
    EXPECT_EQ(m[1].name, "b");
    EXPECT_EQ(m[1].array.f64, sevenths(5)) << name;
  }
}

TEST(Npz, RoundTripsItsOwnArchivesInOrder) {
  erd::testing::TempDir tmp;
  const auto path = tmp.path() / "p.npz";
  write_npz(path, {{"walking", NpyArray::from_f32({2, 2, 3}, halves(12))},
                   {"eating", NpyArray::from_f64({1}, {0.1})}});
  const std::vector<NpzMember> m = read_npz(path);
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].name, "walking");
  EXPECT_EQ(m[0].array.f32, halves(12));
  EXPECT_EQ(m[1].name, "eating");
  EXPECT_EQ(m[1].array.f64, std::vector<double>{0.1});
  const NpyArray one = NpyArray::from_f32({}, {1.0f});
  EXPECT_TRUE(throws_error(
      [&] {
        write_npz(path, {{"a", one}, {"a", one}});
      },
      ErrorKind::kInvalidArgument, "unique"));
}

TEST(Npz, RefusesCorruptAndForeignArchives) {
  const std::string good = erd::testing::read_text(kDir / "pair.npz");
  EXPECT_TRUE(throws_error([] { decode_npz("not a zip at all, only text", "x.npz"); },
                           ErrorKind::kParse, "x.npz: no zip end-of-central-directory record"));
  std::string flipped = good;
  flipped[good.find("\x93NUMPY") + 130] ^= 1;  // a data byte of a.npy
  EXPECT_TRUE(throws_error([&] { decode_npz(flipped, "c.npz"); }, ErrorKind::kParse,
                           "c.npz: member a.npy: CRC-32 mismatch"));
  EXPECT_TRUE(throws_error([&] { decode_npz(good.substr(200), "cut.npz"); }, ErrorKind::kParse,
                           "cut.npz: "));
  std::string renamed = good;
  for (std::size_t at = renamed.find("a.npy"); at != std::string::npos;
       at = renamed.find("a.npy", at + 1))
    renamed.replace(at, 5, "a.txt");
  EXPECT_TRUE(throws_error([&] { decode_npz(renamed, "r.npz"); }, ErrorKind::kParse,
                           "r.npz: member a.txt: expected only .npy members"));
}

}  // namespace
}  // namespace erd::io
