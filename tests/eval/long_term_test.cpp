#include "erd/eval/long_term.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/eval/euler_error.h"
#include "erd/eval/motion_stats.h"

#include "tests/eval/synthetic_gait.h"
#include "tests/test_util.h"

namespace erd::eval {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFps = testing::kGaitFps;
using testing::gait;

// ---------------------------------------------------------------- NPSS

// Each feature is its own cosine, a few bins apart, so the spectra are not flat.
std::vector<double> cosines(Index N, Index T, Index D) {
  std::vector<double> x(static_cast<std::size_t>(N * T * D));
  for (Index s = 0; s < N; ++s)
    for (Index t = 0; t < T; ++t)
      for (Index d = 0; d < D; ++d)
        x[(s * T + t) * D + d] = std::cos(2 * kPi * (2.0 + d + 0.3 * s) * t / T + 0.2 * d) + d;
  return x;
}

TEST(Npss, IsZeroForASignalWithItself) {
  const auto x = cosines(3, 40, 5);
  EXPECT_EQ(npss(x, x, 3, 40, 5), 0.0);
}

TEST(Npss, GrowsWithTheFrequencyGapOfTwoCosines) {
  // cos(2 pi f t / T + phase) at integer f puts its power Re(X)^2 = (T/2 cos phase)^2 at
  // bins f and T - f, half each whatever the phase. Against bin f + g the two CDFs differ by
  // 0.5 over g bins at each end: NPSS = 2 * 0.5 * g = g.
  constexpr Index T = 64;
  const auto cosine = [](double f, double phase) {
    std::vector<double> x(static_cast<std::size_t>(T));
    for (Index t = 0; t < T; ++t) x[t] = std::cos(2 * kPi * f * t / T + phase);
    return x;
  };
  for (const double phase : {0.0, 0.4}) {
    double previous = 0.0;
    for (const int gap : {1, 2, 4, 8}) {
      const double v = npss(cosine(5, phase), cosine(5 + gap, phase), 1, T, 1);
      EXPECT_NEAR(v, gap, 1e-9) << "gap " << gap;  // double FFT rounding only
      EXPECT_GT(v, previous);
      previous = v;
    }
  }
}

TEST(Npss, OffTheBinsTheOrderCanFlipWithThePhase) {
  // Between bins, the leakage of Re(X_k) depends on the phase, so the reference's NPSS need
  // not grow with the gap: 1.3 Hz against 1.3 + g Hz, 64 frames at 25 fps, phase 0.4
  // (the numpy transcription gives 6.899 for g = 1 and 4.672 for g = 2).
  constexpr Index T = 64;
  const auto wave = [](double hz) {
    std::vector<double> x(static_cast<std::size_t>(T));
    for (Index t = 0; t < T; ++t) x[t] = std::cos(2 * kPi * hz * t / kFps + 0.4);
    return x;
  };
  EXPECT_NEAR(npss(wave(1.3), wave(2.3), 1, T, 1), 6.899, 1e-3);
  EXPECT_NEAR(npss(wave(1.3), wave(3.3), 1, T, 1), 4.672, 1e-3);
}

TEST(Npss, MatchesAHandComputedTwoFeatureExample) {
  // T = 4, features in columns. Only Re(X_k)^2 counts (see long_term.h).
  //   feature 0: gt 1,1,1,1 -> X = 4,0,0,0 -> P = 16,0,0,0 -> CDF 1,1,1,1; weight 16
  //              pred 1,0,1,0 -> X = 2,0,2,0 -> P = 4,0,4,0 -> CDF .5,.5,1,1
  //              emd = .5 + .5 + 0 + 0 = 1
  //   feature 1: gt 1,0,0,0 -> X = 1,1,1,1 -> P = 1,1,1,1 -> CDF .25,.5,.75,1; weight 4
  //              pred 0,1,0,0 (gt delayed) -> X = 1,-i,-1,i -> Re^2 = 1,0,1,0 -> CDF .5,.5,1,1
  //              emd = .25 + 0 + .25 + 0 = .5 (|X|^2 would give 0 for a delay)
  //   NPSS = (16 * 1 + 4 * .5) / (16 + 4) = 18 / 20 = 0.9
  const std::vector<double> gt = {1, 1, 1, 0, 1, 0, 1, 0};
  const std::vector<double> pred = {1, 0, 0, 1, 1, 0, 0, 0};
  EXPECT_NEAR(npss(gt, pred, 1, 4, 2), 0.9, 1e-12);
}

TEST(Npss, RefusesMismatchedShapesAndAPowerlessGroundTruth) {
  const std::vector<double> x(12, 1.0), zero(12, 0.0);
  try {
    npss(x, std::vector<double>(11, 1.0), 1, 4, 3);
    FAIL() << "expected a shape error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kShape);
  }
  try {
    npss(zero, x, 1, 4, 3);
    FAIL() << "expected a numeric error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumeric);
  }
}

// ---------------------------------------------------------------- PSKL

TEST(Pskl, IdenticalSetsHaveZeroDivergence) {
  const auto x = cosines(4, 30, 3);
  const PowerSpectrumKl r = pskl(x, 4, x, 4, 30, 3);
  EXPECT_EQ(r.kl_pred_gt, 0.0);
  EXPECT_EQ(r.kl_gt_pred, 0.0);
  EXPECT_EQ(r.entropy_gt, r.entropy_pred);
}

TEST(Pskl, MatchesAHandComputedExample) {
  // Two sequences of T = 2 frames, 2 features. With T = 2, X_0 = x0 + x1, X_1 = x0 - x1.
  //   feature 0: gt 2,0 and 0,2 -> |X|^2 = 4,4 and 4,4 -> sum 8,8 -> p = 1/2, 1/2
  //              pred 3,1 and 1,1 -> 16,4 and 4,0 -> sum 20,4 -> q = 5/6, 1/6
  //              KL(gt|pred) = 1/2 ln(.5 / (5/6)) + 1/2 ln(.5 / (1/6)) = 1/2 ln 1.8
  //                          = 0.293893330...
  //              KL(pred|gt) = 5/6 ln(5/3) + 1/6 ln(1/3) = 0.425688... - 0.183102...
  //                          = 0.242585971...
  //   feature 1: 1,1 in every sequence of both sets: equal spectra, KL 0.
  //   Means over the 2 features: 0.146946665 and 0.121292986. The + 1e-8 on each bin moves
  //   them by under 1e-9 (the sums are 16 and 24).
  const std::vector<double> gt = {2, 1, 0, 1, 0, 1, 2, 1};
  const std::vector<double> pred = {3, 1, 1, 1, 1, 1, 1, 1};
  const PowerSpectrumKl r = pskl(gt, 2, pred, 2, 2, 2);
  EXPECT_NEAR(r.kl_gt_pred, 0.5 * std::log(1.8) / 2, 1e-8);
  EXPECT_NEAR(r.kl_pred_gt, (5.0 / 6 * std::log(5.0 / 3) + 1.0 / 6 * std::log(1.0 / 3)) / 2, 1e-8);
  // Entropy of feature 0 of the ground truth is ln 2; feature 1's is ~0 (all power at DC,
  // the other bin holds 1e-8 / 8, whose -p ln p is 2.6e-8).
  EXPECT_NEAR(r.entropy_gt, std::log(2.0) / 2, 1e-7);
}

TEST(Pskl, AllowsSetsOfDifferentSizes) {
  const auto x = cosines(4, 30, 3);
  const PowerSpectrumKl r = pskl(x, 4, std::span<const double>(x).first(2 * 30 * 3), 2, 30, 3);
  EXPECT_GT(r.kl_gt_pred, 0.0);
  EXPECT_THROW(pskl(x, 4, x, 3, 30, 3), Error);
}

// ---------------------------------------------------------------- numpy cross-check

struct ReferenceCase {
  Index N = 0, T = 0, D = 0;
  std::vector<double> gt, pred;
  double npss = 0.0;
  PowerSpectrumKl pskl;
};

std::vector<ReferenceCase> read_reference() {
  const std::string path = std::string(ERD_SOURCE_DIR) + "/tests/fixtures/long_term_reference.txt";
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot open " << path;
  std::vector<ReferenceCase> cases;
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("# erd long-term reference v1", 0), 0u) << path << ": bad header";
  while (std::getline(in, line)) {
    std::istringstream s(line);
    std::string tag;
    s >> tag;
    if (tag == "case") {
      cases.emplace_back();
      s >> cases.back().N >> cases.back().T >> cases.back().D;
    } else if (tag == "gt" || tag == "pred") {
      auto& v = tag == "gt" ? cases.back().gt : cases.back().pred;
      for (double x; s >> x;) v.push_back(x);
    } else if (tag == "npss") {
      s >> cases.back().npss;
    } else if (tag == "pskl") {
      auto& r = cases.back().pskl;
      s >> r.entropy_gt >> r.entropy_pred >> r.kl_pred_gt >> r.kl_gt_pred;
    }
  }
  return cases;
}

