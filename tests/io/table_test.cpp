#include "erd/io/table.h"

#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "erd/io/atomic_file.h"

#include "tests/test_util.h"

namespace erd::io {
namespace {

TEST(Table, MarkdownRightAlignsNumericColumns) {
  const Table t{{"action", "80"}, {{"walking", "0.39"}}};
  EXPECT_EQ(to_markdown(t), "| action | 80 |\n|---|---:|\n| walking | 0.39 |\n");
}

TEST(Table, CsvQuotesCellsThatNeedIt) {
  const Table t{{"a", "b"}, {{"x,y", "say \"hi\""}}};
  EXPECT_EQ(to_csv(t), "a,b\n\"x,y\",\"say \"\"hi\"\"\"\n");
}

TEST(Format, IsLocaleIndependentAndRoundTrips) {
  EXPECT_EQ(format_fixed(0.39363, 2), "0.39");
  EXPECT_EQ(format_fixed(1.095034, 2), "1.10");
  EXPECT_EQ(format_fixed(-2.5, 1), "-2.5");
  const double x = 0.1 + 0.2;
  EXPECT_EQ(std::stod(format_shortest(x)), x);
  EXPECT_EQ(json_string("a\"b\\\n"), "\"a\\\"b\\\\\\n\"");
}

TEST(AtomicFile, WritesAndReplacesWholeFiles) {
  erd::testing::TempDir tmp;
  const auto p = tmp.path() / "sub/dir/out.md";
  write_file_atomic(p, "first");
  write_file_atomic(p, "second");
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "second");
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path()))
    files += e.is_regular_file();
  EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace erd::io
