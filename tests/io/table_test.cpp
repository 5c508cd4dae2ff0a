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

TEST(Csv, ParsesWhatItWritesAndSkipsProvenance) {
  const Table t{{"model", "action", "80"},
                {{"a, \"quoted\" b", "walking", "0.39"}, {"multi\nline", "eating", ""}}};
  const Table back = parse_csv("# command: erd eval\n# commit: x\n" + to_csv(t), "r.csv");
  EXPECT_EQ(back.header, t.header);
  EXPECT_EQ(back.rows, t.rows);
  EXPECT_EQ(parse_csv("a,b\r\n1,2\r\n", "crlf.csv").rows[0][1], "2");
}

TEST(Csv, RejectsRaggedRowsAndOpenQuotesWithTheLine) {
  EXPECT_TRUE(testing::throws_error([] { parse_csv("a,b\n1,2\n3\n", "r.csv"); }, ErrorKind::kParse,
                                    "r.csv:3: expected 2 cells as in the header, got 1"));
  EXPECT_TRUE(testing::throws_error([] { parse_csv("a\n\"open\n", "q.csv"); }, ErrorKind::kParse,
                                    "q.csv:2: a quoted cell is not closed"));
  EXPECT_TRUE(testing::throws_error([] { parse_csv("# only provenance\n", "e.csv"); },
                                    ErrorKind::kParse, "e.csv: no header line"));
}

}  // namespace
}  // namespace erd::io
