// File: eval/long_term.h
//
// Metrics for long synthesis (issue 43), where the ground truth has long diverged and a
// per-frame error says nothing: two spectral comparisons from the literature and a
// sliding-window check that names where a motion freezes, jitters or drifts.
//
// NPSS, Normalized Power Spectrum Similarity (Gopalakrishnan et al., CVPR 2019, "A Neural
// Temporal Model for Human Motion Prediction"), as their evaluation script computes it
// (cr7anand/neural_temporal_models, metrics.py, compute_metrics). For sequence s and
// feature d, with X_k the DFT over time (k = 0 .. T-1, the full spectrum, no one-sided
// folding):
//   P_k = Re(X_k)^2      (the script stores np.fft.fft into a float array, which keeps
//                         only the real part; LaFAN1's fast_npss, ubisoft-laforge-
//                         animation-dataset lafan1/benchmarks.py, writes np.real explicitly)
//   p_k = P_k / sum_k P_k       (left all 0 when sum_k P_k = 0, as in the script)
//   emd(s, d) = sum_k |cumsum(p_pred)_k - cumsum(p_gt)_k|
//   NPSS = sum_{s,d} w(s,d) emd(s,d) / sum_{s,d} w(s,d),  w(s,d) = sum_k P_gt,k
// Because only Re(X_k) counts, NPSS is not shift-invariant: a delayed copy of the ground
// truth scores above 0, and between DFT bins the leakage depends on the phase, so NPSS need
// not grow with a frequency gap (the tests show both). It is 0 only where the normalised spectra
// match, and at most T per feature. The script's features are the protocol Euler angles of the
// exp-map frames with dims 0-5 set to 0 (its read_data); npss_expmap does exactly that.
//
// PSKL, power-spectrum KL divergence (Hernandez et al., ICCV 2019, "Human Motion
// Prediction via Spatio-Temporal Inpainting"), as their script computes it
// (magnux/MotionGAN, test.py, compute_ent_metrics). Over a *set* of sequences:
//   S_d(k) = sum_s |X_{s,d,k}|^2 + 1e-8,   p_d(k) = S_d(k) / sum_k S_d(k)
//   KL(a|b) = mean_d sum_k a_d(k) log(a_d(k) / b_d(k)),   entropy = mean_d -sum_k p log p
// reported both ways, KL(pred|gt) and KL(gt|pred). The 1e-8 is absolute, in the units of
// the features squared (radians^2 here). The script's features are Euler angles of each
// joint whose three exp-map dims vary (std >= 1e-4); pskl_expmap keeps the joints 1..31
// (dims 3j+3 .. 3j+5, the root's dims 0-5 left out as the Euler protocol does) whose three
// ground-truth exp-map dims all have population std >= 1e-4 over the whole set (the script
// tests each sequence on its own, which only works when all keep the same joints), and
// converts them like npss_expmap (the script has its own conversion, utils/npangles.py,
// whose angle convention we did not port). The script also scores quarters of each window;
// callers do that by slicing the frames.
//
// Bad segments. find_bad_segments slides a window (2 s) over a generated motion and compares
// each window's mean joint speed, acceleration and nearest-training-pose distance
// (eval/motion_stats.h, mm) with the same statistics of real data; runs of windows outside
// the bounds become named segments with start and end times, so that a motion that walks
// for 10 s and then stands still is reported as frozen from 10 s, not as "60% of the
// data's speed". The default bounds are issue 43's targets. The ends are accurate to the
// hop where the statistic crosses its bound at about half a window's change (a freeze
// halves the speed of a window half frozen); a change far beyond the bound (a jump to
// unseen poses) flags windows that hold only a little of it, up to half a window early.
//
//   const MotionReference ref = motion_reference(test_streams, train_streams, 5, 25.0);
//   const SegmentReport r = find_bad_segments(generated, 25.0, ref, train_streams, 5);
//   for (const Segment& s : r.segments) log(segment_kind_name(s.kind), s.start_s, s.end_s);
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "erd/core/frames.h"

