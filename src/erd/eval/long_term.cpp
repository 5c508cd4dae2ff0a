#include "erd/eval/long_term.h"

#include <algorithm>
#include <cmath>
#include <complex>

#include <unsupported/Eigen/FFT>

#include "erd/core/error.h"
#include "erd/eval/euler_error.h"
#include "erd/eval/motion_stats.h"
#include "erd/kinematics/skeleton.h"

namespace erd::eval {
namespace {

using Spectrum = std::vector<std::complex<double>>;

// The full DFT (T bins) over time of one feature of one sequence of x: [N,T,D]. Eigen's
// FFT (kissfft) takes any length, as numpy's does, so T is not padded: padding would change
// the bins and with them both metrics. The result stays valid until the next call.
class FeatureDft {
 public:
  FeatureDft(Index T, Index D) : T_(T), D_(D), series_(static_cast<std::size_t>(T)) {}
  const Spectrum& operator()(std::span<const double> x, Index s, Index d) {
    for (Index t = 0; t < T_; ++t) series_[t] = x[(s * T_ + t) * D_ + d];
    fft_.fwd(X_, series_);
    return X_;
  }

 private:
  Index T_, D_;
  std::vector<double> series_;
  Spectrum X_;
  Eigen::FFT<double> fft_;
};

void check_set(std::span<const double> x, Index N, Index T, Index D, const char* what) {
  ERD_CHECK(N >= 1 && T >= 1 && D >= 1, ErrorKind::kShape, what, ": shape ", N, "x", T, "x", D,
            ", expected at least one sequence, frame and feature");
  ERD_CHECK(static_cast<Index>(x.size()) == N * T * D, ErrorKind::kShape, what, " has ", x.size(),
            " values, expected N*T*D = ", N, "*", T, "*", D, " = ", N * T * D);
}

// Windows of exp-map frames, all of one shape, as [N, T, 99] protocol Euler angles.
std::vector<double> euler_set(const std::vector<Frames>& windows, const Frames& like,
                              const char* what) {
  std::vector<double> out;
  for (const Frames& w : windows) {
    ERD_CHECK(w.rows() == like.rows() && w.cols() == like.cols(), ErrorKind::kShape, what,
              ": a window is ", w.rows(), "x", w.cols(), ", expected ", like.rows(), "x",
              like.cols());
    const std::vector<double> e = to_protocol_euler(w);
    out.insert(out.end(), e.begin(), e.end());
  }
  return out;
}

// The joints (1 .. (D-3)/3 - 1) whose three exp-map dims all have a population std of at
// least 1e-4 over every frame of every window: the reference's test for a moving joint.
std::vector<Index> moving_joints(const std::vector<Frames>& windows) {
  const Index D = windows.front().cols();
  std::vector<double> sum(static_cast<std::size_t>(D), 0.0), sq(sum);
  double frames = 0.0;
  for (const Frames& w : windows) {
    for (Index t = 0; t < w.rows(); ++t) {
      for (Index d = 0; d < D; ++d) {
        const double v = w(t, d);
        sum[d] += v;
        sq[d] += v * v;
      }
    }
    frames += static_cast<double>(w.rows());
  }
  const auto moves = [&](Index d) {
    const double mean = sum[d] / frames;
    return std::sqrt(std::max(0.0, sq[d] / frames - mean * mean)) >= 1e-4;
  };
  std::vector<Index> joints;
  for (Index j = 1; j < (D - 3) / 3; ++j) {
    const Index d = kinematics::h36m_rotation_dim(j);
    if (moves(d) && moves(d + 1) && moves(d + 2)) joints.push_back(j);
  }
  return joints;
}

// [N, T, D] -> [N, T, 3 * joints.size()]: the dims of the given joints.
std::vector<double> gather_joints(const std::vector<double>& x, Index D,
                                  const std::vector<Index>& joints) {
  std::vector<double> out;
  for (std::size_t row = 0; row < x.size(); row += static_cast<std::size_t>(D)) {
    for (const Index j : joints) {
      const auto d = static_cast<std::size_t>(kinematics::h36m_rotation_dim(j));
      out.insert(out.end(), {x[row + d], x[row + d + 1], x[row + d + 2]});
    }
  }
  return out;
}

// S_d(k) = sum_s |X_{s,d,k}|^2 + 1e-8, normalised over k: [T, D].
std::vector<double> set_spectrum(std::span<const double> x, Index N, Index T, Index D) {
  std::vector<double> p(static_cast<std::size_t>(T * D), 0.0);
  FeatureDft dft(T, D);
  for (Index s = 0; s < N; ++s) {
    for (Index d = 0; d < D; ++d) {
      const Spectrum& X = dft(x, s, d);
      for (Index k = 0; k < T; ++k) p[k * D + d] += std::norm(X[k]);
    }
  }
  for (Index d = 0; d < D; ++d) {
    double total = 0.0;
    for (Index k = 0; k < T; ++k) total += (p[k * D + d] += 1e-8);
    for (Index k = 0; k < T; ++k) p[k * D + d] /= total;
  }
  return p;
}

// mean_d sum_k a log(a / b) over [T, D] spectra.
double mean_kl(const std::vector<double>& a, const std::vector<double>& b, Index T, Index D) {
  double total = 0.0;
  for (Index i = 0; i < T * D; ++i) total += a[i] * std::log(a[i] / b[i]);
  return total / static_cast<double>(D);
}

double mean_entropy(const std::vector<double>& p, Index D) {
  double total = 0.0;
  for (const double v : p) total -= v * std::log(v);
  return total / static_cast<double>(D);
}

double mean_over(const std::vector<double>& v, Index first, Index count) {
  double sum = 0.0;
  for (Index i = first; i < first + count; ++i) sum += v[i];
  return sum / static_cast<double>(count);
}

}  // namespace

double npss(std::span<const double> gt, std::span<const double> pred, Index N, Index T, Index D) {
  check_set(gt, N, T, D, "npss: ground truth");
  check_set(pred, N, T, D, "npss: prediction");
  // The CDF of the normalised power Re(X_k)^2 (left 0 without power, as the script does),
  // whose L1 distance is the EMD of two 1-D histograms; returns the total power.
  const auto cdf = [T](const Spectrum& X, std::vector<double>& c) {
    double total = 0.0;
    for (Index k = 0; k < T; ++k) {
      c[k] = X[k].real() * X[k].real();
      total += c[k];
    }
    double run = 0.0;
    for (Index k = 0; k < T; ++k) {
      if (total != 0.0) run += c[k] / total;
      c[k] = run;
    }
    return total;
  };
  FeatureDft dft_gt(T, D), dft_pred(T, D);
  std::vector<double> c_gt(static_cast<std::size_t>(T)), c_pred(c_gt);
  double weighted = 0.0, weights = 0.0;
  for (Index s = 0; s < N; ++s) {
    for (Index d = 0; d < D; ++d) {
      const double weight = cdf(dft_gt(gt, s, d), c_gt);
      cdf(dft_pred(pred, s, d), c_pred);
      double emd = 0.0;
      for (Index k = 0; k < T; ++k) emd += std::abs(c_pred[k] - c_gt[k]);
      weighted += weight * emd;
      weights += weight;
    }
  }
  ERD_CHECK(weights > 0.0, ErrorKind::kNumeric,
            "npss: the ground truth has no power in any feature, so the power-weighted mean "
            "is undefined");
  return weighted / weights;
}

double npss_expmap(const std::vector<Frames>& gt, const std::vector<Frames>& pred) {
  ERD_CHECK(!gt.empty() && gt.size() == pred.size(), ErrorKind::kShape, "npss_expmap: ", gt.size(),
            " ground-truth windows and ", pred.size(),
            " predictions, expected the same number, at least 1");
  const Frames& like = gt.front();
  return npss(euler_set(gt, like, "npss_expmap"), euler_set(pred, like, "npss_expmap"),
              static_cast<Index>(gt.size()), like.rows(), like.cols());
}

PowerSpectrumKl pskl(std::span<const double> gt, Index N_gt, std::span<const double> pred,
                     Index N_pred, Index T, Index D) {
  check_set(gt, N_gt, T, D, "pskl: ground truth");
  check_set(pred, N_pred, T, D, "pskl: prediction");
  const std::vector<double> p = set_spectrum(gt, N_gt, T, D);
  const std::vector<double> q = set_spectrum(pred, N_pred, T, D);
  return {.entropy_gt = mean_entropy(p, D),
          .entropy_pred = mean_entropy(q, D),
          .kl_pred_gt = mean_kl(q, p, T, D),
          .kl_gt_pred = mean_kl(p, q, T, D)};
}

PowerSpectrumKl pskl_expmap(const std::vector<Frames>& gt, const std::vector<Frames>& pred) {
  ERD_CHECK(!gt.empty() && !pred.empty(), ErrorKind::kShape,
            "pskl_expmap: needs at least one window in each set, got ", gt.size(), " and ",
            pred.size());
  const Frames& like = gt.front();
  const std::vector<Index> joints = moving_joints(gt);
  ERD_CHECK(!joints.empty(), ErrorKind::kInvalidArgument,
            "pskl_expmap: no joint of the ground truth moves (exp-map std >= 1e-4)");
  const Index D = like.cols();
  return pskl(gather_joints(euler_set(gt, like, "pskl_expmap"), D, joints),
              static_cast<Index>(gt.size()),
              gather_joints(euler_set(pred, like, "pskl_expmap"), D, joints),
              static_cast<Index>(pred.size()), like.rows(), 3 * static_cast<Index>(joints.size()));
}

MotionReference motion_reference(const std::vector<Frames>& test,
                                 const std::vector<Frames>& database, Index stride, double fps) {
  ERD_CHECK(!test.empty(), ErrorKind::kInvalidArgument, "motion_reference: no test sequence");
  MotionReference r;
  for (const Frames& s : test) {
    r.speed += mean_joint_speed(s, fps);
    r.acceleration += mean_joint_acceleration(s, fps);
    r.nearest_pose += nearest_pose_distance(s, database, stride);
  }
  const auto n = static_cast<double>(test.size());
  return {
      .speed = r.speed / n, .acceleration = r.acceleration / n, .nearest_pose = r.nearest_pose / n};
}

std::string_view segment_kind_name(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::kFrozen:
      return "frozen";
    case SegmentKind::kTooFast:
      return "too fast";
    case SegmentKind::kJitter:
      return "jitter";
    case SegmentKind::kDrift:
      return "drift";
  }
  throw Error(ErrorKind::kInternal, "segment_kind_name: unknown kind");
}