TEST(LongTermReference, NpssAndPsklMatchTheNumpyTranscriptions) {
  // tools/long_term_reference.py. numpy's pocketfft and kissfft round differently, and the
  // sums run in other orders; in double that moves the results by ~1e-14 relative, so 1e-9
  // relative is a wide margin that still catches any change of definition.
  const auto cases = read_reference();
  ASSERT_EQ(cases.size(), 3u);
  for (const auto& c : cases) {
    SCOPED_TRACE(::testing::Message() << "case " << c.N << "x" << c.T << "x" << c.D);
    ASSERT_EQ(static_cast<Index>(c.gt.size()), c.N * c.T * c.D);
    EXPECT_NEAR(npss(c.gt, c.pred, c.N, c.T, c.D), c.npss, 1e-9 * c.npss);
    const PowerSpectrumKl r = pskl(c.gt, c.N, c.pred, c.N, c.T, c.D);
    EXPECT_NEAR(r.entropy_gt, c.pskl.entropy_gt, 1e-9 * c.pskl.entropy_gt);
    EXPECT_NEAR(r.entropy_pred, c.pskl.entropy_pred, 1e-9 * c.pskl.entropy_pred);
    EXPECT_NEAR(r.kl_pred_gt, c.pskl.kl_pred_gt, 1e-9 * c.pskl.kl_pred_gt);
    EXPECT_NEAR(r.kl_gt_pred, c.pskl.kl_gt_pred, 1e-9 * c.pskl.kl_gt_pred);
  }
}

