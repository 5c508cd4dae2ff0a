// File: python/module.cpp
//
// The extension erd._erd (docs/python.md): the data set, the test windows of every protocol,
// the metrics, scoring (erd eval's and erd score's code paths) and the model files, as the
// library has them; motion.cpp adds kinematics, BVH, images and rendering. Nothing here
// computes what the library computes: each binding converts arrays, releases the GIL around
// the library call, and converts back. erd::Error becomes erd.Error, carrying the message the
// CLI would print and the error's kind.
#include <algorithm>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "erd/core/comma_list.h"
#include "erd/core/parallel.h"
#include "erd/data/h36m.h"
#include "erd/data/motion.h"
#include "erd/eval/euler_error.h"
#include "erd/eval/mpjpe.h"
#include "erd/eval/protocol.h"
#include "erd/eval/recorded_predictions.h"
#include "erd/eval/report_format.h"
#include "erd/nn/conv.h"
#include "erd/nn/gemm.h"
#include "erd/zoo/predictors.h"

#include "python/arrays.h"

namespace erd::python {
namespace {

using namespace pybind11::literals;

// "euler", "euler,mpjpe" or a sequence of names.
std::vector<eval::Metric> parse_metrics(const py::object& metrics) {
  std::vector<std::string> names;
  if (py::isinstance<py::str>(metrics)) {
    names = split_commas(metrics.cast<std::string>());
  } else {
    names = metrics.cast<std::vector<std::string>>();
  }
  std::vector<eval::Metric> out;
  for (const auto& n : names) out.push_back(eval::parse_metric(n));
  ERD_CHECK(!out.empty(), ErrorKind::kInvalidArgument,
            "metrics: expected euler, mpjpe or euler,mpjpe");
  return out;
}

std::string join_horizons(std::span<const int> ms) {
  std::string out;
  for (int h : ms) out += (out.empty() ? "" : ",") + std::to_string(h);
  return out;
}
const std::string kStandardHorizons = join_horizons(eval::kStandardHorizonsMs);

std::filesystem::path resolve(const std::optional<std::filesystem::path>& path) {
  return data::resolve_data_dir(path ? std::optional<std::string>(path->string()) : std::nullopt);
}

// A data set argument: a Dataset, or None for the one resolve_data_dir finds ($ERD_DATA, else
// ../shared/data/h3.6m/dataset).
const data::H36mDataset& dataset_or_default(const data::H36mDataset* given,
                                            std::optional<data::H36mDataset>& found) {
  if (given) return *given;
  found.emplace(resolve(std::nullopt));
  return *found;
}

// A model file or baseline name, read as erd eval reads it (zoo/predictors.h).
struct Model {
  std::string name;
  std::optional<data::H36mDataset> dataset;  // the 6-gram's database
  zoo::PredictorOptions options;
  zoo::MadePredictor made;
  // The predictor for a temperature, seed or feedback noise other than `options`' (made again
  // when they change: MadePredictor keeps the model it reads out of reach).
  std::optional<zoo::MadePredictor> sampler;
  double sampler_temperature = 0.0;
  std::uint64_t sampler_seed = 0;
  double sampler_feedback_noise = 0.0;
  // A network's predictor runs in the model's own activation buffers: with the GIL released,
  // two Python threads could otherwise call into one model at once.
  std::mutex mutex;

