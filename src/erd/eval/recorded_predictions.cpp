#include "erd/eval/recorded_predictions.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <unordered_map>
#include <utility>

#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/eval/mpjpe.h"
#include "erd/io/json.h"
#include "erd/io/table.h"
#include "erd/kinematics/forward_kinematics.h"

namespace erd::eval {
namespace {

// Frames of the ERD paper's Table 1 readings (report.h): cumulative errors up to 560 ms.
constexpr Index kTable1Frames = 14;
using kinematics::kPositionDims;  // a frame of 3-D positions: 32 joints, x y z

std::vector<float> to_f32(const io::NpyArray& a) {
  if (a.dtype == io::NpyDtype::kFloat32) return a.f32;
  std::vector<float> out(a.f64.size());
  std::transform(a.f64.begin(), a.f64.end(), out.begin(),
                 [](double v) { return static_cast<float>(v); });
  return out;
}

// FNV-1a over the bytes of a window's observed frames: a first filter before the exact
// comparison, so that finding a window costs one pass over its frames.
std::uint64_t fingerprint(std::span<const float> values) {
  std::uint64_t h = 1469598103934665603ull;
  const auto* p = reinterpret_cast<const unsigned char*>(values.data());
  for (std::size_t i = 0; i < values.size_bytes(); ++i) h = (h ^ p[i]) * 1099511628211ull;
  return h;
}

std::span<const float> observed_rows(const TestAction& a, const data::TestWindow& w) {
  const Frames& seq = a.sequences[w.subaction - 1];
  return seq.values().subspan(static_cast<std::size_t>(w.start * seq.cols()),
                              static_cast<std::size_t>(data::kObservedFrames * seq.cols()));
}

std::string protocol_flags(const TestProtocol& p) {
  std::string s = "--protocol " + window_protocol_name(p.windows);
  if (p.windows == WindowProtocol::kAll) s += " --stride " + std::to_string(p.stride);
  return s;
}

}  // namespace

std::vector<WindowListing> list_windows(const TestSet& test, Index observe) {
  ERD_CHECK(observe >= 1, ErrorKind::kInvalidArgument, "observe: ", observe,
            " frames; expected at least 1");
  std::vector<WindowListing> out;
  for (const auto& a : test.actions) {
    for (std::size_t i = 0; i < a.windows.size(); ++i) {
      const data::TestWindow& w = a.windows[i];
      const Index first_predicted = w.start + data::kObservedFrames;
      ERD_CHECK(first_predicted >= observe, ErrorKind::kInvalidArgument, a.action, " window ", i,
                " (sub-action ", w.subaction, ") predicts from frame ", first_predicted,
                ": fewer than the ", observe, " observed frames asked for precede it");
      out.push_back({a.action, static_cast<Index>(i), w.subaction, first_predicted - observe,
                     first_predicted});
    }
  }
  return out;
}

std::string listing_csv(const std::vector<WindowListing>& windows,
                        const std::vector<std::string>& provenance) {
  io::Table t;
  t.header = {"action", "window", "subaction", "first_observed", "first_predicted"};
  for (const auto& w : windows) {
    t.rows.push_back({w.action, std::to_string(w.window), std::to_string(w.subaction),
                      std::to_string(w.first_observed), std::to_string(w.first_predicted)});
  }
  std::string out;
  for (const auto& line : provenance) out += "# " + line + "\n";
  return out + io::to_csv(t);
}

std::string listing_json(const TestSet& test, const std::vector<WindowListing>& windows,
                         Index observe, const std::vector<std::string>& provenance) {
  using io::JsonValue;
  auto strings = [](const std::vector<std::string>& v) {
    JsonValue::Array out;
    for (const auto& x : v) out.push_back(JsonValue::string(x));
    return JsonValue::array(std::move(out));
  };
  JsonValue::Array actions;
  for (const auto& ta : test.actions) {
    JsonValue::Object a{{"action", JsonValue::string(ta.action)}};
    if (!ta.testable()) {
      a.emplace_back("missing", strings(ta.missing));
    } else {
      JsonValue::Array listed;
      for (const auto& w : windows) {
        if (w.action != ta.action) continue;
        listed.push_back(
            JsonValue::object({{"subaction", JsonValue::integer(w.subaction)},
                               {"first_observed", JsonValue::integer(w.first_observed)},
                               {"first_predicted", JsonValue::integer(w.first_predicted)}}));
      }
      a.emplace_back("windows", JsonValue::array(std::move(listed)));
    }
    actions.push_back(JsonValue::object(std::move(a)));
  }
  const JsonValue doc = JsonValue::object(
      {{"provenance", strings(provenance)},
       {"protocol", JsonValue::string(window_protocol_name(test.protocol.windows))},
       {"stride", JsonValue::integer(test.protocol.stride)},
       {"fps", JsonValue::integer(25)},
       {"observed_frames", JsonValue::integer(observe)},
       {"predicted_frames", JsonValue::integer(data::kFutureFrames)},
       {"actions", JsonValue::array(std::move(actions), JsonValue::Layout::kLines)}},
      JsonValue::Layout::kLines);
  return io::to_json(doc, io::JsonStyle::kReadable) + "\n";
}

std::vector<io::NpzMember> prefix_arrays(const TestSet& test, Index observe) {
  const std::vector<WindowListing> windows = list_windows(test, observe);
  std::vector<io::NpzMember> out;
  for (const auto& a : test.actions) {
    if (!a.testable()) continue;
    const Index dims = a.sequences[0].cols();
    std::vector<float> values;
    values.reserve(a.windows.size() * static_cast<std::size_t>(observe * dims));
    for (const WindowListing& w : windows) {
      if (w.action != a.action) continue;
      const Frames& seq = a.sequences[w.subaction - 1];
      const auto rows = seq.values().subspan(static_cast<std::size_t>(w.first_observed * dims),
                                             static_cast<std::size_t>(observe * dims));
      values.insert(values.end(), rows.begin(), rows.end());
    }
    out.push_back(
        {a.action, io::NpyArray::from_f32({static_cast<Index>(a.windows.size()), observe, dims},
                                          std::move(values))});
  }
  return out;
}

Index frames_read(const TestSet& test, std::span<const Metric> metrics,
                  std::span<const int> horizons_ms) {
  Index frames = 1;
  for (int ms : horizons_ms) frames = std::max(frames, horizon_frame(ms) + 1);
  const bool table1 =
      test.protocol.windows == WindowProtocol::kSrnn8 &&
      std::find(metrics.begin(), metrics.end(), Metric::kEuler) != metrics.end() &&
      std::any_of(test.actions.begin(), test.actions.end(),
                  [](const TestAction& a) { return a.action == "walking" && a.testable(); });
  return table1 ? std::max(frames, kTable1Frames) : frames;
}

struct RecordedPredictions::Lookup {
  struct Window {
    std::size_t action;
    Index window;
  };
  const TestSet* test = nullptr;
  Index frames = 0;
  std::vector<std::vector<float>> values;  // per test action: [windows, frames, dims]
  std::unordered_map<std::uint64_t, std::vector<Window>> by_fingerprint;
  // Calls so far per group of windows with identical observed frames, keyed by the group's
  // first window (action * 2^32 + window).
  std::map<std::uint64_t, std::size_t> calls;

