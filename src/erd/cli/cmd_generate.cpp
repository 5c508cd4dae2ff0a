#include "erd/cli/cmd_generate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>

#include "erd/cli/cmd_predict.h"
#include "erd/cli/data_flags.h"
#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/core/progress.h"
#include "erd/data/expmap_writer.h"
#include "erd/data/training_set.h"
#include "erd/eval/motion_stats.h"
#include "erd/eval/synthesis.h"
#include "erd/io/atomic_file.h"
#include "erd/io/table.h"
#include "erd/train/checkpoint.h"
#include "erd/zoo/predictors.h"

namespace erd::cli {
namespace {

// The prefixes and the reference of one action: subject 5's test windows against the
// training subjects' motion, or a held-out training subject's files against the others'.
struct ActionCase {
  bool testable = true;  // false: subject 5 lacks a file of the action (nothing to judge)
  std::vector<eval::SynthesisPrefix> prefixes;
  eval::ActionReference reference;
  std::vector<Frames> real;  // the real motion judged beside the models
};

ActionCase action_case(const data::H36mDataset& dataset, const std::string& action,
                       const GenerateFlags& f, ProgressSink& progress) {
  data::TrainingSetSpec spec;
  spec.actions = {action};
  ActionCase c;
  if (f.prefixes == "test") {
    const data::TrainingSet train = data::build_training_set(dataset, spec, progress);
    const eval::TestSet test = eval::load_test_set(dataset, {action}, progress);
    const eval::TestAction& a = test.actions.at(0);
    if (!a.testable()) {
      c.testable = false;
      return c;
    }
    c.prefixes = eval::test_window_prefixes(a);
    c.real = {a.sequences[0], a.sequences[1]};
    c.reference = eval::make_action_reference(action, train.streams, c.real);
    return c;
  }
  const auto colon = f.prefixes.find(':');
  ERD_CHECK(f.prefixes.starts_with("subject:") && colon + 1 < f.prefixes.size(),
            ErrorKind::kInvalidArgument, "--prefixes ", f.prefixes,
            ": expected test or subject:S (a training subject, e.g. subject:9)");
  spec.holdout_subject = std::stoi(f.prefixes.substr(colon + 1));
  const data::TrainingSet train = data::build_training_set(dataset, spec, progress);
  std::vector<std::string> names;
  for (const data::HeldOut& h : train.holdout) {
    if (!h.name.ends_with("(even)")) continue;  // the odd phase is nearly the same motion
    c.real.push_back(h.frames);
    names.push_back(h.name);
  }
  ERD_CHECK(!c.real.empty(), ErrorKind::kNotFound, "--prefixes ", f.prefixes, ": subject ",
            spec.holdout_subject, " has no ", action, " files");
  std::vector<Index> starts;
  for (const std::string& s : split_commas(f.starts)) starts.push_back(std::stol(s));
  c.prefixes = eval::stream_prefixes(action, c.real, names, starts, data::kObservedFrames);
  c.reference = eval::make_action_reference(action, train.streams, c.real);
  return c;
}

std::string untestable_note(const std::map<std::string, ActionCase>& cases) {
  std::vector<std::string> names;
  for (const auto& [action, c] : cases) {
    if (!c.testable) names.push_back(action);
  }
  if (names.empty()) return "";
  return "\nNot judged, subject 5's files of them being missing from the data set: " +
         join_commas(names) + ".\n";
}

int run_synthesis_report(const GenerateFlags& f, bool quiet) {
  StderrProgress progress(quiet);
  const std::string data_dir = data::resolve_data_dir(f.prefix.data.data);
  const data::H36mDataset dataset(data_dir);
  const Index frames = std::lround(f.seconds * 25.0);
  const std::vector<std::string> models = zoo::parse_models(f.model);
  const std::vector<std::string> actions = data::parse_actions(f.actions);
  std::map<std::string, ActionCase> cases;
  std::vector<std::pair<std::string, eval::SynthesisSummary>> summaries;
  std::vector<std::pair<std::string, std::vector<eval::SynthesisJudgement>>> judged;
  const std::string real_label =
      f.prefixes == "test" ? "real motion (subject 5)" : "real motion (" + f.prefixes + ")";
  for (const std::string& name : models) {
    zoo::PredictorOptions options;
    options.seed = f.seed;
    options.feedback_noise = f.feedback_noise;
    if (f.sample) {
      options.gmm_temperature = f.temperature;
      options.gmm_variance_temperature = f.variance_temperature;
    }
    zoo::MadePredictor made = zoo::make_predictor(name, &dataset, options, progress);
    std::vector<eval::SynthesisJudgement> model_judged;
    for (const std::string& action : actions) {
      if (!made.trained_on.empty() && std::find(made.trained_on.begin(), made.trained_on.end(),
                                                action) == made.trained_on.end()) {
        continue;  // an action the model never saw says nothing about its synthesis
      }
      if (!cases.contains(action)) cases.emplace(action, action_case(dataset, action, f, progress));
      const ActionCase& c = cases.at(action);
      if (!c.testable) continue;
      std::vector<Frames> observed;
      for (const auto& p : c.prefixes) observed.push_back(p.observed);
      const auto n = static_cast<Index>(observed.size());
      progress.begin("generate " + made.label + " " + action, n);
      std::vector<Frames> generated;
      if (made.predict_batch) {
        generated = made.predict_batch(observed, frames);
        progress.advance(n);
      } else {
        for (const Frames& o : observed) {
          generated.push_back(made.predict(o, frames));
          progress.advance(static_cast<Index>(generated.size()));
        }
      }
      progress.end();
      for (Frames& g : generated) g = zoo::as_expmap(g);  // a position model's, as angles
      progress.begin("judge " + made.label + " " + action, n);
      std::vector<eval::SynthesisJudgement> js;
      for (std::size_t i = 0; i < generated.size(); ++i) {
        js.push_back(eval::judge_synthesis(c.prefixes[i], generated[i], c.reference));
        progress.advance(static_cast<Index>(i + 1));
      }
      progress.end();
      summaries.emplace_back(made.label, eval::summarize_synthesis(js, generated, c.reference));
      model_judged.insert(model_judged.end(), js.begin(), js.end());
    }
    judged.emplace_back(made.label, std::move(model_judged));
  }
  // The real motion under the same checks: how often the bounds flag the data itself.
  std::vector<eval::SynthesisJudgement> real_judged;
  for (const auto& [action, c] : cases) {
    if (!c.testable) continue;
    const auto js = eval::judge_real_motion(c.real, frames, c.reference);
    std::vector<Frames> pieces;
    for (const Frames& s : c.real) {
      const Index n = std::max<Index>(1, s.rows() / frames);
      for (Index p = 0; p < n; ++p) {
        pieces.push_back(n == 1 ? s : s.slice_rows(p * frames, frames));
      }
    }
    summaries.emplace_back(real_label, eval::summarize_synthesis(js, pieces, c.reference));
    real_judged.insert(real_judged.end(), js.begin(), js.end());
  }
  judged.emplace_back(real_label, std::move(real_judged));

  std::string header;
  for (const std::string& line : provenance(data_dir)) header += "<!-- " + line + " -->\n";
  std::string csv_header;
  for (const std::string& line : provenance(data_dir)) csv_header += "# " + line + "\n";
  const std::string where = f.prefixes == "test"
                                ? "subject 5's 8 test windows of each action (srnn8)"
                                : "the even-phase files of held-out " + f.prefixes +
                                      ", prefixes ending before frames " + f.starts;
  const std::string md =
      header + "\n" + "Long synthesis: " + io::format_fixed(f.seconds, 0) + " s after " + where +
      " (50 observed frames, 25 fps). A continuation is alive when every 2 s window (every "
      "0.2 s) has mean joint speed within 0.5-1.5x, acceleration at most 2x and nearest-"
      "training-pose distance at most 1.5x the real motion's of the action; the columns "
      "frozen, too fast, jitter and drift count the continuations with such a segment. Ratios "
      "are to the real motion's values; NPSS is over the first 4 s against what followed the "
      "prefix; PSKL compares 10 s clips of the synthesis with the real motion's. The real-motion "
      "rows judge the data itself, cut to the same length.\n\n" +
      io::to_markdown(eval::summary_table(summaries)) + untestable_note(cases);
  const std::filesystem::path dir(f.results);
  std::filesystem::create_directories(dir);
  io::write_file_atomic(dir / (f.report + ".md"), md);
  io::write_file_atomic(dir / (f.report + ".csv"),
                        csv_header + io::to_csv(eval::continuation_table(judged)));
  io::write_file_atomic(dir / (f.report + ".speed.csv"),
                        csv_header + io::to_csv(eval::speed_curve_table(summaries)));
  if (!quiet) std::cerr << "generate: wrote " << (dir / (f.report + ".md")).string() << "\n";
  std::cout << io::to_markdown(eval::summary_table(summaries));
  return 0;
}

}  // namespace

CLI::App* add_generate(CLI::App& app, GenerateFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "generate", "Synthesise long motion from a prefix; report freezing and drift");
  add_model_flags(*cmd, f.model, f.sample, f.seed, f.temperature, f.variance_temperature,
                  f.feedback_noise);
  add_prefix_flags(*cmd, f.prefix);
  cmd->add_option("--seconds", f.seconds, "Length of the synthesis")
      ->check(CLI::Range(0.08, 600.0))
      ->capture_default_str();
  cmd->add_option("--out", f.out, "Output file, or - for stdout")->capture_default_str();
  cmd->add_option("--report", f.report,
                  "Write the long-synthesis report NAME.{md,csv,speed.csv} to --results instead: "
                  "every --model (comma-separated) continues every prefix for --seconds");
  cmd->add_option("--results", f.results, "Directory of --report")->capture_default_str();
  cmd->add_option("--actions", f.actions,
                  "--report: the actions (each model gets those it "
                  "was trained on)")
      ->capture_default_str();
  cmd->add_option("--prefixes", f.prefixes,
                  "--report: test (subject 5's 8 test windows per action) or subject:S (the "
                  "even-phase files of training subject S, held out of the reference data, "
                  "prefixes ending before --starts)")
      ->capture_default_str();
  cmd->add_option("--starts", f.starts,
                  "--prefixes subject:S: 25 fps frames the prefixes end "
                  "before")
      ->capture_default_str();
  return cmd;
}