  const data::H36mDataset* database() const { return dataset ? &*dataset : nullptr; }
};

// The caller holds model.mutex.
std::vector<Frames> predict_all(const zoo::MadePredictor& p, const std::vector<Frames>& observed,
                                Index n_future) {
  if (p.predict_batch) return p.predict_batch(observed, n_future);
  std::vector<Frames> out;
  for (const Frames& o : observed) out.push_back(p.predict(o, n_future));
  return out;
}

// `x`'s predictor for these options: its own where they are the model's, else the sampler,
// made again where they are not the last ones. The caller holds x.mutex.
const zoo::MadePredictor& predictor_for(Model& x, double temperature, std::uint64_t seed,
                                        double feedback_noise) {
  if (temperature == x.options.gmm_temperature && seed == x.options.seed &&
      feedback_noise == x.options.feedback_noise)
    return x.made;
  if (!x.sampler || x.sampler_temperature != temperature || x.sampler_seed != seed ||
      x.sampler_feedback_noise != feedback_noise) {
    zoo::PredictorOptions options = x.options;
    options.seed = seed;
    options.gmm_temperature = temperature;
    options.feedback_noise = feedback_noise;
    NullProgress quiet;
    x.sampler = zoo::make_predictor(x.name, x.database(), options, quiet);
    x.sampler_temperature = temperature;
    x.sampler_seed = seed;
    x.sampler_feedback_noise = feedback_noise;
  }
  return *x.sampler;
}

// feedback_noise as erd predict and generate take --feedback-noise: a std in [0, 10], and
// only for a network that feeds its own frames back (docs/spec/long_synthesis.md 5).
void check_feedback_noise(const Model& x, double feedback_noise) {
  ERD_CHECK(feedback_noise >= 0.0 && feedback_noise <= 10.0, ErrorKind::kInvalidArgument,
            "feedback_noise ", feedback_noise, ": expected a std in [0, 10]");
  ERD_CHECK(feedback_noise == 0.0 || x.made.feeds_back, ErrorKind::kInvalidArgument,
            "feedback_noise: only the ERD family feeds its own frames back, not ", x.name);
}

std::unique_ptr<Model> load_model(const std::string& name, const data::H36mDataset* dataset,
                                  std::uint64_t seed) {
  auto model = std::make_unique<Model>();
  model->name = name;
  model->options.seed = seed;
  py::gil_scoped_release release;
  // As erd predict does: only the 6-gram searches the Human3.6M files.
  if (dataset) {
    model->dataset = *dataset;
  } else if (name == "6-gram") {
    model->dataset.emplace(resolve(std::nullopt));
  }
  NullProgress quiet;
  model->made = zoo::make_predictor(name, model->database(), model->options, quiet);
  return model;
}

// A Python callable as a predictor. The callable is released under the GIL whichever thread
// drops the last copy of the std::function.
std::shared_ptr<py::function> hold(py::function f) {
  return {new py::function(std::move(f)), [](py::function* p) {
            py::gil_scoped_acquire gil;
            delete p;
          }};
}

Frames call_predictor(const py::function& f, const Frames& observed, Index n_future) {
  py::gil_scoped_acquire gil;
  return to_frames(f(from_frames(observed), n_future).cast<FloatArray>(), "predictor",
                   "the returned array");
}

std::vector<Frames> call_batch_predictor(const py::function& f, std::span<const Frames> observed,
                                         Index n_future) {
  py::gil_scoped_acquire gil;
  return to_frames_batch(f(from_frames_batch(observed), n_future).cast<FloatArray>(), "predictor",
                         "the returned array");
}

// One model's (or one set of predictions') results: an Evaluation per metric, as erd eval and
// erd score hand them to the report.
struct Scores {
  std::vector<eval::Evaluation> evaluations;
  std::vector<std::string> notes;
  Index frames = data::kFutureFrames;  // predicted frames behind the errors (erd score: F)

