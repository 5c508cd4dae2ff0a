#include "erd/eval/report.h"

#include <gtest/gtest.h>

#include "erd/data/test_windows.h"

namespace erd::eval {
namespace {

ModelResults one_action(const std::string& model, const std::string& published_as, double e) {
  ActionResult a;
  a.action = "walking";
  a.mean_errors.assign(data::kFutureFrames, e);
  a.window_errors.assign(8, a.mean_errors);
  return {model, published_as, {a}};
}

TEST(Report, PrintsAModelsOwnPublishedRowsAndTheComparedOnesOfTheSameProtocol) {
  ReportOptions o;
  const std::string plain = report_markdown({one_action("ours", "zero-velocity", 0.5)}, o);
  EXPECT_NE(plain.find("| walking | published | 0.39 | 0.68 |"), std::string::npos) << plain;
  EXPECT_EQ(plain.find("published hisrepitself"), std::string::npos);
  o.compare = {"hisrepitself", "zero-velocity"};
  const std::string compared = report_markdown({one_action("ours", "zero-velocity", 0.5)}, o);
  EXPECT_NE(compared.find("| walking | published hisrepitself | 0.18 | 0.30 | 0.46 |"),
            std::string::npos)
      << compared;
  // A model's own published row is not repeated as a comparison.
  EXPECT_EQ(compared.find("| published zero-velocity |"), std::string::npos);
  // Another protocol's numbers are never mixed in: w256 has its own HisRepItself row.
  o.protocol.windows = WindowProtocol::kW256;
  const std::string w256 = report_markdown({one_action("ours", "", 0.5)}, o);
  EXPECT_NE(w256.find("published hisrepitself"), std::string::npos);
  EXPECT_EQ(w256.find("| 0.18 | 0.30 | 0.46 |"), std::string::npos);
}

TEST(Report, CountsOurCellsAgainstThePublishedOnesAtTwoDecimals) {
  ReportOptions o;
  // Zero-velocity walking is published as 0.39 at 80 ms and higher at every later horizon.
  const std::string tie = report_markdown({one_action("ours", "zero-velocity", 0.3949)}, o);
  EXPECT_NE(tie.find("Against the published zero-velocity at two decimals: lower in 5, equal in "
                     "1, higher in 0 of 6 cells (at or below in 6)."),
            std::string::npos)
      << tie;
  // 0.3951 prints as 0.40: above the published 0.39.
  const std::string above = report_markdown({one_action("ours", "zero-velocity", 0.3951)}, o);
  EXPECT_NE(above.find("lower in 5, equal in 0, higher in 1 of 6 cells (at or below in 5)."),
            std::string::npos)
      << above;
  // A compared model gets its own count; no published numbers, no sentence.
  o.compare = {"hisrepitself"};
  const std::string compared = report_markdown({one_action("ours", "", 0.5)}, o);
  EXPECT_NE(compared.find("Against the published hisrepitself at two decimals: lower in 3, "
                          "equal in 0, higher in 3 of 6 cells (at or below in 3)."),
            std::string::npos)
      << compared;
  EXPECT_EQ(report_markdown({one_action("ours", "", 0.5)}, {}).find("Against the published"),
            std::string::npos);
}

}  // namespace
}  // namespace erd::eval