// ---------------------------------------------------------------- exp-map forms

TEST(NpssExpmap, ScoresTheProtocolEulerAngles) {
  const std::vector<Frames> gt = {gait(60, 1.0), gait(60, 1.0, 7.0)};
  const std::vector<Frames> pred = {gait(60, 1.5), gait(60, 0.7, 3.0)};
  std::vector<double> e_gt, e_pred;
  for (int i = 0; i < 2; ++i) {
    const auto a = to_protocol_euler(gt[i]), b = to_protocol_euler(pred[i]);
    e_gt.insert(e_gt.end(), a.begin(), a.end());
    e_pred.insert(e_pred.end(), b.begin(), b.end());
  }
  EXPECT_EQ(npss_expmap(gt, pred), npss(e_gt, e_pred, 2, 60, 99));
  EXPECT_EQ(npss_expmap(gt, gt), 0.0);
  EXPECT_THROW(npss_expmap(gt, {pred[0]}), Error);
}

TEST(PsklExpmap, IsZeroForTheSameSetAndPositiveForAnotherGait) {
  const std::vector<Frames> gt = {gait(60, 1.0), gait(60, 1.0, 7.0)};
  const PowerSpectrumKl same = pskl_expmap(gt, gt);
  EXPECT_EQ(same.kl_gt_pred, 0.0);
  EXPECT_EQ(same.kl_pred_gt, 0.0);
  const PowerSpectrumKl other = pskl_expmap(gt, {gait(60, 2.5)});
  EXPECT_GT(other.kl_gt_pred, 0.1);
  EXPECT_GT(other.kl_pred_gt, 0.1);
  // A still ground truth has no moving joint to compare.
  EXPECT_THROW(pskl_expmap({Frames(60, 99, 0.0f)}, gt), Error);
}