  const eval::ModelResults& of(const std::string& metric) const {
    const eval::Metric m = eval::parse_metric(metric);
    for (const auto& e : evaluations) {
      if (e.protocol.metric == m) return e.results.front();
    }
    throw Error(ErrorKind::kNotFound,
                "scores: no " + metric + " results (scored: " + join_commas(metric_names()) + ")");
  }
  std::vector<std::string> metric_names() const {
    std::vector<std::string> out;
    for (const auto& e : evaluations) out.push_back(eval::metric_name(e.protocol.metric));
    return out;
  }
};

Scores make_scores(const eval::TestSet& test, std::span<const eval::Metric> metrics,
                   std::vector<std::vector<eval::ActionResult>> per_metric,
                   const std::string& label, const std::string& published_as) {
  Scores s;
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    eval::TestProtocol p = test.protocol;
    p.metric = metrics[m];
    s.evaluations.push_back({p, {{label, published_as, std::move(per_metric[m])}}});
  }
  return s;
}

// The report of several Scores: those of one protocol and metric go into one table.
std::string report(const std::vector<const Scores*>& scores, const std::string& format,
                   const std::string& horizons, const std::string& compare, int decimals,
                   const std::vector<std::string>& notes) {
  eval::ReportOptions options;
  options.horizons_ms = eval::parse_horizons(horizons);
  options.compare = eval::parse_compare(compare);
  options.decimals = decimals;
  std::vector<eval::Evaluation> merged;
  for (const Scores* s : scores) {
    for (int ms : options.horizons_ms) {
      ERD_CHECK(eval::horizon_frame(ms) < s->frames, ErrorKind::kInvalidArgument,
                "report: ", s->evaluations.front().results.front().model, " holds ", s->frames,
                " predicted frames, too few for the horizon of ", ms, " ms");
    }
    for (const eval::Evaluation& e : s->evaluations) {
      auto same = std::find_if(merged.begin(), merged.end(), [&](const eval::Evaluation& x) {
        return x.protocol.windows == e.protocol.windows && x.protocol.stride == e.protocol.stride &&
               x.protocol.metric == e.protocol.metric;
      });
      if (same == merged.end()) {
        merged.push_back(e);
      } else {
        same->results.insert(same->results.end(), e.results.begin(), e.results.end());
      }
    }
    options.notes.insert(options.notes.end(), s->notes.begin(), s->notes.end());
  }
  ERD_CHECK(!merged.empty(), ErrorKind::kInvalidArgument, "report: no scores given");
  options.notes.insert(options.notes.end(), notes.begin(), notes.end());
  return eval::report_in_format(format, merged, options);
}

// {action: [windows, ...]} of the testable actions, from the ActionResults of one metric.
py::dict errors_dict(const eval::ModelResults& r, Index frames, bool per_window) {
  py::dict out;
  for (const eval::ActionResult& a : r.actions) {
    if (!a.testable()) continue;
    const auto n = static_cast<std::size_t>(frames);
    if (!per_window) {
      out[py::str(a.action)] =
          from_vector(std::vector<double>(a.mean_errors.begin(), a.mean_errors.begin() + frames),
                      {static_cast<py::ssize_t>(n)});
      continue;
    }
    std::vector<double> flat;
    for (const auto& w : a.window_errors) flat.insert(flat.end(), w.begin(), w.begin() + frames);
    out[py::str(a.action)] = from_vector(
        std::move(flat),
        {static_cast<py::ssize_t>(a.window_errors.size()), static_cast<py::ssize_t>(n)});
  }
  return out;
}

void bind_errors(py::module_& m) {
  static PyObject* error_type = PyErr_NewExceptionWithDoc(
      "erd.Error",
      "An error of the erd library: str(e) is the message the CLI prints after `erd: error:`, "
      "e.kind one of 'invalid argument', 'not found', 'parse error', 'shape error', "
      "'i/o error', 'numeric error', 'internal error', e.where the source line that raised it.",
      PyExc_RuntimeError, nullptr);
  m.attr("Error") = py::handle(error_type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Error& e) {
      py::object exc = py::reinterpret_borrow<py::object>(error_type)(e.what());
      exc.attr("kind") = std::string(error_kind_name(e.kind()));
      exc.attr("where") =
          std::string(e.where().file_name()) + ":" + std::to_string(e.where().line());
      PyErr_SetObject(error_type, exc.ptr());
    }
  });
}

