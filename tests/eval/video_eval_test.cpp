// The scoring and the report of erd video-eval (eval/video_eval.h) on hand-made frames: every
// method's PCK, Figure 5's left/right counts, the fixes and adds of an ERD against the PF,
// the choice of the example frames, and the report's tables.
#include "erd/eval/video_eval.h"

#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/error.h"

namespace erd::eval {
namespace {

using Joints = std::vector<Eigen::Vector2d>;

// 14 joints 100 px apart (normaliser 100: the radius at 0.2 is 20 px), so a joint is within
// 0.2 of its own truth only, and of its partner's only when it is on it.
Joints truth_joints() {
  Joints j;
  for (int k = 0; k < 14; ++k) j.emplace_back(100.0 * k, 50.0 * (k % 3));
  return j;
}
// The truth with the limb joints of `pairs` (the first slot of each left/right pair) swapped.
Joints swapped(const std::vector<Index>& pairs) {
  Joints j = truth_joints();
  for (Index left : pairs)
    std::swap(j[static_cast<std::size_t>(left)], j[static_cast<std::size_t>(left + 1)]);
  return j;
}

VideoMethods labelling() { return {{"PF", "VITERBI", "ERD", "Oracle"}, 0, 1, {2}, {0, 1}, false}; }

TEST(VideoEval, CountsConfusionsFixesAndAddsAgainstThePf) {
  VideoScores s(labelling(), true);
  const Joints truth = truth_joints();
  // The PF swaps the elbows and the knees (4 limb joints confused); VITERBI swaps the knees;
  // the ERD is right everywhere but swaps the wrists.
  const std::vector<Joints> predicted = {swapped({4, 10}), swapped({10}), swapped({6}), truth};
  s.next_clip();
  EXPECT_TRUE(s.add_frame(predicted, truth, 100.0));
  EXPECT_EQ(s.left_right(0).confused, 4);
  EXPECT_EQ(s.left_right(0).correct, 8);
  EXPECT_EQ(s.left_right(1).confused, 2);
  EXPECT_EQ(s.left_right(2).confused, 2);
  EXPECT_EQ(s.left_right(2).neither, 0);
  EXPECT_EQ(s.left_right(3).total(), 0);  // the Oracle is not counted
  EXPECT_EQ(s.fixes(2).hits, 4);          // the elbows and the knees
  EXPECT_EQ(s.fixes(2).limb_joints, 12);
  EXPECT_EQ(s.adds(2).hits, 2);  // the wrists
  // PCK@0.2 over all joints: the PF has 10 of 14 joints within the radius.
  const std::vector<double> radii = pck_radii();
  EXPECT_NEAR(s.score(0).pck.curve(radii, {})[20], 10.0 / 14.0, 1e-12);
  EXPECT_NEAR(s.score(3).pck.curve(radii, {})[20], 1.0, 1e-12);
  EXPECT_EQ(s.score(0).clips.clips(), 1);
}

TEST(VideoEval, ChoosesOneExampleFrameAClipAtMostSix) {
  const Joints truth = truth_joints();
  const std::vector<Joints> fixes_two = {swapped({4}), truth, truth, truth};
  const std::vector<Joints> fixes_none = {truth, truth, truth, truth};
  VideoScores s(labelling(), true);
  s.next_clip();
  EXPECT_FALSE(s.add_frame(fixes_none, truth, 100.0));
  EXPECT_TRUE(s.add_frame(fixes_two, truth, 100.0));
  EXPECT_FALSE(s.add_frame(fixes_two, truth, 100.0));  // one a clip
  for (int clip = 1; clip < 8; ++clip) {
    s.next_clip();
    EXPECT_EQ(s.add_frame(fixes_two, truth, 100.0), clip < 6) << clip;
  }
  EXPECT_EQ(s.examples(), kVideoExamples);
  EXPECT_EQ(s.clips(), 8);
  // A single fixed joint is not enough; without examples asked for, or forecasting, none.
  VideoScores one(labelling(), true), off(labelling(), false);
  VideoMethods forecasting = labelling();
  forecasting.forecast = true;
  VideoScores ahead(forecasting, true);
  Joints single = truth;
  std::swap(single[4], single[5]);
  single[5] = {-1000, -1000};  // the right elbow on neither limb
  for (VideoScores* v : {&one, &off, &ahead}) v->next_clip();
  EXPECT_FALSE(one.add_frame({single, truth, truth, truth}, truth, 100.0));
  EXPECT_FALSE(off.add_frame(fixes_two, truth, 100.0));
  EXPECT_FALSE(ahead.add_frame(fixes_two, truth, 100.0));
  EXPECT_THROW(off.add_frame({truth}, truth, 100.0), Error);  // one method's joints for four
}

// Figure 8's frames: the middle frame of 6 clips spread evenly, or of every clip when fewer.
TEST(VideoEval, ForecastExamplesAreTheMiddleFramesOfSixEvenlySpreadClips) {
  std::vector<Index> chosen;
  for (Index clip = 0; clip < 280; ++clip)
    for (Index frame = 0; frame < 50; ++frame)
      if (is_forecast_example(clip, frame, 280, 50)) {
        EXPECT_EQ(frame, 25);
        chosen.push_back(clip);
      }
  EXPECT_EQ(chosen, (std::vector<Index>{0, 46, 93, 140, 186, 233}));
  EXPECT_TRUE(is_forecast_example(2, 5, 3, 11));
  EXPECT_FALSE(is_forecast_example(3, 5, 3, 11));  // no such clip
  EXPECT_FALSE(is_forecast_example(1, 4, 3, 11));
}

TEST(VideoEval, ReportsEveryMethodTheLeftRightTablesAndTheBootstrap) {
  VideoScores s(labelling());
  const Joints truth = truth_joints();
  for (int clip = 0; clip < 3; ++clip) {
    s.next_clip();
    s.add_frame({swapped({4, 10}), swapped({10}), truth, truth}, truth, 100.0);
    s.add_frame({truth, truth, truth, truth}, truth, 100.0);
  }
  VideoReportInfo info;
  info.subject = 9;
  info.sequences = 2;
  info.clip = 2;
  info.clip_every = 100;
  info.seed = 3;
  info.viterbi_lambda = 0.02;
  const VideoReport r = video_report(s, info);
  const std::string& t = r.text;
  EXPECT_EQ(
      t.rfind("# Video labelling: PCK on subject 9 (rendered crops)\n\n6 crops (2 sequences x "
              "4 cameras, clips of 2 frames at 25 fps every 100 frames, seed 3; VITERBI "
              "lambda 0.020 per cell over each clip)",
              0),
      0u)
      << t;
  EXPECT_NE(t.find("| PF | all | "), std::string::npos) << t;
  EXPECT_NE(t.find("| Oracle | ankles | 100.0 | 100.0 | 100.0 |"), std::string::npos) << t;
  // 12 limb joints in 6 frames; the PF confuses 4 in 3 of them.
  EXPECT_NE(t.find("72 limb joints scored"), std::string::npos) << t;
  EXPECT_NE(t.find("| PF | 60 | 12 | 0 | 16.67 | 16.67 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| PF confused, ERD right | 12 | 16.67 |"), std::string::npos) << t;
  EXPECT_NE(t.find("| ERD confused, PF right | 0 | 0.00 |"), std::string::npos) << t;
  EXPECT_NE(t.find("bootstrap over the 3 clips (2000 draws"), std::string::npos) << t;
  EXPECT_NE(t.find("| ERD - PF | all |"), std::string::npos) << t;
  EXPECT_NE(t.find("| ERD - VITERBI | lower limbs |"), std::string::npos) << t;
  EXPECT_EQ(t.find("rendering:"), std::string::npos);
  const std::size_t rows = 4 * video_joint_groups().size() * pck_radii().size();
  EXPECT_EQ(r.csv.rows.size(), rows);
  // At radius 0 the exact joints count: 72 of the PF's 84.
  EXPECT_EQ(r.csv.rows.front(), (std::vector<std::string>{"PF", "all", "0.00", "0.85714"}));
}

TEST(VideoEval, TheForecastReportHasNoLeftRightTables) {
  VideoScores s({{"ERD", "NM", "OF", "Oracle"}, 1, -1, {0}, {1, 2}, true});
  const Joints truth = truth_joints();
  s.next_clip();
  s.add_frame({truth, swapped({4}), truth, truth}, truth, 100.0);
  VideoReportInfo info;
  info.clip = 1;
  info.rendering = "furniture";
  const std::string t = video_report(s, info).text;
  EXPECT_EQ(t.rfind("# Video forecasting (400 ms)", 0), 0u) << t;
  EXPECT_NE(t.find(", rendering: furniture; scored 10 frames"), std::string::npos) << t;
  EXPECT_EQ(t.find("Left/right"), std::string::npos) << t;
  EXPECT_NE(t.find("| ERD - NM | all |"), std::string::npos) << t;
  EXPECT_NE(t.find("| ERD - OF | all |"), std::string::npos) << t;
}

}  // namespace
}  // namespace erd::eval