  Frames predict(const Frames& observed, Index n_future) {
    ERD_CHECK(n_future >= 0 && n_future <= data::kFutureFrames, ErrorKind::kInternal,
              "recorded predictions: ", n_future, " future frames asked for, at most ",
              data::kFutureFrames, " are scored");
    std::vector<Window> same;
    if (const auto it = by_fingerprint.find(fingerprint(observed.values()));
        it != by_fingerprint.end()) {
      for (const Window& w : it->second) {
        const TestAction& a = test->actions[w.action];
        const auto rows = observed_rows(a, a.windows[static_cast<std::size_t>(w.window)]);
        if (rows.size() == observed.values().size() &&
            std::memcmp(rows.data(), observed.values().data(), rows.size_bytes()) == 0)
          same.push_back(w);
      }
    }
    ERD_CHECK(!same.empty(), ErrorKind::kInternal,
              "recorded predictions: no test window observes the frames the evaluation gave");
    const std::uint64_t group = (std::uint64_t{same.front().action} << 32) |
                                static_cast<std::uint64_t>(same.front().window);
    const Window w = same[calls[group]++ % same.size()];
    const Index dims = test->actions[w.action].sequences[0].cols();
    const float* first = values[w.action].data() + w.window * frames * dims;
    Frames out(n_future, dims);
    for (Index t = 0; t < n_future; ++t) {
      const float* row = first + std::min(t, frames - 1) * dims;
      std::copy(row, row + dims, out.row(t).begin());
    }
    return out;
  }
};

RecordedPredictions::RecordedPredictions(const TestSet& test, std::vector<io::NpzMember> arrays,
                                         const std::string& source, Index min_frames)
    : lookup_(std::make_shared<Lookup>()) {
  ERD_CHECK(min_frames >= 1 && min_frames <= data::kFutureFrames, ErrorKind::kInvalidArgument,
            "RecordedPredictions: min_frames ", min_frames, " outside [1, ", data::kFutureFrames,
            "]");
  std::vector<std::string> testable;
  for (const auto& a : test.actions) {
    if (a.testable()) testable.push_back(a.action);
  }
  std::string expected_names;
  for (const auto& n : testable) expected_names += (expected_names.empty() ? "" : ", ") + n;
  for (const auto& m : arrays) {
    ERD_CHECK(std::find(data::kH36mActions.begin(), data::kH36mActions.end(), m.name) !=
                  data::kH36mActions.end(),
              ErrorKind::kParse, source, ": array '", m.name,
              "' is not named after a Human3.6M action; expected one array per scored action (",
              expected_names, ")");
    if (std::find(testable.begin(), testable.end(), m.name) == testable.end())
      ignored_.push_back(m.name);
  }
  Lookup& l = *lookup_;
  l.test = &test;
  l.values.resize(test.actions.size());
  for (std::size_t ai = 0; ai < test.actions.size(); ++ai) {
    const TestAction& a = test.actions[ai];
    if (!a.testable()) continue;
    const auto it = std::find_if(arrays.begin(), arrays.end(),
                                 [&](const io::NpzMember& m) { return m.name == a.action; });
    const auto windows = static_cast<Index>(a.windows.size());
    ERD_CHECK(it != arrays.end(), ErrorKind::kNotFound, source, ": no array named ", a.action,
              "; expected one per scored action (", expected_names, "), each [", windows,
              ", F, 99] (exp maps) or [", windows, ", F, 32, 3] (positions, mm)");
    const io::NpyArray& p = it->array;
    // Exp maps [W, F, 99], or positions [W, F, 32, 3] / [W, F, 96]: the first array decides,
    // the others must agree.
    const bool positions =
        p.shape.size() == 4 || (p.shape.size() == 3 && p.shape[2] == kPositionDims);
    ERD_CHECK(frames_ == 0 || positions == positions_, ErrorKind::kShape, source, ": ", a.action,
              " holds ", positions ? "positions" : "exp maps", " and the arrays before it ",
              positions_ ? "positions" : "exp maps", "; expected one kind for every action");
    positions_ = positions;
    const Index dims = positions ? kPositionDims : a.sequences[0].cols();
    const std::string want = "[" + std::to_string(windows) + ", F, " +
                             (positions ? std::string("32, 3] (positions, mm)")
                                        : std::to_string(dims) + "] (exp maps)") +
                             " with F from " + std::to_string(min_frames) + " to " +
                             std::to_string(data::kFutureFrames) + " predicted frames";
    const std::string what = source + ": " + a.action + " has shape " + p.shape_string();
    ERD_CHECK(p.shape.size() == 3 || (p.shape.size() == 4 && p.shape[2] == 32 && p.shape[3] == 3),
              ErrorKind::kShape, what, "; expected ", want);
    ERD_CHECK(p.shape[0] == windows, ErrorKind::kShape, what, ": ", p.shape[0],
              " windows, expected ", windows, " (erd windows ", protocol_flags(test.protocol),
              " lists them, in this order)");
    ERD_CHECK(p.shape[2] == dims || positions, ErrorKind::kShape, what, ": ", p.shape[2],
              " values a frame, expected ", dims, " (exp maps, docs/spec/motion_data.md 1) or ",
              kPositionDims, " (32 joint positions, docs/spec/mpjpe.md)");
    ERD_CHECK(p.shape[1] >= min_frames && p.shape[1] <= data::kFutureFrames, ErrorKind::kShape,
              what, ": ", p.shape[1], " frames a window, expected from ", min_frames,
              " (the frames the asked horizons and tables read) to ", data::kFutureFrames);
    ERD_CHECK(frames_ == 0 || p.shape[1] == frames_, ErrorKind::kShape, what, ": ", p.shape[1],
              " frames a window, the arrays before it have ", frames_,
              "; expected the same number for every action");
    frames_ = p.shape[1];
    std::vector<float> v = to_f32(p);
    // After the rounding to float32: a float64 beyond float's range is refused here too.
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::isfinite(v[k])) continue;
      const auto i = static_cast<Index>(k);
      const Index w = i / (frames_ * dims), t = i / dims % frames_, d = i % dims;
      const data::TestWindow& tw = a.windows[static_cast<std::size_t>(w)];
      const double value = p.dtype == io::NpyDtype::kFloat32 ? p.f32[k] : p.f64[k];
      throw Error(
          ErrorKind::kNumeric,
          detail::concat(
              source, ": ", a.action, " window ", w, " (sub-action ", tw.subaction,
              ", first predicted frame ", tw.start + data::kObservedFrames, "), frame ", t, " (",
              40 * (t + 1), " ms), value ", d, ": ", value,
              positions_ ? "; expected finite positions" : "; expected finite exp-map values"));
    }
    l.values[ai] = std::move(v);
    for (Index w = 0; w < windows; ++w) {
      l.by_fingerprint[fingerprint(observed_rows(a, a.windows[static_cast<std::size_t>(w)]))]
          .push_back({ai, w});
    }
  }
  l.frames = frames_;
}