void bind_data(py::module_& m) {
  m.attr("ACTIONS") = py::tuple(
      py::cast(std::vector<std::string>(data::kH36mActions.begin(), data::kH36mActions.end())));
  m.attr("PAPER_ACTIONS") = py::tuple(py::cast(
      std::vector<std::string>(data::kErdPaperActions.begin(), data::kErdPaperActions.end())));
  m.attr("SUBJECTS") =
      py::tuple(py::cast(std::vector<int>(data::kH36mSubjects.begin(), data::kH36mSubjects.end())));
  m.attr("RAW_FPS") = data::kH36mFps;
  m.attr("FPS") = 1000.0 / eval::kFrameMs;
  m.attr("OBSERVED_FRAMES") = data::kObservedFrames;
  m.attr("FUTURE_FRAMES") = data::kFutureFrames;

  m.def("parse_actions", &data::parse_actions, "list"_a = "all",
        "'all' -> the 15 actions; else a comma-separated list, each name checked.");
  m.def(
      "data_dir",
      [](const std::optional<std::filesystem::path>& path) { return resolve(path).string(); },
      "path"_a = py::none(),
      "The Human3.6M exp-map folder: path, else $ERD_DATA, else ../shared/data/h3.6m/dataset "
      "(relative to the working directory); erd.Error (not found) naming every place looked.");
  const auto split = [](const data::SubjectSplit& s) {
    return py::dict("name"_a = s.name, "train"_a = s.train, "validation"_a = s.validation,
                    "test"_a = s.test);
  };
  m.def(
      "standard_split", [split] { return split(data::standard_split()); },
      "Train 1, 6, 7, 8, 9, 11 / test 5 (Martinez; SRNN 'final').");
  m.def(
      "validation_split", [split] { return split(data::validation_split()); },
      "Train 1, 6, 7, 8, 9 / validation 11 / test 5.");
  m.def(
      "subsample",
      [](const FloatArray& frames, Index step, Index phase) {
        Frames in = to_frames(frames, "subsample", "frames");
        return from_frames(
            data::subsample({std::move(in), data::kH36mFps, nullptr, "frames"}, step, phase)
                .frames);
      },
      "frames"_a, "step"_a = 2, "phase"_a = 0,
      "Frames phase, phase + step, ...: 50 -> 25 fps is step 2, phase 0 (the test's 'even' "
      "stream).");

  py::class_<data::H36mDataset>(m, "Dataset",
                                "The Human3.6M exp-map files: S{subject}/{action}_{subaction}.txt "
                                "(or .txt.zst), 99 dims at 50 fps.")
      .def(py::init([](const std::optional<std::filesystem::path>& path) {
             return data::H36mDataset(resolve(path));
           }),
           "path"_a = py::none())
      .def_property_readonly("root", [](const data::H36mDataset& d) { return d.root().string(); })
      .def(
          "file",
          [](const data::H36mDataset& d, int subject, const std::string& action, int sub) {
            const auto f = d.file({subject, action, sub});
            return f ? std::optional<std::string>(f->string()) : std::nullopt;
          },
          "subject"_a, "action"_a, "subaction"_a)
      .def(
          "has",
          [](const data::H36mDataset& d, int subject, const std::string& action, int sub) {
            return d.has({subject, action, sub});
          },
          "subject"_a, "action"_a, "subaction"_a)
      .def(
          "load",
          [](const data::H36mDataset& d, int subject, const std::string& action, int sub) {
            data::Motion motion;
            {
              py::gil_scoped_release release;
              motion = d.load({subject, action, sub});
            }
            return from_frames(std::move(motion.frames));
          },
          "subject"_a, "action"_a, "subaction"_a,
          "The raw 50 fps frames, float32 [frames, 99] (erd.subsample for 25 fps).")
      .def(
          "missing",
          [](const data::H36mDataset& d, const std::vector<int>& subjects,
             const std::vector<std::string>& actions) {
            std::vector<std::string> out;
            for (const auto& id : d.missing(data::H36mDataset::sequences(subjects, actions)))
              out.push_back(data::sequence_name(id));
            return out;
          },
          "subjects"_a, "actions"_a,
          "The sequences of these subjects and actions that have no file.");
}