Index SegmentReport::count(SegmentKind kind) const {
  return std::count_if(segments.begin(), segments.end(),
                       [kind](const Segment& s) { return s.kind == kind; });
}

SegmentReport find_bad_segments(const Frames& motion, double fps, const MotionReference& reference,
                                const std::vector<Frames>& database, Index stride,
                                const SegmentThresholds& thresholds) {
  const SegmentThresholds& th = thresholds;
  ERD_CHECK(fps > 0.0 && th.window_s > 0.0 && th.hop_s > 0.0, ErrorKind::kInvalidArgument,
            "find_bad_segments: fps ", fps, ", window ", th.window_s, " s and hop ", th.hop_s,
            " s must be positive");
  ERD_CHECK(reference.speed > 0.0 && reference.acceleration > 0.0 && reference.nearest_pose > 0.0,
            ErrorKind::kInvalidArgument, "find_bad_segments: reference speed ", reference.speed,
            ", acceleration ", reference.acceleration, " and nearest pose ", reference.nearest_pose,
            " must be positive (a nearest pose of 0 means the test frames are in the database)");
  ERD_CHECK(0.0 < th.min_speed && th.min_speed < th.max_speed && th.max_acceleration > 0.0 &&
                th.max_nearest_pose > 0.0,
            ErrorKind::kInvalidArgument,
            "find_bad_segments: expected 0 < min_speed < max_speed and positive bounds");
  const Index W = std::lround(th.window_s * fps);
  const Index hop = std::max<Index>(1, std::lround(th.hop_s * fps));
  const Index T = motion.rows();
  // 3 frames is the least that has an acceleration.
  ERD_CHECK(W >= 3 && T >= W, ErrorKind::kInvalidArgument, "find_bad_segments: window of ", W,
            " frames (", th.window_s, " s at ", fps, " fps) on ", T,
            " frames, expected 3 <= window <= frames");
  const std::vector<double> speed = joint_speeds(motion, fps);
  const std::vector<double> accel = joint_accelerations(motion, fps);
  const std::vector<double> nearest = nearest_pose_distances(motion, database, stride);

  std::vector<Index> starts;
  for (Index s = 0; s + W <= T; s += hop) starts.push_back(s);
  if (starts.back() + W < T) starts.push_back(T - W);

  SegmentReport report;
  for (const Index s : starts) {
    // Frames [s, s+W) hold W-1 frame pairs (speed[s..]) and W-2 triples (accel[s..]).
    report.windows.push_back({.start_s = static_cast<double>(s) / fps,
                              .end_s = static_cast<double>(s + W) / fps,
                              .speed = mean_over(speed, s, W - 1),
                              .acceleration = mean_over(accel, s, W - 2),
                              .nearest_pose = mean_over(nearest, s, W)});
    // NaN compares false with every bound, so an exploded motion would pass unflagged.
    const WindowStats& w = report.windows.back();
    ERD_CHECK(
        std::isfinite(w.speed) && std::isfinite(w.acceleration) && std::isfinite(w.nearest_pose),
        ErrorKind::kNumeric, "find_bad_segments: the window from ", w.start_s, " s has speed ",
        w.speed, ", acceleration ", w.acceleration, " and nearest pose ", w.nearest_pose);
  }
  const auto& windows = report.windows;
  const auto n = static_cast<Index>(windows.size());
  const auto centre = [&](Index i) { return 0.5 * (windows[i].start_s + windows[i].end_s); };
  const auto owned_from = [&](Index i) { return i == 0 ? 0.0 : 0.5 * (centre(i - 1) + centre(i)); };
  const auto owned_to = [&](Index i) {
    return i == n - 1 ? static_cast<double>(T) / fps : 0.5 * (centre(i) + centre(i + 1));
  };
  const auto is_bad = [&](SegmentKind kind, const WindowStats& w) {
    return window_breaks(kind, w, reference, th);
  };
  for (const SegmentKind kind :
       {SegmentKind::kFrozen, SegmentKind::kTooFast, SegmentKind::kJitter, SegmentKind::kDrift}) {
    for (Index i = 0; i < n; ++i) {
      if (!is_bad(kind, windows[i])) continue;
      Index last = i;
      while (last + 1 < n && is_bad(kind, windows[last + 1])) ++last;
      report.segments.push_back({.kind = kind, .start_s = owned_from(i), .end_s = owned_to(last)});
      i = last;
    }
  }
  return report;
}

bool window_breaks(SegmentKind kind, const WindowStats& w, const MotionReference& reference,
                   const SegmentThresholds& th) {
  switch (kind) {
    case SegmentKind::kFrozen:
      return w.speed < th.min_speed * reference.speed;
    case SegmentKind::kTooFast:
      return w.speed > th.max_speed * reference.speed;
    case SegmentKind::kJitter:
      return w.acceleration > th.max_acceleration * reference.acceleration;
    case SegmentKind::kDrift:
      return w.nearest_pose > th.max_nearest_pose * reference.nearest_pose;
  }
  return false;
}

bool window_out_of_bounds(const WindowStats& w, const MotionReference& reference,
                          const SegmentThresholds& th) {
  for (const SegmentKind kind :
       {SegmentKind::kFrozen, SegmentKind::kTooFast, SegmentKind::kJitter, SegmentKind::kDrift}) {
    if (window_breaks(kind, w, reference, th)) return true;
  }
  return false;
}

}  // namespace erd::eval
