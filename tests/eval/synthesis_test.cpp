#include "erd/eval/synthesis.h"

#include <cmath>

#include <gtest/gtest.h>

#include "erd/core/error.h"

#include "tests/eval/synthetic_gait.h"

namespace erd::eval {
namespace {

using testing::gait;

// Real motion: 20 s of the 1 Hz gait as the test stream, the same gait half a frame later
// as the training data (every real pose has a near neighbour, at a distance above 0).
ActionReference reference() {
  return make_action_reference("walking", {gait(500, 1.0, 0.5)}, {gait(500, 1.0)});
}

SynthesisPrefix prefix_with_truth(Index truth_frames) {
  return {"walking", "a prefix", gait(50, 1.0), gait(truth_frames, 1.0, 50.0)};
}

TEST(Synthesis, TheGaitContinuedIsAliveAndAFreezeIsNot) {
  const ActionReference ref = reference();
  const SynthesisJudgement alive =
      judge_synthesis(prefix_with_truth(100), gait(500, 1.0, 50.0), ref);
  EXPECT_TRUE(alive.alive()) << describe_segments(alive.report);
  EXPECT_EQ(describe_segments(alive.report), "alive");
  EXPECT_NEAR(alive.ratios.speed_median, 1.0, 0.05);
  EXPECT_NEAR(alive.npss, 0.0, 1e-9);  // the continuation is exactly what followed

  Frames frozen = gait(500, 1.0, 50.0);
  for (Index t = 250; t < frozen.rows(); ++t) {
    for (Index d = 0; d < 99; ++d) frozen(t, d) = frozen(249, d);
  }
  const SynthesisJudgement stopped = judge_synthesis(prefix_with_truth(100), frozen, ref);
  EXPECT_FALSE(stopped.alive());
  ASSERT_EQ(stopped.report.count(SegmentKind::kFrozen), 1);
  EXPECT_EQ(stopped.ratios.speed_min, 0.0);
  // The freeze starts at frame 250, 10 s; the segment ends are good to a hop (0.2 s).
  EXPECT_NEAR(stopped.report.segments[0].start_s, 10.0, 0.2);
  EXPECT_EQ(describe_segments(stopped.report), "frozen 9.9-20.0 s");

  // Summary: one of two alive, one frozen; the speed curve falls to 0 in the second half.
  const SynthesisSummary s =
      summarize_synthesis({alive, stopped}, {gait(500, 1.0, 50.0), frozen}, ref);
  EXPECT_EQ(s.continuations, 2);
  EXPECT_EQ(s.alive, 1);
  EXPECT_EQ(s.frozen, 1);
  EXPECT_EQ(s.jitter + s.drift + s.too_fast, 0);
  ASSERT_EQ(s.speed_by_time.size(), 91u);  // windows every 0.2 s from 0 to 18 s
  EXPECT_NEAR(s.speed_by_time.front(), 1.0, 0.05);
  EXPECT_NEAR(s.speed_by_time.back(), 0.5, 0.05);  // the median of 1 and 0
  EXPECT_NEAR(s.npss, 0.0, 1e-9);                  // both share the first 4 s of the truth
  EXPECT_TRUE(std::isfinite(s.pskl.kl_pred_gt));
  EXPECT_GT(s.pskl.kl_pred_gt, 0.0);  // a still half changes the spectrum

  // A quarter of all 2 s windows out of bounds: those of the frozen half's 10 s, less the
  // windows that still hold more than half of the gait (speed above half the data's).
  EXPECT_NEAR(s.windows_out, 0.25, 0.02);
  EXPECT_EQ(summarize_synthesis({alive}, {gait(500, 1.0, 50.0)}, ref).windows_out, 0.0);

  const io::Table t = summary_table({{"model", s}});
  ASSERT_EQ(t.rows.size(), 1u);
  EXPECT_EQ(t.rows[0][2], "1 of 2");
  EXPECT_EQ(t.header[7], "2 s windows out of bounds");
  EXPECT_EQ(t.rows[0][7], io::format_fixed(100.0 * s.windows_out, 1) + " %");
  const io::Table curve = speed_curve_table({{"model", s}});
  ASSERT_EQ(curve.rows.size(), 91u);
  EXPECT_EQ(curve.rows[0][0], "1.0");  // the first window's centre
}

TEST(Synthesis, NoNpssWithoutFourSecondsOfTruth) {
  const SynthesisJudgement j =
      judge_synthesis(prefix_with_truth(99), gait(500, 1.0, 50.0), reference());
  EXPECT_TRUE(std::isnan(j.npss));
}

TEST(Synthesis, RealMotionIsJudgedInPiecesOfTheSynthesisLength) {
  const ActionReference ref = reference();
  const auto pieces = judge_real_motion({gait(500, 1.0), gait(120, 1.0)}, 250, ref);
  ASSERT_EQ(pieces.size(), 3u);  // two of the first stream, the short one whole
  for (const auto& p : pieces)
    EXPECT_TRUE(p.alive()) << p.label << ": " << describe_segments(p.report);
  EXPECT_EQ(pieces[2].label, "test stream 1 frames 0..119");
}

TEST(Synthesis, StreamPrefixesEndBeforeTheirStartsAndRefuseBadOnes) {
  const Frames s = gait(400, 1.0);
  const auto p = stream_prefixes("walking", {s}, {"S9/walking_1 (even)"}, {100, 350}, 50);
  ASSERT_EQ(p.size(), 2u);
  EXPECT_EQ(p[1].label, "S9/walking_1 (even) at 350");
  EXPECT_EQ(p[1].observed.rows(), 50);
  EXPECT_EQ(p[1].observed(0, 6), s(300, 6));
  EXPECT_EQ(p[1].truth.rows(), 50);
  EXPECT_EQ(p[1].truth(0, 6), s(350, 6));
  EXPECT_THROW(stream_prefixes("walking", {s}, {"x"}, {40}, 50), Error);
  EXPECT_THROW(stream_prefixes("walking", {s}, {"x"}, {400}, 50), Error);
}

TEST(Synthesis, AReferenceNeedsDataAndAClip) {
  EXPECT_THROW(make_action_reference("walking", {}, {gait(500, 1.0)}), Error);
  EXPECT_THROW(make_action_reference("walking", {gait(500, 1.0)}, {gait(100, 1.0)}), Error);
}

}  // namespace
}  // namespace erd::eval