void bind_windows(py::module_& m) {
  m.def("horizon_frame", &eval::horizon_frame, "ms"_a,
        "The 0-based future frame of a horizon (80 ms -> 1).");
  m.attr("HORIZONS_MS") = py::tuple(py::cast(
      std::vector<int>(eval::kStandardHorizonsMs.begin(), eval::kStandardHorizonsMs.end())));

  py::class_<eval::TestSet>(
      m, "TestSet",
      "The test windows of a protocol on subject 5 at 25 fps: srnn8 (the standard 8 per "
      "action), w256 (256, HisRepItself) or all (every start, stride frames apart). A window "
      "observes 50 frames and scores the next 100; an action whose files are missing is kept "
      "as a named gap.")
      .def(py::init([](const data::H36mDataset* dataset, const std::string& protocol,
                       const std::string& actions, Index stride) {
             eval::TestProtocol p;
             p.windows = eval::parse_window_protocol(protocol);
             p.stride = stride;
             const std::vector<std::string> names = data::parse_actions(actions);
             py::gil_scoped_release release;
             std::optional<data::H36mDataset> found;
             NullProgress quiet;
             return eval::load_test_set(dataset_or_default(dataset, found), names, quiet, p);
           }),
           "dataset"_a = py::none(), "protocol"_a = "srnn8", "actions"_a = "all", "stride"_a = 10)
      .def_property_readonly(
          "protocol",
          [](const eval::TestSet& t) { return eval::window_protocol_name(t.protocol.windows); })
      .def_property_readonly("stride", [](const eval::TestSet& t) { return t.protocol.stride; })
      .def_property_readonly("actions",
                             [](const eval::TestSet& t) {
                               std::vector<std::string> out;
                               for (const auto& a : t.actions) out.push_back(a.action);
                               return out;
                             })
      .def_property_readonly("testable",
                             [](const eval::TestSet& t) {
                               std::vector<std::string> out;
                               for (const auto& a : t.actions)
                                 if (a.testable()) out.push_back(a.action);
                               return out;
                             })
      .def_property_readonly(
          "missing",
          [](const eval::TestSet& t) {
            py::dict out;
            for (const auto& a : t.actions)
              if (!a.testable()) out[py::str(a.action)] = a.missing;
            return out;
          },
          "{action: the files whose absence makes it untestable}")
      .def(
          "describe",
          [](const eval::TestSet& t, const std::string& metric) {
            eval::TestProtocol p = t.protocol;
            p.metric = eval::parse_metric(metric);
            return eval::describe(p);
          },
          "metric"_a = "euler")
      .def(
          "windows",
          [](const eval::TestSet& t, Index observe) {
            py::list out;
            for (const auto& w : eval::list_windows(t, observe)) {
              out.append(py::dict(
                  "action"_a = w.action, "window"_a = w.window, "subaction"_a = w.subaction,
                  "first_observed"_a = w.first_observed, "first_predicted"_a = w.first_predicted));
            }
            return out;
          },
          "observe"_a = data::kObservedFrames,
          "Every window, as erd windows lists them: action, window, subaction, first_observed, "
          "first_predicted (25 fps frames of the sub-action).")
      .def(
          "prefixes",
          [](const eval::TestSet& t, Index observe) {
            std::vector<io::NpzMember> arrays = eval::prefix_arrays(t, observe);
            py::dict out;
            for (io::NpzMember& a : arrays) {
              std::vector<py::ssize_t> shape(a.array.shape.begin(), a.array.shape.end());
              out[py::str(a.name)] = from_vector(std::move(a.array.f32), shape);
            }
            return out;
          },
          "observe"_a = data::kObservedFrames,
          "{action: float32 [windows, observe, 99]}: the observed frames of every window, as erd "
          "windows --prefixes writes them.")
      .def(
          "futures",
          [](const eval::TestSet& t, Index frames) {
            ERD_CHECK(frames >= 1 && frames <= data::kFutureFrames, ErrorKind::kInvalidArgument,
                      "futures: ", frames, " frames; expected 1 to ", data::kFutureFrames);
            py::dict out;
            for (const auto& a : t.actions) {
              if (!a.testable()) continue;
              std::vector<Frames> truth;
              for (const data::TestWindow& w : a.windows)
                truth.push_back(a.sequences[w.subaction - 1].slice_rows(
                    w.start + data::kObservedFrames, frames));
              out[py::str(a.action)] = from_frames_batch(truth);
            }
            return out;
          },
          "frames"_a = data::kFutureFrames,
          "{action: float32 [windows, frames, 99]}: what followed each window's observed frames, "
          "the ground truth the metrics compare with.")
      .def(
          "sequence",
          [](const eval::TestSet& t, const std::string& action, int subaction) {
            for (const auto& a : t.actions) {
              if (a.action != action) continue;
              ERD_CHECK(a.testable(), ErrorKind::kNotFound, action, " is not testable (missing ",
                        join_commas(a.missing), ")");
              ERD_CHECK(subaction == 1 || subaction == 2, ErrorKind::kInvalidArgument,
                        "sequence: sub-action ", subaction, "; expected 1 or 2");
              return from_frames(a.sequences[subaction - 1]);
            }
            throw Error(ErrorKind::kNotFound, "sequence: " + action + " is not in this test set");
          },
          "action"_a, "subaction"_a,
          "Subject 5's sub-action at 25 fps (even frames), float32 [frames, 99].");
}