// ---------------------------------------------------------------- bad segments

// The reference: 10 s of the 1 Hz gait, against a database of the same gait sampled half a
// frame later (so every real pose has a near neighbour, at a distance above 0).
struct GaitSetup {
  std::vector<Frames> database = {gait(250, 1.0, 0.5)};
  MotionReference reference = motion_reference({gait(250, 1.0)}, database, 1, kFps);
};

const GaitSetup& setup() {
  static const GaitSetup s;
  return s;
}

SegmentReport segments_of(const Frames& m) {
  return find_bad_segments(m, kFps, setup().reference, setup().database, 1);
}

std::string describe(const SegmentReport& r) {
  std::ostringstream s;
  for (const auto& seg : r.segments)
    s << segment_kind_name(seg.kind) << " [" << seg.start_s << ", " << seg.end_s << "] ";
  return s.str();
}

TEST(BadSegments, TheGaitItselfHasNone) {
  // Any 2 s window holds two whole periods, so speed and acceleration match the reference.
  const SegmentReport r = segments_of(gait(300, 1.0, 9.25));
  EXPECT_TRUE(r.segments.empty()) << describe(r);
  ASSERT_FALSE(r.windows.empty());
  for (const auto& w : r.windows) {
    EXPECT_NEAR(w.speed / setup().reference.speed, 1.0, 0.05);
    EXPECT_NEAR(w.acceleration / setup().reference.acceleration, 1.0, 0.05);
  }
  // The last window ends at the last frame even though 300 - 50 is no multiple of the hop.
  EXPECT_DOUBLE_EQ(r.windows.back().end_s, 300 / kFps);
}

TEST(BadSegments, AWindowsStatisticsAreThoseOfItsFrames) {
  // The per-frame forms of eval/motion_stats.h, averaged over a window, give the means of
  // the window's frames; only the order of the sums differs (1e-12 relative).
  Frames m = gait(100, 1.0);
  m(60, 6) += 0.3f;  // a kink, so that the windows differ
  const SegmentReport r = segments_of(m);
  ASSERT_GE(r.windows.size(), 3u);
  for (const Index i : {Index{0}, Index{2}, static_cast<Index>(r.windows.size()) - 1}) {
    const WindowStats& w = r.windows[i];
    const Index first = std::lround(w.start_s * kFps);
    const Frames frames = m.slice_rows(first, std::lround(w.end_s * kFps) - first);
    EXPECT_NEAR(w.speed, mean_joint_speed(frames, kFps), 1e-12 * w.speed);
    EXPECT_NEAR(w.acceleration, mean_joint_acceleration(frames, kFps), 1e-12 * w.acceleration);
    EXPECT_NEAR(w.nearest_pose, nearest_pose_distance(frames, setup().database, 1),
                1e-12 * w.nearest_pose);
  }
}

TEST(BadSegments, AFreezeAfterTwoSecondsIsFrozenFromTwoSeconds) {
  Frames m = gait(250, 1.0);
  for (Index t = 51; t < m.rows(); ++t)
    for (Index d = 0; d < 99; ++d) m(t, d) = m(50, d);
  const SegmentReport r = segments_of(m);
  ASSERT_EQ(r.segments.size(), 1u) << describe(r);
  EXPECT_EQ(r.segments[0].kind, SegmentKind::kFrozen);
  // The windows' hop (0.2 s) bounds the error of the start.
  EXPECT_NEAR(r.segments[0].start_s, 2.0, 0.2 + 1e-9) << describe(r);
  EXPECT_DOUBLE_EQ(r.segments[0].end_s, 10.0);
  EXPECT_EQ(r.count(SegmentKind::kFrozen), 1);
}

