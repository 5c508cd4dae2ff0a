#include "erd/eval/synthesis.h"

#include <algorithm>
#include <cmath>

#include "erd/core/error.h"

namespace erd::eval {
namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Consecutive clips of `frames` (the remainder dropped); none when the motion is shorter.
void append_clips(const Frames& motion, Index frames, std::vector<Frames>& out) {
  for (Index start = 0; start + frames <= motion.rows(); start += frames) {
    out.push_back(motion.slice_rows(start, frames));
  }
}

WindowRatios window_ratios(const std::vector<WindowStats>& windows, const MotionReference& ref) {
  WindowRatios r;
  std::vector<double> speeds;
  for (const WindowStats& w : windows) {
    speeds.push_back(w.speed / ref.speed);
    r.acceleration_max = std::max(r.acceleration_max, w.acceleration / ref.acceleration);
    r.pose_max = std::max(r.pose_max, w.nearest_pose / ref.nearest_pose);
  }
  if (!speeds.empty()) {
    r.speed_min = *std::min_element(speeds.begin(), speeds.end());
    r.speed_max = *std::max_element(speeds.begin(), speeds.end());
    r.speed_median = median(speeds);
  }
  return r;
}

std::string fixed_or_dash(double v, int decimals) {
  return std::isfinite(v) ? io::format_fixed(v, decimals) : "-";
}

}  // namespace

ActionReference make_action_reference(const std::string& action, std::vector<Frames> train,
                                      const std::vector<Frames>& test,
                                      const SynthesisOptions& options) {
  ERD_CHECK(!train.empty() && !test.empty(), ErrorKind::kInvalidArgument, "synthesis: ", action,
            " needs training and test motion (", train.size(), " and ", test.size(), " streams)");
  ActionReference r;
  r.action = action;
  r.database = std::move(train);
  r.stats = motion_reference(test, r.database, options.stride, options.fps);
  for (const Frames& s : test) append_clips(s, options.clip_frames, r.test_clips);
  ERD_CHECK(!r.test_clips.empty(), ErrorKind::kInvalidArgument, "synthesis: no test stream of ",
            action, " holds a clip of ", options.clip_frames, " frames");
  return r;
}

std::vector<SynthesisPrefix> test_window_prefixes(const TestAction& action) {
  ERD_CHECK(action.testable(), ErrorKind::kNotFound, "synthesis: ", action.action,
            " is not testable (missing ", action.missing.empty() ? "" : action.missing.front(),
            ")");
  std::vector<SynthesisPrefix> out;
  for (std::size_t w = 0; w < action.windows.size(); ++w) {
    const data::TestWindow& win = action.windows[w];
    const Frames& seq = action.sequences[static_cast<std::size_t>(win.subaction - 1)];
    const Index end = win.start + data::kObservedFrames;
    out.push_back({action.action,
                   "S5/" + action.action + "_" + std::to_string(win.subaction) + " window " +
                       std::to_string(w) + " (frames " + std::to_string(win.start) + ".." +
                       std::to_string(end - 1) + ")",
                   seq.slice_rows(win.start, data::kObservedFrames),
                   seq.slice_rows(end, seq.rows() - end)});
  }
  return out;
}

std::vector<SynthesisPrefix> stream_prefixes(const std::string& action,
                                             const std::vector<Frames>& streams,
                                             const std::vector<std::string>& names,
                                             const std::vector<Index>& starts, Index observed) {
  ERD_CHECK(streams.size() == names.size(), ErrorKind::kInvalidArgument,
            "synthesis: ", streams.size(), " streams, ", names.size(), " names");
  std::vector<SynthesisPrefix> out;
  for (std::size_t s = 0; s < streams.size(); ++s) {
    for (Index start : starts) {
      ERD_CHECK(start >= observed && start < streams[s].rows(), ErrorKind::kInvalidArgument,
                names[s], ": a prefix of ", observed, " frames ending before frame ", start,
                " needs ", observed, " <= start < ", streams[s].rows(), " (its length)");
      out.push_back({action, names[s] + " at " + std::to_string(start),
                     streams[s].slice_rows(start - observed, observed),
                     streams[s].slice_rows(start, streams[s].rows() - start)});
    }
  }
  return out;
}