// A metric of one window as a binding: gt and pred [T, D] -> float64 e(t), [T].
template <typename Fn>
auto window_metric(const char* name, Fn metric) {
  return [name, metric](const FloatArray& gt, const FloatArray& pred) {
    const Frames g = to_frames(gt, name, "gt"), p = to_frames(pred, name, "pred");
    std::vector<double> e;
    {
      py::gil_scoped_release release;
      e = metric(g, p);
    }
    const auto n = static_cast<py::ssize_t>(e.size());
    return from_vector(std::move(e), {n});
  };
}

void bind_metrics(py::module_& m) {
  m.def(
      "euler_error", window_metric("euler_error", eval::euler_frame_errors), "gt"_a, "pred"_a,
      "The protocol's Euler-angle error e(t) (radians) of one window: gt, pred [T, 99] exp maps.");
  m.def("mpjpe", window_metric("mpjpe", eval::mpjpe_frame_errors), "gt"_a, "pred"_a,
        "Mean per-joint position error e(t) (mm) over the 22 joints the literature predicts.");
  m.def(
      "to_protocol_euler",
      [](const FloatArray& expmap) {
        const Frames f = to_frames(expmap, "to_protocol_euler", "expmap");
        return from_vector(eval::to_protocol_euler(f), {static_cast<py::ssize_t>(f.rows()),
                                                        static_cast<py::ssize_t>(f.cols())});
      },
      "expmap"_a, "[T, 99] exp maps -> [T, 99] the metric's Euler angles, dims 0-5 zeroed.");
  m.def(
      "cumulative_error",
      [](const std::vector<double>& frame_errors, Index frames) {
        return eval::cumulative_error(frame_errors, frames);
      },
      "frame_errors"_a, "frames"_a,
      "sqrt(sum of e(t)^2 for t < frames): the ERD paper's Table 1 reading.");

  py::class_<Scores>(m, "Scores",
                     "The errors of one model (or one set of predictions) on a test set, per "
                     "metric; report() prints them as erd eval does.")
      .def_property_readonly(
          "label", [](const Scores& s) { return s.evaluations.front().results.front().model; })
      .def_property_readonly("metrics", &Scores::metric_names)
      .def_readonly("notes", &Scores::notes)
      .def_readonly("frames", &Scores::frames)
      .def(
          "errors",
          [](const Scores& s, const std::string& metric) {
            return errors_dict(s.of(metric), s.frames, false);
          },
          "metric"_a = "euler", "{action: float64 [frames]}: the mean over windows at each frame.")
      .def(
          "window_errors",
          [](const Scores& s, const std::string& metric) {
            return errors_dict(s.of(metric), s.frames, true);
          },
          "metric"_a = "euler", "{action: float64 [windows, frames]}")
      .def(
          "report",
          [](const Scores& s, const std::string& format, const std::string& horizons,
             const std::string& compare, int decimals, const std::vector<std::string>& notes) {
            return report({&s}, format, horizons, compare, decimals, notes);
          },
          "format"_a = "md", "horizons"_a = kStandardHorizons, "compare"_a = "", "decimals"_a = 2,
          "notes"_a = std::vector<std::string>{},
          "The report of erd eval / erd score: md, csv or json; horizons in ms ('all' for every "
          "frame); compare: published models printed beside, e.g. 'zero-velocity,hisrepitself'.");
  m.def(
      "report",
      [](const std::vector<const Scores*>& scores, const std::string& format,
         const std::string& horizons, const std::string& compare, int decimals,
         const std::vector<std::string>& notes) {
        return report(scores, format, horizons, compare, decimals, notes);
      },
      "scores"_a, "format"_a = "md", "horizons"_a = kStandardHorizons, "compare"_a = "",
      "decimals"_a = 2, "notes"_a = std::vector<std::string>{},
      "One report of several Scores, those of the same protocol and metric in one table.");
}