TEST(BadSegments, APoseAlternatingEachFrameIsJitter) {
  // +-delta on top of the gait: small steps that reverse every frame raise the
  // acceleration (4 delta per frame^2) far more than the speed (2 delta per frame).
  Frames m = gait(250, 1.0);
  for (Index t = 0; t < m.rows(); ++t) {
    const float delta = (t % 2 == 0 ? 0.02f : -0.02f);
    for (const int d : {6, 21, 51}) m(t, d) += delta;
  }
  const SegmentReport r = segments_of(m);
  ASSERT_EQ(r.count(SegmentKind::kJitter), 1) << describe(r);
  EXPECT_EQ(r.count(SegmentKind::kFrozen), 0) << describe(r);
  for (const auto& seg : r.segments) {
    if (seg.kind != SegmentKind::kJitter) continue;
    EXPECT_DOUBLE_EQ(seg.start_s, 0.0);
    EXPECT_DOUBLE_EQ(seg.end_s, 10.0);
  }
}

TEST(BadSegments, FasterMotionAndAnUnseenPoseAreNamed) {
  // 4 s of the gait, then 3x as fast: too fast (and, at 9x the acceleration, jitter).
  Frames fast = gait(250, 1.0);
  const Frames tripled = gait(250, 3.0);
  for (Index t = 100; t < fast.rows(); ++t)
    for (Index d = 0; d < 99; ++d) fast(t, d) = tripled(t, d);
  const SegmentReport r = segments_of(fast);
  ASSERT_EQ(r.count(SegmentKind::kTooFast), 1) << describe(r);
  EXPECT_EQ(r.count(SegmentKind::kFrozen), 0) << describe(r);

  // The gait with a spine bend growing from 0 at 3 s to 1 rad at 5 s, held after: poses
  // the database never saw.
  Frames drift = gait(250, 1.0);
  for (Index t = 75; t < drift.rows(); ++t)
    drift(t, 39) += static_cast<float>(std::min(1.0, (t - 75) / 50.0));
  const SegmentReport d = segments_of(drift);
  ASSERT_EQ(d.count(SegmentKind::kDrift), 1) << describe(d);
  for (const auto& seg : d.segments) {
    if (seg.kind != SegmentKind::kDrift) continue;
    // A change much stronger than the bound (the database is the gait itself, so the
    // reference distance is small) flags a window once a little of it has drifted: up to
    // half a window (1 s) and a hop early, as long_term.h says.
    EXPECT_GE(seg.start_s, 3.0 - 1.0 - 0.2) << describe(d);
    EXPECT_LE(seg.start_s, 3.0 + 0.2) << describe(d);
    EXPECT_DOUBLE_EQ(seg.end_s, 10.0);
  }
}

TEST(BadSegments, RefusesAShortMotionAZeroReferenceAndNaNFrames) {
  EXPECT_THROW(segments_of(gait(40, 1.0)), Error);
  MotionReference zero = setup().reference;
  zero.nearest_pose = 0.0;
  EXPECT_THROW(find_bad_segments(gait(100, 1.0), kFps, zero, setup().database, 1), Error);
  Frames exploded = gait(100, 1.0);
  exploded(70, 6) = std::numeric_limits<float>::quiet_NaN();
  try {
    segments_of(exploded);
    FAIL() << "expected a numeric error";
  } catch (const Error& e) {
    EXPECT_EQ(e.kind(), ErrorKind::kNumeric);
  }
}

TEST(BadSegments, RealWalkingOfAnotherSubjectHasNone) {
  // Held-out motion of the same kind must pass the bounds it sets for generated motion:
  // reference from S5 walking 1 against S1's walking, checked on S5 walking 2.
  ERD_REQUIRE_DATA(dir);
  const data::H36mDataset dataset(dir);
  const auto load = [&](int subject, int sub) {
    return data::subsample(dataset.load({subject, "walking", sub})).frames;
  };
  const std::vector<Frames> database = {load(1, 1), load(1, 2)};
  const MotionReference ref = motion_reference({load(5, 1)}, database, 5, kFps);
  const SegmentReport r = find_bad_segments(load(5, 2), kFps, ref, database, 5);
  EXPECT_TRUE(r.segments.empty()) << describe(r);
}

}  // namespace
}  // namespace erd::eval
