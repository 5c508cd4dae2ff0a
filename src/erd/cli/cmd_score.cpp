#include "erd/cli/cmd_score.h"

#include <filesystem>
#include <iostream>

#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/dist.h"
#include "erd/core/error.h"
#include "erd/eval/recorded_predictions.h"
#include "erd/eval/report_format.h"
#include "erd/io/atomic_file.h"
#include "erd/io/npy.h"

namespace erd::cli {

CLI::App* add_score(CLI::App& app, ScoreFlags& flags) {
  CLI::App* cmd = app.add_subcommand(
      "score",
      "Score another program's predictions for the test windows of erd windows (.npz) with "
      "erd eval's metrics and report");
  add_data_flags(*cmd, flags.data);
  cmd->add_option("--predictions", flags.predictions,
                  "The .npz: one float32/float64 array per testable action, named after it, "
                  "[windows, frames, 99] exp maps, windows in erd windows' order")
      ->required();
  cmd->add_option("--protocol", flags.protocol,
                  "The windows predicted: srnn8 (the standard 8 per action), w256 (256 per "
                  "action, HisRepItself), all (every start, --stride frames apart)")
      ->check(CLI::IsMember({"srnn8", "w256", "all"}))
      ->capture_default_str();
  cmd->add_option("--stride", flags.stride, "--protocol all: 25 fps frames between window starts")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--actions", flags.actions,
                  "Comma-separated actions, or all; each testable one needs its array")
      ->capture_default_str();
  cmd->add_option("--metric", flags.metric,
                  "euler (Euler-angle error, radians), mpjpe (mean joint position error, mm, in "
                  "the literature's 32-joint form, docs/spec/mpjpe.md), mpjpe22 (its mean over "
                  "the 22 predicted joints), or several: euler,mpjpe")
      ->capture_default_str();
  cmd->add_option("--horizons", flags.horizons,
                  "Milliseconds after the last observed frame (multiples of 40 up to 4000), or all")
      ->capture_default_str();
  cmd->add_option("--compare", flags.compare,
                  "Published models (e.g. hisrepitself,ltd) whose per-action numbers of the same "
                  "protocol are printed under the scored ones");
  cmd->add_option("--label", flags.label,
                  "The name the results give the predictions (default: the file's stem)");
  cmd->add_option("--note", flags.notes, "A sentence printed with the tables (repeatable)");
  add_report_output_flags(*cmd, flags.format, flags.decimals, flags.out, flags.results, flags.name);
  return cmd;
}

int run_score(const ScoreFlags& flags, bool quiet) {
  eval::TestProtocol protocol;
  protocol.windows = eval::parse_window_protocol(flags.protocol);
  protocol.stride = flags.stride;
  const std::vector<std::string> actions = data::parse_actions(flags.actions);
  std::vector<eval::Metric> metrics;
  for (const auto& m : split_commas(flags.metric)) metrics.push_back(eval::parse_metric(m));
  ERD_CHECK(!metrics.empty(), ErrorKind::kInvalidArgument,
            "--metric: expected euler, mpjpe or euler,mpjpe");
  eval::ReportOptions options;
  options.horizons_ms = eval::parse_horizons(flags.horizons);
  options.decimals = flags.decimals;
  options.notes = flags.notes;
  options.compare = eval::parse_compare(flags.compare);
  // The recorded predictor hands out the predictions of windows with identical observed
  // frames in the order one process asks for them; ranks that each score a share would not.
  ERD_CHECK(dist::size() == 1, ErrorKind::kInvalidArgument,
            "erd score runs in one process (scoring recorded predictions takes seconds); run it "
            "without mpirun");
  const std::string label =
      flags.label.value_or(std::filesystem::path(flags.predictions).stem().string());

  std::vector<io::NpzMember> arrays = io::read_npz(flags.predictions);
  const auto data_dir = data::resolve_data_dir(flags.data.data);
  const data::H36mDataset dataset(data_dir);
  StderrProgress progress(quiet);
  const eval::TestSet test = eval::load_test_set(dataset, actions, progress, protocol);
  const eval::RecordedPredictions recorded(test, std::move(arrays), flags.predictions,
                                           eval::frames_read(test, metrics, options.horizons_ms));
  const auto add_note = [&](const std::string& note) {
    if (!quiet) std::cerr << "note: " << note << "\n";
    options.notes.push_back(note);
  };
  add_note(label + ": predictions of another program read from " + flags.predictions + " (" +
           std::to_string(recorded.frames()) + " frames a window" +
           (recorded.positions() ? " of 3-D positions" : "") +
           "), scored as erd eval scores its models");
  if (!recorded.ignored().empty())
    add_note(flags.predictions + " also holds " + join_commas(recorded.ignored()) +
             ", not scored (not asked for, or not testable)");

  const auto per_metric =
      recorded.positions() ? recorded.score_positions(metrics)
                           : eval::evaluate_metrics(recorded.predictor(), test, metrics, progress);
  std::vector<eval::Evaluation> evaluations;
  for (std::size_t m = 0; m < metrics.size(); ++m) {
    eval::TestProtocol p = protocol;
    p.metric = metrics[m];
    evaluations.push_back({p, {{label, "", per_metric[m]}}});
  }
  std::cout << eval::report_in_format(flags.format, evaluations, options) << std::flush;
  eval::ReportOptions with_provenance = options;
  with_provenance.provenance = provenance(data_dir.string());
  if (flags.out)
    io::write_file_atomic(*flags.out,
                          eval::report_in_format(flags.format, evaluations, with_provenance));
  if (flags.results) {
    const std::filesystem::path dir(*flags.results);
    for (const std::string format : {"md", "csv", "json"}) {
      io::write_file_atomic(dir / (flags.name + "." + format),
                            eval::report_in_format(format, evaluations, with_provenance));
    }
    if (!quiet) std::cerr << "wrote " << (dir / flags.name).string() << ".{md,csv,json}\n";
  }
  return 0;
}

}  // namespace erd::cli
