#include "erd/cli/cmd_eval.h"

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "erd/cli/horizon_errors.h"
#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/dist.h"
#include "erd/core/error.h"
#include "erd/data/training_set.h"
#include "erd/eval/published.h"
#include "erd/eval/report.h"
#include "erd/eval/report_format.h"
#include "erd/io/atomic_file.h"
#include "erd/io/bvh_motion.h"
#include "erd/kinematics/skeleton.h"

namespace erd::cli {

CLI::App* add_eval(CLI::App& app, EvalFlags& flags) {
  CLI::App* cmd = app.add_subcommand("eval",
                                     "Evaluate models and baselines on the Human3.6M test "
                                     "(subject 5; by default the standard 8 windows per action)");
  add_data_flags(*cmd, flags.data);
  cmd->add_option("--model", flags.models,
                  "Comma-separated models, or all: zero-velocity, constant-velocity, 6-gram")
      ->capture_default_str();
  cmd->add_option("--store", flags.store,
                  "Evaluate on the held-out streams of a data set made by erd dataset (25 fps), "
                  "windows every --stride frames, instead of Human3.6M");
  cmd->add_option("--holdout", flags.holdout,
                  "Evaluate on the last N frames of every training file of --actions instead of "
                  "subject 5: the held-out tails of erd train --holdout N, windows every 50 "
                  "frames as there (model selection without the test subject)")
      ->check(CLI::Range(150, 1000000));
  cmd->add_option("--holdout-subject", flags.holdout_subject,
                  "Evaluate on all files of this training subject for --actions instead of "
                  "subject 5: the held-out data of erd train --holdout-subject, windows every 50 "
                  "frames as there")
      ->check(CLI::IsMember({1, 6, 7, 8, 9, 11}));
  cmd->add_option("--actions", flags.actions,
                  "Comma-separated actions, or all (15; untestable ones are listed as gaps); "
                  "default all, or with --holdout/--holdout-subject the actions the model files "
                  "were trained on (as erd train's held-out score)");
  cmd->add_option("--horizons", flags.horizons,
                  "Milliseconds after the last observed frame (multiples of 40 up to 4000), or all "
                  "(every frame)")
      ->capture_default_str();
  cmd->add_option("--protocol", flags.protocol,
                  "Test windows, or a comma-separated list of them: srnn8 (the standard 8 per "
                  "action), w256 (256 per action, HisRepItself), all (every start, --stride "
                  "frames apart)")
      ->capture_default_str();
  cmd->add_option("--stride", flags.stride, "--protocol all: 25 fps frames between window starts")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  cmd->add_option("--metric", flags.metric,
                  "euler (Euler-angle error, radians), mpjpe (mean joint position error, mm, in "
                  "the literature's 32-joint form, docs/spec/mpjpe.md), mpjpe22 (its mean over "
                  "the 22 predicted joints), or several: euler,mpjpe")
      ->capture_default_str();
  add_report_output_flags(*cmd, flags.format, flags.decimals, flags.out, flags.results, flags.name);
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
  cmd->add_option("--feedback-noise", flags.predictor.feedback_noise,
                  "ERD, ERD-GMM, LSTM-3LR files: the std of Gaussian noise added to each predicted "
                  "frame fed back as the next input (the training's normalised units), from the "
                  "seed (--seeds)")
      ->check(CLI::Range(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--seeds", flags.seeds,
                  "Stochastic models (crbm): evaluate seeds 1..N, one row each, and their mean")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  cmd->add_option("--compare", flags.compare,
                  "Published models (e.g. hisrepitself,ltd) whose per-action numbers of the same "
                  "protocol are printed under every model's own");
  cmd->add_option(
      "--note", flags.notes,
      "A sentence printed with the tables (repeatable), e.g. what was left out and why");
  cmd->add_flag("--per-joint", flags.per_joint,
                "Instead of the action table: every joint's share of the Euler error, per model, "
                "action and horizon (its RMS over the windows and its share of the squared error)");
  cmd->add_flag(
      "--keep-test-duplicates", flags.predictor.keep_test_duplicates,
      "Keep training files that are identical to subject-5 test files (S8 smoking, S6 posing, "
      "S11 sittingdown_2 in this release)");
  return cmd;
}

namespace {

// One model (or one seed of a stochastic model) as it is evaluated under every protocol.
struct Entry {
  zoo::MadePredictor made;
  std::string label;
  std::string published_as;
  int seed_of = 0;  // > 0: seed row of a stochastic model whose mean row follows
};

// Per-frame errors averaged over the seed rows (window by window); the Table 1 readings of
// the mean row are those of the averaged errors.
eval::ModelResults mean_of_seeds(const std::vector<eval::ModelResults>& seeds, std::string label,
                                 std::string published_as) {
  eval::ModelResults mean{std::move(label), std::move(published_as), seeds.front().actions};
  for (std::size_t s = 1; s < seeds.size(); ++s) {
    for (std::size_t a = 0; a < mean.actions.size(); ++a) {
      if (!mean.actions[a].testable()) continue;
      auto& m = mean.actions[a];
      const auto& r = seeds[s].actions[a];
      for (std::size_t w = 0; w < m.window_errors.size(); ++w) {
        for (std::size_t t = 0; t < m.window_errors[w].size(); ++t)
          m.window_errors[w][t] += r.window_errors[w][t];
      }
      for (std::size_t t = 0; t < m.mean_errors.size(); ++t) m.mean_errors[t] += r.mean_errors[t];
      for (std::size_t k = 0; k < m.joint_sq_sums.size(); ++k)
        m.joint_sq_sums[k] += r.joint_sq_sums[k];
    }
  }
  const double n = static_cast<double>(seeds.size());
  for (auto& a : mean.actions) {
    for (auto& w : a.window_errors) {
      for (double& e : w) e /= n;
    }
    for (double& e : a.mean_errors) e /= n;
    for (double& s : a.joint_sq_sums) s /= n;
  }
  return mean;
}

// The held-out data of erd train --holdout (the last frames of every training file) or
// --holdout-subject (all files of that subject): the same files (test duplicates left out
// unless kept), the same frames, windows every 50 frames as erd train makes them.
eval::TestSet holdout_windows(const data::H36mDataset& dataset,
                              const std::vector<std::string>& actions, const EvalFlags& flags,
                              ProgressSink& progress) {
  data::TrainingSetSpec spec;
  spec.actions = actions;
  spec.drop_test_duplicates = !flags.predictor.keep_test_duplicates;
  spec.holdout_frames = flags.holdout;
  spec.holdout_subject = flags.holdout_subject;
  return eval::holdout_test_set(data::build_training_set(dataset, spec, progress).holdout,
                                eval::kHoldoutStride);
}

// With --holdout or --holdout-subject and no --actions: the actions the model files were
// trained on, so that the held-out score note equals erd train's. Files that record none
// (baselines, models of all 15) do not constrain; files that disagree need --actions.
std::vector<std::string> holdout_actions(const std::vector<Entry>& entries, const char* flag) {
  const Entry* first = nullptr;
  for (const auto& e : entries) {
    if (e.made.trained_on.empty()) continue;
    if (first == nullptr) {
      first = &e;
      continue;
    }
    auto a = first->made.trained_on, b = e.made.trained_on;
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    ERD_CHECK(a == b, ErrorKind::kInvalidArgument, flag, ": ", first->label, " was trained on ",
              join_commas(first->made.trained_on), " and ", e.label, " on ",
              join_commas(e.made.trained_on), "; name the held-out actions with --actions");
  }
  return first ? first->made.trained_on : data::parse_actions("all");
}

}  // namespace

int run_eval(const EvalFlags& flags, bool quiet) {
  // Everything a user can get wrong is checked before any file is read.
  const std::vector<std::string> models = zoo::parse_models(flags.models);
  std::vector<std::string> actions = data::parse_actions(flags.actions.value_or("all"));
  eval::ReportOptions options;
  options.horizons_ms = eval::parse_horizons(flags.horizons);
  options.decimals = flags.decimals;
  options.notes = flags.notes;
  options.compare = eval::parse_compare(flags.compare);
  std::vector<eval::WindowProtocol> window_protocols;
  for (const auto& p : split_commas(flags.protocol))
    window_protocols.push_back(eval::parse_window_protocol(p));
  ERD_CHECK(flags.holdout == 0 || flags.holdout_subject == 0, ErrorKind::kInvalidArgument,
            "--holdout and --holdout-subject: one held-out set at a time");
  ERD_CHECK(flags.holdout_subject == 0 || (!flags.store && flags.protocol == "srnn8"),
            ErrorKind::kInvalidArgument,
            "--holdout-subject chooses its own windows (the subject's files); it goes with "
            "neither --store nor --protocol");
  ERD_CHECK(flags.holdout == 0 || (!flags.store && flags.protocol == "srnn8"),
            ErrorKind::kInvalidArgument,
            "--holdout chooses its own windows (the training files' tails); it goes with neither "
            "--store nor --protocol");
  if (flags.holds_out()) window_protocols = {eval::WindowProtocol::kHoldout};
  std::vector<eval::Metric> metrics;
  for (const auto& m : split_commas(flags.metric)) metrics.push_back(eval::parse_metric(m));
  ERD_CHECK(!flags.per_joint ||
                (metrics == std::vector{eval::Metric::kEuler} && window_protocols.size() == 1),
            ErrorKind::kInvalidArgument,
            "--per-joint splits the Euler error of one protocol: it goes with --metric euler and "
            "one --protocol");
  // A store replaces Human3.6M: its held-out streams are the test set, one entry each.
  std::shared_ptr<const io::MotionStore> store;
  std::optional<data::H36mDataset> dataset;
  std::string data_source;
  if (flags.store) {
    store = std::make_shared<const io::MotionStore>(*flags.store);
    window_protocols = {eval::WindowProtocol::kStore};
    data_source = *flags.store;
    ERD_CHECK(store->info().skeleton_bvh.empty() ||
                  std::all_of(metrics.begin(), metrics.end(),
                              [](eval::Metric m) { return m == eval::Metric::kEuler; }),
              ErrorKind::kInvalidArgument,
              "--metric mpjpe and mpjpe22 use the Human3.6M skeleton; this data set has its own "
              "(use euler)");
  } else {
    const auto data_dir = data::resolve_data_dir(flags.data.data);
    dataset.emplace(data_dir);
    data_source = data_dir.string();
  }

  StderrProgress progress(quiet);
  const auto add_note = [&](const std::string& note) {
    if (std::find(options.notes.begin(), options.notes.end(), note) != options.notes.end()) return;
    if (!quiet) std::cerr << "note: " << note << "\n";
    options.notes.push_back(note);
  };
  if (flags.holdout_subject > 0) {
    add_note("held-out data: all files of subject " + std::to_string(flags.holdout_subject) +
             " (erd train --holdout-subject " + std::to_string(flags.holdout_subject) + ")");
  } else if (flags.holdout > 0) {
    add_note("held-out data: the last " + std::to_string(flags.holdout) +
             " frames of every training file (erd train --holdout " +
             std::to_string(flags.holdout) + ")");
  }
  std::vector<eval::Evaluation> evaluations;
  for (const auto windows : window_protocols) {
    // Predictors are made afresh for each window protocol: a stochastic one (the CRBM) draws
    // its samples in the order of its calls, so each protocol's numbers must not depend on
    // which protocols ran before it. Notes are kept once.
    std::vector<Entry> entries;
    for (const auto& name : models) {
      zoo::MadePredictor made =
          zoo::make_predictor(name, dataset ? &*dataset : nullptr, flags.predictor, progress);
      for (const auto& note : made.notes) add_note(note);
      // erd eval scores a list of models, so noise meant for the networks that feed their
      // frames back is not an error for the rest, but their results say they ran without it.
      if (flags.predictor.feedback_noise > 0.0 && !made.feeds_back)
        add_note(made.label +
                 " does not feed its own frames back: scored without --feedback-noise");
      if (!made.stochastic || flags.seeds <= 1) {
        const std::string label = made.label;
        const std::string published_as = made.published_as;
        entries.push_back({std::move(made), label, published_as, 0});
        continue;
      }
      for (int s = 1; s <= flags.seeds; ++s) {
        zoo::PredictorOptions po = flags.predictor;
        po.seed = static_cast<std::uint64_t>(s);
        zoo::MadePredictor seeded =
            zoo::make_predictor(name, dataset ? &*dataset : nullptr, po, progress);
        const std::string label = seeded.label + " seed " + std::to_string(s);
        entries.push_back({std::move(seeded), label, made.published_as, s});
      }
    }
    if (flags.holds_out() && !flags.actions) {
      actions = holdout_actions(entries, flags.holdout > 0 ? "--holdout" : "--holdout-subject");
      if (actions.size() < data::parse_actions("all").size())
        add_note("held-out actions: " + join_commas(actions) +
                 ", those the model files were trained on (--actions names others)");
    }
    eval::TestProtocol protocol;
    protocol.windows = windows;
    protocol.stride = flags.holds_out() ? eval::kHoldoutStride : flags.stride;
    std::vector<std::string> left_out;
    const eval::TestSet test = store ? eval::load_store_test_set(*store, flags.stride, &left_out)
                               : flags.holds_out()
                                   ? holdout_windows(*dataset, actions, flags, progress)
                                   : eval::load_test_set(*dataset, actions, progress, protocol);
    if (!left_out.empty()) {
      options.notes.push_back(std::to_string(left_out.size()) +
                              " held-out streams are shorter than 150 frames and not scored");
    }
    ERD_CHECK(!test.actions.empty(), ErrorKind::kInvalidArgument, data_source,
              ": no held-out stream of 150 frames or more to evaluate on");
    // Human3.6M actions a network never trained on are scored like the others (the ERD
    // family's 11-action means are mostly such actions); the results say so.
    if (!store) {
      std::vector<std::string> scored;
      for (const auto& a : test.actions) {
        if (a.testable()) scored.push_back(a.action);
      }
      for (const auto& e : entries) {
        if (auto note = zoo::unseen_actions_note(e.made, scored)) add_note(*note);
      }
    }
    // Each window is predicted once and scored with every metric.
    std::vector<eval::Evaluation> evs;
    for (const auto metric : metrics) {
      eval::TestProtocol p = protocol;
      p.metric = metric;
      evs.push_back({p, {}});
    }
    std::vector<std::vector<eval::ModelResults>> seeds(metrics.size());
    for (const auto& e : entries) {
      auto per_metric =
          eval::evaluate_metrics(e.made.predict, test, metrics, progress, e.made.predict_batch);
      // The one number erd train selects on, so that a model file can be ranked against the
      // run's holdout.csv without adding up the table.
      for (std::size_t m = 0; flags.holds_out() && m < metrics.size(); ++m) {
        if (metrics[m] != eval::Metric::kEuler) continue;
        char line[64];
        std::snprintf(line, sizeof line, "%.4f",
                      train::HoldoutLog::measure(horizon_errors(per_metric[m])).score);
        add_note(e.label + ": held-out score " + line +
                 " (erd train's: the mean over the "
                 "actions of their mean Euler error at the six horizons)");
      }
      for (std::size_t m = 0; m < metrics.size(); ++m) {
        evs[m].results.push_back(
            {e.label, e.seed_of > 0 ? "" : e.published_as, std::move(per_metric[m])});
        if (e.seed_of == 0) continue;
        seeds[m].push_back(evs[m].results.back());
        if (e.seed_of == flags.seeds) {
          const std::string base = e.label.substr(0, e.label.rfind(" seed "));
          evs[m].results.push_back(
              mean_of_seeds(seeds[m], base + " (mean of " + std::to_string(flags.seeds) + " seeds)",
                            e.published_as));
          seeds[m].clear();
        }
      }
    }
    for (auto& ev : evs) evaluations.push_back(std::move(ev));
  }

  // Joint names of the evaluated skeleton: Human3.6M's, or a store's own.
  std::vector<std::string> joint_names;
  if (flags.per_joint) {
    const kinematics::Skeleton skeleton =
        store && !store->info().skeleton_bvh.empty()
            ? io::bvh_to_motion(io::parse_bvh(store->info().skeleton_bvh, *flags.store), {})
                  .skeleton
            : kinematics::h36m_skeleton();
    for (const auto& j : skeleton.joints()) joint_names.push_back(j.name);
  }
  const auto render_all = [&](const std::string& format, const eval::ReportOptions& o) {
    if (flags.per_joint) {
      eval::ReportOptions one = o;
      one.protocol = evaluations.front().protocol;
      const auto& r = evaluations.front().results;
      if (format == "md") return eval::report_joints_markdown(r, one, joint_names);
      if (format == "csv") return eval::report_joints_csv(r, one, joint_names);
      return eval::report_joints_json(r, one, joint_names);
    }
    return eval::report_in_format(format, evaluations, o);
  };
  // Under mpirun every rank holds the gathered results; rank 0 alone prints and writes.
  if (dist::rank() != 0) return 0;
  std::cout << render_all(flags.format, options) << std::flush;
  eval::ReportOptions with_provenance = options;
  with_provenance.provenance = provenance(data_source);
  if (flags.out) io::write_file_atomic(*flags.out, render_all(flags.format, with_provenance));
  if (flags.results) {
    const std::filesystem::path dir(*flags.results);
    for (const std::string format : {"md", "csv", "json"}) {
      io::write_file_atomic(dir / (flags.name + "." + format), render_all(format, with_provenance));
    }
    if (!quiet) std::cerr << "wrote " << (dir / flags.name).string() << ".{md,csv,json}\n";
  }
  return 0;
}

}  // namespace erd::cli
