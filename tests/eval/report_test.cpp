#include "erd/eval/report.h"

#include <gtest/gtest.h>

#include "erd/core/error.h"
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

TEST(Report, SplitsTheErrorOverTheJointsWithSharesThatAddUpToOne) {
  // Two windows; at every frame the squared errors of joint 2 add up to 0.25 over them and
  // those of joint 5 to 0.75: RMS sqrt(0.125) and sqrt(0.375), shares 0.25 and 0.75.
  ModelResults m = one_action("ours", "", 0.5);
  ActionResult& a = m.actions.front();
  a.window_errors.resize(2);
  a.joints = 32;
  a.joint_sq_sums.assign(static_cast<std::size_t>(data::kFutureFrames * 32), 0.0);
  for (Index t = 0; t < data::kFutureFrames; ++t) {
    a.joint_sq_sums[static_cast<std::size_t>(t * 32 + 2)] = 0.25;
    a.joint_sq_sums[static_cast<std::size_t>(t * 32 + 5)] = 0.75;
  }
  std::vector<std::string> names;
  for (int j = 0; j < 32; ++j) names.push_back("j" + std::to_string(j));
  ReportOptions o;
  o.horizons_ms = {80, 1000};
  const std::string md = report_joints_markdown({m}, o, names);
  EXPECT_NE(md.find("| j2 | 0.35 (25%) | 0.35 (25%) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| j5 | 0.61 (75%) | 0.61 (75%) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| all joints | 0.71 (100%) | 0.71 (100%) |"), std::string::npos) << md;
  // Joints never compared (all zero) get no row.
  EXPECT_EQ(md.find("| j3 |"), std::string::npos) << md;
  const std::string csv = report_joints_csv({m}, o, names);
  EXPECT_NE(csv.find("model,action,joint,horizon_ms,rms,share\n"), std::string::npos) << csv;
  EXPECT_NE(csv.find("ours,walking,j5,1000,0.6123724356957945,0.75\n"), std::string::npos) << csv;
  EXPECT_NE(report_joints_json({m}, o, names).find("\"joint\": \"j2\""), std::string::npos);
  // Results without the split (an MPJPE evaluation) are refused, not printed as zeros.
  m.actions.front().joint_sq_sums.clear();
  EXPECT_THROW(report_joints_markdown({m}, o, names), Error);
}

}  // namespace
}  // namespace erd::eval