void bind_scoring(py::module_& m) {
  m.def(
      "evaluate",
      [](const eval::TestSet& test, const py::object& predictor, const py::object& metrics,
         bool batch, std::optional<std::string> label) {
        const std::vector<eval::Metric> ms = parse_metrics(metrics);
        NullProgress quiet;
        if (py::isinstance<Model>(predictor)) {
          Model& model = predictor.cast<Model&>();
          const zoo::MadePredictor& made = model.made;
          std::vector<std::vector<eval::ActionResult>> per_metric;
          {
            py::gil_scoped_release release;
            const std::lock_guard<std::mutex> lock(model.mutex);
            per_metric = eval::evaluate_metrics(made.predict, test, ms, quiet, made.predict_batch);
          }
          Scores s = make_scores(test, ms, std::move(per_metric), label.value_or(made.label),
                                 made.published_as);
          s.notes = made.notes;
          return s;
        }
        ERD_CHECK(PyCallable_Check(predictor.ptr()), ErrorKind::kInvalidArgument,
                  "evaluate: predictor is a ",
                  std::string(py::str(predictor.get_type().attr("__name__"))),
                  "; expected an erd.Model or a callable (observed, n_future) -> frames");
        const auto f = hold(predictor.cast<py::function>());
        eval::Predictor one = [f](const Frames& o, Index n) { return call_predictor(*f, o, n); };
        eval::BatchPredictor many;
        if (batch) {
          one = [f](const Frames& o, Index n) {
            return std::move(call_batch_predictor(*f, {&o, 1}, n).front());
          };
          many = [f](std::span<const Frames> o, Index n) { return call_batch_predictor(*f, o, n); };
        }
        const std::string name = label.value_or(py::hasattr(predictor, "__name__")
                                                    ? predictor.attr("__name__").cast<std::string>()
                                                    : std::string("predictor"));
        std::vector<std::vector<eval::ActionResult>> per_metric;
        {
          py::gil_scoped_release release;
          per_metric = eval::evaluate_metrics(one, test, ms, quiet, many);
        }
        return make_scores(test, ms, std::move(per_metric), name, "");
      },
      "test"_a, "predictor"_a, "metrics"_a = "euler", "batch"_a = false, "label"_a = py::none(),
      "Scores a predictor on every window of the test set, as erd eval does. predictor: an "
      "erd.Model, or a callable observed [50, 99] float32, n_future -> [n_future, 99]; with "
      "batch=True it gets [windows, 50, 99] (up to 32 at a time) and returns [windows, "
      "n_future, 99].");
  m.def(
      "score",
      [](const eval::TestSet& test, const std::map<std::string, FloatArray>& predictions,
         const py::object& metrics, const std::string& horizons, const std::string& label) {
        const std::vector<eval::Metric> ms = parse_metrics(metrics);
        const std::vector<int> hs = eval::parse_horizons(horizons);
        std::vector<io::NpzMember> arrays;
        for (const auto& [action, a] : predictions) {
          const float* p = a.data();
          arrays.push_back(
              {action, io::NpyArray::from_f32(std::vector<Index>(a.shape(), a.shape() + a.ndim()),
                                              std::vector<float>(p, p + a.size()))});
        }
        py::gil_scoped_release release;
        const eval::RecordedPredictions recorded(test, std::move(arrays), label,
                                                 eval::frames_read(test, ms, hs));
        NullProgress quiet;
        Scores s = make_scores(
            test, ms, eval::evaluate_metrics(recorded.predictor(), test, ms, quiet), label, "");
        s.frames = recorded.frames();
        if (!recorded.ignored().empty())
          s.notes.push_back(label + " also holds " + join_commas(recorded.ignored()) +
                            ", not scored (not asked for, or not testable)");
        return s;
      },
      "test"_a, "predictions"_a, "metrics"_a = "euler", "horizons"_a = kStandardHorizons,
      "label"_a = "predictions",
      "Scores another program's predictions as erd score does: {action: [windows, F, 99]} exp "
      "maps for the windows of test.windows(), F from the frames the horizons read to 100.");
}