int run_generate(const GenerateFlags& f, bool quiet) {
  if (!f.report.empty()) return run_synthesis_report(f, quiet);
  const double fps = model_fps(f.model);
  const Index frames = std::lround(f.seconds * fps);
  const Prefix prefix = load_prefix(f.prefix, frames, fps);
  const Frames motion =
      continue_and_write(f.model, prefix, frames, f.sample, f.seed, f.out, f.prefix.data,
                         gmm_temperature(f.temperature, f.variance_temperature), f.feedback_noise);
  if (quiet) return 0;
  if (prefix.skeleton) {
    // The freeze and drift checks below compare with Human3.6M poses.
    std::fprintf(stderr, "generate: %lld frames (%.1f s at %g fps) after %s\n",
                 static_cast<long long>(frames), f.seconds, fps, prefix.description.c_str());
    return 0;
  }
  // The checks compare with real motion of the same kind: a test window's own action in the
  // training subjects (smoking moves far less than walking, so one mean for all would call a
  // good smoking synthesis frozen), and the paper's three actions for a prefix from a file.
  const data::H36mDataset dataset(data::resolve_data_dir(f.prefix.data.data));
  NullProgress silent;
  data::TrainingSetSpec spec;
  if (!f.prefix.input) spec.actions = {f.prefix.action};
  std::string reference;
  for (const auto& a : spec.actions) reference += (reference.empty() ? "" : ", ") + a;
  const data::TrainingSet train_set = data::build_training_set(dataset, spec, silent);
  const Index tail = std::min<Index>(50, frames);
  const Frames last = motion.slice_rows(frames - tail, tail);
  double data_speed = 0.0, data_accel = 0.0;
  for (const auto& s : train_set.streams) {
    data_speed += eval::mean_joint_speed(s, 25.0);
    data_accel += eval::mean_joint_acceleration(s, 25.0);
  }
  data_speed /= static_cast<double>(train_set.streams.size());
  data_accel /= static_cast<double>(train_set.streams.size());
  const double speed = tail >= 2 ? eval::mean_joint_speed(last, 25.0) : 0.0;
  const double accel = tail >= 3 ? eval::mean_joint_acceleration(last, 25.0) : 0.0;
  const double distance = eval::nearest_pose_distance(last, train_set.streams, 5);
  std::fprintf(
      stderr,
      "generate: %lld frames (%.1f s) after %s\n"
      "  mean joint speed over the last %.1f s: %.1f mm/s (training data of %s: %.1f mm/s)\n"
      "  mean joint acceleration over the last %.1f s: %.0f mm/s^2 (training data: %.0f mm/s^2)\n"
      "  distance to the nearest training pose over the last %.1f s: %.1f mm (mean per-joint)\n",
      static_cast<long long>(frames), f.seconds, prefix.description.c_str(), tail / 25.0, speed,
      reference.c_str(), data_speed, tail / 25.0, accel, data_accel, tail / 25.0, distance);
  return 0;
}

}  // namespace erd::cli