namespace erd::eval {

// gt, pred: [N,T,D] row-major features (any unit; see above). Throws kNumeric when no
// ground-truth feature has any power (the weighted mean is then undefined).
double npss(std::span<const double> gt, std::span<const double> pred, Index N, Index T, Index D);

// NPSS of exp-map windows ([T, 99] each, equal shapes) on their protocol Euler angles.
double npss_expmap(const std::vector<Frames>& gt, const std::vector<Frames>& pred);

struct PowerSpectrumKl {
  double entropy_gt = 0.0;
  double entropy_pred = 0.0;
  double kl_pred_gt = 0.0;  // KL(pred | gt), the script's "PS KL(Gen|GT)"
  double kl_gt_pred = 0.0;  // KL(gt | pred)
};

// gt: [N_gt,T,D], pred: [N_pred,T,D] row-major; the two sets may differ in size.
PowerSpectrumKl pskl(std::span<const double> gt, Index N_gt, std::span<const double> pred,
                     Index N_pred, Index T, Index D);

// PSKL of two sets of exp-map windows (all [T, 99]) on the Euler angles of the moving joints.
PowerSpectrumKl pskl_expmap(const std::vector<Frames>& gt, const std::vector<Frames>& pred);

// Statistics of real motion of the kind being generated (motion_stats.h units).
struct MotionReference {
  double speed = 0.0;         // mm/s
  double acceleration = 0.0;  // mm/s^2
  double nearest_pose = 0.0;  // mm: real motion's own distance to the database
};

// Means over the `test` sequences of mean_joint_speed, mean_joint_acceleration and
// nearest_pose_distance to `database` (which must not contain the test frames, or the
// distance is 0). Each sequence counts once, whatever its length.
MotionReference motion_reference(const std::vector<Frames>& test,
                                 const std::vector<Frames>& database, Index stride, double fps);

// Bounds as multiples of the reference (issue 43's targets by default).
struct SegmentThresholds {
  double window_s = 2.0;
  double hop_s = 0.2;             // time resolution of the segment ends
  double min_speed = 0.5;         // below: frozen
  double max_speed = 1.5;         // above: too fast
  double max_acceleration = 2.0;  // above: jitter
  double max_nearest_pose = 1.5;  // above: drift
};

enum class SegmentKind { kFrozen, kTooFast, kJitter, kDrift };
std::string_view segment_kind_name(SegmentKind kind);  // "frozen", "too fast", ...

// Statistics of the frames [start_s, end_s) * fps.
struct WindowStats {
  double start_s = 0.0;
  double end_s = 0.0;
  double speed = 0.0;         // mean of joint_speeds over the window's frame pairs
  double acceleration = 0.0;  // mean of joint_accelerations over its frame triples
  double nearest_pose = 0.0;  // mean of nearest_pose_distances over its frames
};

// A maximal run of windows out of one bound. Window i stands for the times nearer to its
// centre than to any other window's centre (the first from 0, the last to the end), so a
// freeze at t0 starts near t0 rather than half a window early.
struct Segment {
  SegmentKind kind = SegmentKind::kFrozen;
  double start_s = 0.0;
  double end_s = 0.0;
};

struct SegmentReport {
  std::vector<WindowStats> windows;
  std::vector<Segment> segments;  // by kind, then by start
  Index count(SegmentKind kind) const;
};

// Whether one window breaks the bound of `kind` (find_bad_segments joins runs of such windows).
bool window_breaks(SegmentKind kind, const WindowStats& w, const MotionReference& reference,
                   const SegmentThresholds& thresholds);
// Whether it breaks any of the four.
bool window_out_of_bounds(const WindowStats& w, const MotionReference& reference,
                          const SegmentThresholds& thresholds);

// motion: [T, 99] exp-map frames at `fps`, T at least one window. Windows start every hop
// and one more ends at the last frame, so the tail is always covered. A window whose
// statistics are not finite (NaN frames) throws kNumeric.
SegmentReport find_bad_segments(const Frames& motion, double fps, const MotionReference& reference,
                                const std::vector<Frames>& database, Index stride,
                                const SegmentThresholds& thresholds = {});

}  // namespace erd::eval