std::vector<std::vector<ActionResult>> RecordedPredictions::score_positions(
    std::span<const Metric> metrics) const {
  ERD_CHECK(positions_, ErrorKind::kInternal, "score_positions: the predictions are exp maps");
  const TestSet& test = *lookup_->test;
  const kinematics::Skeleton& skeleton = kinematics::h36m_skeleton();
  std::vector<std::vector<ActionResult>> out;
  for (const Metric m : metrics) {
    ERD_CHECK(m != Metric::kEuler, ErrorKind::kInvalidArgument,
              "3-D positions have no joint angles to score in Euler angles; use --metric mpjpe "
              "(or mpjpe22)");
    std::vector<ActionResult>& results = out.emplace_back();
    for (std::size_t ai = 0; ai < test.actions.size(); ++ai) {
      const TestAction& a = test.actions[ai];
      ActionResult& r = results.emplace_back();
      r.action = a.action;
      r.missing = a.missing;
      if (!a.testable()) continue;
      r.mean_errors.assign(data::kFutureFrames, 0.0);
      const std::vector<float>& values = lookup_->values[ai];
      for (std::size_t w = 0; w < a.windows.size(); ++w) {
        const data::TestWindow& tw = a.windows[w];
        const Frames& seq = a.sequences[static_cast<std::size_t>(tw.subaction - 1)];
        std::vector<double> e(data::kFutureFrames);
        for (Index t = 0; t < data::kFutureFrames; ++t) {
          const auto truth = kinematics::joint_positions_root_relative(
              skeleton, seq.row(tw.start + data::kObservedFrames + t));
          // Frames past the recorded ones repeat the last, which no report reads (frames_read).
          const float* row =
              values.data() +
              (static_cast<Index>(w) * frames_ + std::min(t, frames_ - 1)) * kPositionDims;
          std::vector<Eigen::Vector3d> pred(32);
          for (Index j = 0; j < 32; ++j) pred[j] = {row[3 * j], row[3 * j + 1], row[3 * j + 2]};
          e[static_cast<std::size_t>(t)] =
              m == Metric::kMpjpe ? mpjpe_literature(truth, pred) : mpjpe22(truth, pred);
          r.mean_errors[static_cast<std::size_t>(t)] += e[static_cast<std::size_t>(t)];
        }
        r.window_errors.push_back(std::move(e));
      }
      for (double& v : r.mean_errors) v /= static_cast<double>(a.windows.size());
    }
  }
  return out;
}

Predictor RecordedPredictions::predictor() const {
  return [lookup = lookup_](const Frames& observed, Index n_future) {
    return lookup->predict(observed, n_future);
  };
}

}  // namespace erd::eval