SynthesisJudgement judge_synthesis(const SynthesisPrefix& prefix, const Frames& generated,
                                   const ActionReference& reference,
                                   const SynthesisOptions& options) {
  SynthesisJudgement j;
  j.action = prefix.action;
  j.label = prefix.label;
  j.report = find_bad_segments(generated, options.fps, reference.stats, reference.database,
                               options.stride, options.thresholds);
  j.ratios = window_ratios(j.report.windows, reference.stats);
  if (prefix.truth.rows() >= options.npss_frames && generated.rows() >= options.npss_frames) {
    j.npss = npss_expmap({prefix.truth.slice_rows(0, options.npss_frames)},
                         {generated.slice_rows(0, options.npss_frames)});
  }
  return j;
}

std::vector<SynthesisJudgement> judge_real_motion(const std::vector<Frames>& test, Index frames,
                                                  const ActionReference& reference,
                                                  const SynthesisOptions& options) {
  std::vector<SynthesisJudgement> out;
  for (std::size_t s = 0; s < test.size(); ++s) {
    const Index n = test[s].rows();
    const Index pieces = std::max<Index>(1, n / frames);
    for (Index p = 0; p < pieces; ++p) {
      const Index len = pieces == 1 ? n : frames;
      SynthesisPrefix piece{reference.action,
                            "test stream " + std::to_string(s) + " frames " +
                                std::to_string(p * len) + ".." + std::to_string(p * len + len - 1),
                            {},
                            {}};
      out.push_back(judge_synthesis(piece, test[s].slice_rows(p * len, len), reference, options));
    }
  }
  return out;
}

SynthesisSummary summarize_synthesis(const std::vector<SynthesisJudgement>& judgements,
                                     const std::vector<Frames>& motions,
                                     const ActionReference& reference,
                                     const SynthesisOptions& options) {
  ERD_CHECK(judgements.size() == motions.size() && !judgements.empty(), ErrorKind::kInvalidArgument,
            "synthesis summary: ", judgements.size(), " judgements for ", motions.size(),
            " motions");
  SynthesisSummary s;
  s.action = reference.action;
  s.continuations = static_cast<Index>(judgements.size());
  std::vector<WindowStats> all_windows;
  std::vector<std::vector<double>> by_time;
  double npss_sum = 0.0;
  Index npss_count = 0;
  for (const SynthesisJudgement& j : judgements) {
    s.alive += j.alive() ? 1 : 0;
    s.frozen += j.report.count(SegmentKind::kFrozen) > 0 ? 1 : 0;
    s.too_fast += j.report.count(SegmentKind::kTooFast) > 0 ? 1 : 0;
    s.jitter += j.report.count(SegmentKind::kJitter) > 0 ? 1 : 0;
    s.drift += j.report.count(SegmentKind::kDrift) > 0 ? 1 : 0;
    all_windows.insert(all_windows.end(), j.report.windows.begin(), j.report.windows.end());
    // The last window may end at the last frame off the hop grid; the curve keeps the grid.
    for (std::size_t w = 0; w < j.report.windows.size(); ++w) {
      const double start = j.report.windows[w].start_s;
      const auto slot = static_cast<std::size_t>(std::lround(start / options.thresholds.hop_s));
      if (std::abs(start - static_cast<double>(slot) * options.thresholds.hop_s) > 1e-6) continue;
      if (by_time.size() <= slot) by_time.resize(slot + 1);
      by_time[slot].push_back(j.report.windows[w].speed / reference.stats.speed);
    }
    if (std::isfinite(j.npss)) {
      npss_sum += j.npss;
      ++npss_count;
    }
  }
  s.ratios = window_ratios(all_windows, reference.stats);
  if (!all_windows.empty()) {
    const auto out =
        std::count_if(all_windows.begin(), all_windows.end(), [&](const WindowStats& w) {
          return window_out_of_bounds(w, reference.stats, options.thresholds);
        });
    s.windows_out = static_cast<double>(out) / static_cast<double>(all_windows.size());
  }
  for (auto& v : by_time) s.speed_by_time.push_back(median(std::move(v)));
  if (npss_count > 0) s.npss = npss_sum / static_cast<double>(npss_count);
  std::vector<Frames> clips;
  for (const Frames& m : motions) append_clips(m, options.clip_frames, clips);
  if (!clips.empty())
    s.pskl = pskl_expmap(reference.test_clips, clips);
  else
    s.pskl = {std::nan(""), std::nan(""), std::nan(""), std::nan("")};
  return s;
}

