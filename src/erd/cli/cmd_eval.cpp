#include "erd/cli/cmd_eval.h"

#include <charconv>
#include <iostream>

#include "erd/cli/progress.h"
#include "erd/core/error.h"
#include "erd/eval/report.h"
#include "erd/io/atomic_file.h"

namespace erd::cli {
namespace {

std::vector<int> parse_horizons(const std::string& list) {
  std::vector<int> out;
  if (list == "all") {
    for (Index t = 1; t <= data::kFutureFrames; ++t) out.push_back(static_cast<int>(40 * t));
    return out;
  }
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string item = list.substr(start, comma - start);
    int ms = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), ms);
    ERD_CHECK(ec == std::errc() && end == item.data() + item.size(), ErrorKind::kInvalidArgument,
              "--horizons: \"", item,
              "\" is not a whole number of milliseconds; expected e.g. 80,160,320 or all");
    eval::horizon_frame(ms);  // validates
    out.push_back(ms);
    start = comma + 1;
  }
  return out;
}

std::string render(const std::string& format, const std::vector<eval::ModelResults>& results,
                   const eval::ReportOptions& options) {
  if (format == "md") return eval::report_markdown(results, options);
  if (format == "csv") return eval::report_csv(results, options);
  return eval::report_json(results, options);
}

}  // namespace

CLI::App* add_eval(CLI::App& app, EvalFlags& flags) {
  CLI::App* cmd = app.add_subcommand("eval",
                                     "Evaluate models and baselines on the Human3.6M test "
                                     "(subject 5; by default the standard 8 windows per action)");
  add_data_flags(*cmd, flags.data);
  cmd->add_option("--model", flags.models,
                  "Comma-separated models, or all: zero-velocity, constant-velocity, 6-gram")
      ->capture_default_str();
  cmd->add_option("--actions", flags.actions,
                  "Comma-separated actions, or all (15; untestable ones are listed as gaps)")
      ->capture_default_str();
  cmd->add_option("--horizons", flags.horizons,
                  "Milliseconds after the last observed frame (multiples of 40 up to 4000), or all "
                  "(every frame)")
      ->capture_default_str();
  cmd->add_option("--protocol", flags.protocol,
                  "Test windows: srnn8 (the standard 8 per action), w256 (256 per action, "
                  "HisRepItself) or all (every start, --stride frames apart)")
      ->check(CLI::IsMember({"srnn8", "w256", "all"}))
      ->capture_default_str();
  cmd->add_option("--stride", flags.stride, "--protocol all: 25 fps frames between window starts")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--metric", flags.metric,
                  "euler (Euler-angle error, radians) or mpjpe (mean joint position error, mm)")
      ->check(CLI::IsMember({"euler", "mpjpe"}))
      ->capture_default_str();
  cmd->add_option("--format", flags.format, "Output on stdout: md, csv or json")
      ->check(CLI::IsMember({"md", "csv", "json"}))
      ->capture_default_str();
  cmd->add_option("--decimals", flags.decimals, "Decimals in the Markdown table")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();
  cmd->add_option("--out", flags.out,
                  "Also write the output (with a provenance header) to this file");
  cmd->add_option("--results", flags.results,
                  "Write NAME.md, NAME.csv and NAME.json into this folder");
  cmd->add_option("--name", flags.name, "File stem for --results")->capture_default_str();
  cmd->add_option("--ngram-train", flags.predictor.ngram_train,
                  "6-gram database: paper (walking, eating, smoking, as in the ERD paper) or all")
      ->check(CLI::IsMember({"paper", "all"}))
      ->capture_default_str();
  cmd->add_option("--ngram-window", flags.predictor.ngram_window,
                  "Frames compared by the N-gram (the paper: 6)")
      ->check(CLI::Range(1, 50))
      ->capture_default_str();
  cmd->add_option("--gpdm-conditioning", flags.predictor.gpdm_conditioning,
                  "How a GPDM model places the observed frames in latent space: map (MAP "
                  "latents, model fixed) or nearest (nearest training frames)")
      ->check(CLI::IsMember({"map", "nearest"}))
      ->capture_default_str();
  cmd->add_option("--seeds", flags.seeds,
                  "Stochastic models (crbm): evaluate seeds 1..N, one row each, and their mean")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_flag(
      "--keep-test-duplicates", flags.predictor.keep_test_duplicates,
      "Keep training files that are identical to subject-5 test files (S8 smoking, S6 posing, "
      "S11 sittingdown_2 in this release)");
  return cmd;
}