void bind_models(py::module_& m) {
  py::class_<Model>(m, "Model",
                    "A model file (models/*.safetensors: ERD, LSTM-3LR, their GMM forms, the "
                    "MLP and its ensembles, the CRBM, the GPDM) or a baseline (zero-velocity, "
                    "constant-velocity, 6-gram), read as erd eval reads it.")
      .def_readonly("name", &Model::name)
      .def_property_readonly("label", [](const Model& x) { return x.made.label; })
      .def_property_readonly("published_as", [](const Model& x) { return x.made.published_as; })
      .def_property_readonly("notes", [](const Model& x) { return x.made.notes; })
      .def_property_readonly("stochastic", [](const Model& x) { return x.made.stochastic; })
      .def_property_readonly("trained_on", [](const Model& x) { return x.made.trained_on; })
      .def(
          "predict",
          [](Model& x, const FloatArray& observed, Index n_future, double feedback_noise) {
            const Frames o = to_frames(observed, "predict", "observed");
            check_feedback_noise(x, feedback_noise);
            std::vector<Frames> out;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(x.mutex);
              out = predict_all(
                  predictor_for(x, x.options.gmm_temperature, x.options.seed, feedback_noise), {o},
                  n_future);
            }
            return from_frames(std::move(out.front()));
          },
          "observed"_a, "n_future"_a = data::kFutureFrames, "feedback_noise"_a = 0.0,
          "observed [n, 99] raw exp maps at 25 fps -> [n_future, 99]; a GMM network decodes its "
          "most probable component's mean. feedback_noise > 0 (the ERD family, erd predict "
          "--feedback-noise): the std of Gaussian noise, in the training's normalised units, "
          "added to each predicted frame fed back as the next input, never to the frames "
          "returned, drawn from the model's seed (load_model's).")
      .def(
          "predict_batch",
          [](Model& x, const FloatArray& observed, Index n_future, double feedback_noise) {
            const std::vector<Frames> o = to_frames_batch(observed, "predict_batch", "observed");
            check_feedback_noise(x, feedback_noise);
            std::vector<Frames> out;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(x.mutex);
              out = predict_all(
                  predictor_for(x, x.options.gmm_temperature, x.options.seed, feedback_noise), o,
                  n_future);
            }
            return from_frames_batch(out);
          },
          "observed"_a, "n_future"_a = data::kFutureFrames, "feedback_noise"_a = 0.0,
          "[windows, n, 99] -> [windows, n_future, 99] (networks predict them together); "
          "feedback_noise as predict's, one stream of the seed per window.")
      .def(
          "generate",
          [](Model& x, const FloatArray& observed, Index n_frames, double temperature,
             std::optional<std::uint64_t> seed, double feedback_noise) {
            const Frames o = to_frames(observed, "generate", "observed");
            check_feedback_noise(x, feedback_noise);
            std::vector<Frames> out;
            {
              py::gil_scoped_release release;
              const std::lock_guard<std::mutex> lock(x.mutex);
              out = predict_all(
                  predictor_for(x, temperature, seed.value_or(x.options.seed), feedback_noise), {o},
                  n_frames);
            }
            return from_frames(std::move(out.front()));
          },
          "observed"_a, "n_frames"_a, "temperature"_a = 1.0, "seed"_a = py::none(),
          "feedback_noise"_a = 0.0,
          "A long continuation, sampled where the model samples: a GMM network draws from its "
          "mixture at `temperature` (0: its most probable mean), the CRBM its hidden units, "
          "from `seed` (default: the model's); other models continue as predict does. "
          "feedback_noise > 0 (the ERD family, erd generate --feedback-noise): the std of "
          "Gaussian noise, in the training's normalised units, added to each frame fed back as "
          "the next input, never to the frames returned, drawn from `seed` too. Options other "
          "than the model's own read its file again (up to a second for the networks); the last "
          "ones are kept for the next call.");
  m.def(
      "load_model",
      [](const std::filesystem::path& name, const data::H36mDataset* dataset, std::uint64_t seed) {
        return load_model(name.string(), dataset, seed);
      },
      "name"_a, "dataset"_a = py::none(), "seed"_a = 1,
      "A model file or baseline name (zero-velocity, constant-velocity, 6-gram: the 6-gram "
      "searches the training files of `dataset`, by default the one erd.Dataset() finds).");
  m.def(
      "set_threads",
      [](int n) {
        core::set_threads(n);
        nn::set_gemm_threads(core::threads());
        nn::set_conv_threads(core::threads());
      },
      "n"_a, "Worker threads of erd, OpenBLAS and oneDNN (0: all cores), as erd --threads.");
  m.def("threads", &core::threads);
}

}  // namespace
}  // namespace erd::python

PYBIND11_MODULE(_erd, m) {
  using namespace erd::python;
  m.doc() = "erd: the Human3.6M motion-prediction toolkit from Python (docs/python.md).";
  m.attr("__version__") = ERD_VERSION;
  bind_errors(m);
  bind_data(m);
  bind_windows(m);
  bind_metrics(m);
  bind_scoring(m);
  bind_models(m);
  bind_motion(m);
}