std::string describe_segments(const SegmentReport& report) {
  if (report.segments.empty()) return "alive";
  std::string out;
  for (const Segment& seg : report.segments) {
    if (!out.empty()) out += "; ";
    out += std::string(segment_kind_name(seg.kind)) + " " + io::format_fixed(seg.start_s, 1) + "-" +
           io::format_fixed(seg.end_s, 1) + " s";
  }
  return out;
}

io::Table summary_table(const std::vector<std::pair<std::string, SynthesisSummary>>& rows) {
  io::Table t;
  t.header = {"model",
              "action",
              "alive",
              "frozen",
              "too fast",
              "jitter",
              "drift",
              "2 s windows out of bounds",
              "speed ratio: min",
              "median",
              "max",
              "acceleration ratio: max",
              "nearest-pose ratio: max",
              "NPSS (first 4 s)",
              "PSKL (synthesis | test)",
              "PSKL (test | synthesis)"};
  for (const auto& [model, s] : rows) {
    const std::string n = " of " + std::to_string(s.continuations);
    t.rows.push_back(
        {model, s.action, std::to_string(s.alive) + n, std::to_string(s.frozen),
         std::to_string(s.too_fast), std::to_string(s.jitter), std::to_string(s.drift),
         io::format_fixed(100.0 * s.windows_out, 1) + " %", io::format_fixed(s.ratios.speed_min, 2),
         io::format_fixed(s.ratios.speed_median, 2), io::format_fixed(s.ratios.speed_max, 2),
         io::format_fixed(s.ratios.acceleration_max, 2), io::format_fixed(s.ratios.pose_max, 2),
         fixed_or_dash(s.npss, 3), fixed_or_dash(s.pskl.kl_pred_gt, 4),
         fixed_or_dash(s.pskl.kl_gt_pred, 4)});
  }
  return t;
}

io::Table continuation_table(
    const std::vector<std::pair<std::string, std::vector<SynthesisJudgement>>>& models) {
  io::Table t;
  t.header = {"model",
              "action",
              "prefix",
              "alive",
              "segments",
              "speed_min",
              "speed_median",
              "speed_max",
              "acceleration_max",
              "nearest_pose_max",
              "npss"};
  for (const auto& [model, judgements] : models) {
    for (const SynthesisJudgement& j : judgements) {
      t.rows.push_back(
          {model, j.action, j.label, j.alive() ? "1" : "0", describe_segments(j.report),
           io::format_shortest(j.ratios.speed_min), io::format_shortest(j.ratios.speed_median),
           io::format_shortest(j.ratios.speed_max), io::format_shortest(j.ratios.acceleration_max),
           io::format_shortest(j.ratios.pose_max),
           std::isfinite(j.npss) ? io::format_shortest(j.npss) : ""});
    }
  }
  return t;
}

io::Table speed_curve_table(const std::vector<std::pair<std::string, SynthesisSummary>>& rows,
                            const SynthesisOptions& options) {
  io::Table t;
  t.header = {"time_s"};
  std::size_t longest = 0;
  for (const auto& [model, s] : rows) {
    t.header.push_back(model + " " + s.action);
    longest = std::max(longest, s.speed_by_time.size());
  }
  for (std::size_t i = 0; i < longest; ++i) {
    // A window stands for its centre.
    std::vector<std::string> row = {io::format_fixed(
        static_cast<double>(i) * options.thresholds.hop_s + 0.5 * options.thresholds.window_s, 1)};
    for (const auto& [model, s] : rows) {
      row.push_back(i < s.speed_by_time.size() ? io::format_shortest(s.speed_by_time[i]) : "");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace erd::eval