int run_eval(const EvalFlags& flags, bool quiet) {
  // Everything a user can get wrong is checked before any file is read.
  const std::vector<std::string> models = parse_models(flags.models);
  const std::vector<std::string> actions = data::parse_actions(flags.actions);
  eval::ReportOptions options;
  options.horizons_ms = parse_horizons(flags.horizons);
  options.decimals = flags.decimals;
  options.protocol.windows = eval::parse_window_protocol(flags.protocol);
  options.protocol.stride = flags.stride;
  options.protocol.metric = eval::parse_metric(flags.metric);
  const auto data_dir = data::resolve_data_dir(flags.data.data);

  StderrProgress progress(quiet);
  const data::H36mDataset dataset(data_dir);
  const eval::TestSet test = eval::load_test_set(dataset, actions, progress, options.protocol);
  std::vector<eval::ModelResults> results;
  for (const auto& name : models) {
    MadePredictor made = make_predictor(name, dataset, flags.predictor, progress);
    for (const auto& note : made.notes) {
      if (!quiet) std::cerr << "note: " << note << "\n";
      options.notes.push_back(note);
    }
    if (!made.stochastic || flags.seeds <= 1) {
      results.push_back(
          {made.label, made.published_as, eval::evaluate(made.predict, test, progress)});
      continue;
    }
    // Stochastic models: one row per seed 1..N, then their mean (per-frame errors averaged
    // over the seeds, window by window; the Table 1 readings of that row are of the averaged
    // errors).
    eval::ModelResults mean{
        made.label + " (mean of " + std::to_string(flags.seeds) + " seeds)", made.published_as, {}};
    for (int s = 1; s <= flags.seeds; ++s) {
      PredictorOptions po = flags.predictor;
      po.seed = static_cast<std::uint64_t>(s);
      const MadePredictor seeded = make_predictor(name, dataset, po, progress);
      eval::ModelResults r{seeded.label + " seed " + std::to_string(s), "",
                           eval::evaluate(seeded.predict, test, progress)};
      if (mean.actions.empty()) {
        mean.actions = r.actions;
      } else {
        for (std::size_t a = 0; a < r.actions.size(); ++a) {
          if (!r.actions[a].testable()) continue;
          for (std::size_t w = 0; w < r.actions[a].window_errors.size(); ++w) {
            for (std::size_t t = 0; t < r.actions[a].window_errors[w].size(); ++t) {
              mean.actions[a].window_errors[w][t] += r.actions[a].window_errors[w][t];
            }
          }
          for (std::size_t t = 0; t < r.actions[a].mean_errors.size(); ++t) {
            mean.actions[a].mean_errors[t] += r.actions[a].mean_errors[t];
          }
        }
      }
      results.push_back(std::move(r));
    }
    for (auto& a : mean.actions) {
      for (auto& w : a.window_errors) {
        for (double& e : w) e /= flags.seeds;
      }
      for (double& e : a.mean_errors) e /= flags.seeds;
    }
    results.push_back(std::move(mean));
  }

  std::cout << render(flags.format, results, options) << std::flush;
  eval::ReportOptions with_provenance = options;
  with_provenance.provenance = provenance(data_dir.string());
  if (flags.out) io::write_file_atomic(*flags.out, render(flags.format, results, with_provenance));
  if (flags.results) {
    const std::filesystem::path dir(*flags.results);
    for (const std::string format : {"md", "csv", "json"}) {
      io::write_file_atomic(dir / (flags.name + "." + format),
                            render(format, results, with_provenance));
    }
    if (!quiet) std::cerr << "wrote " << (dir / flags.name).string() << ".{md,csv,json}\n";
  }
  return 0;
}

}  // namespace erd::cli
