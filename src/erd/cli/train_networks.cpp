#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <utility>

#include "erd/cli/horizon_errors.h"
#include "erd/cli/progress.h"
#include "erd/cli/train_runs.h"
#include "erd/core/comma_list.h"
#include "erd/core/dist.h"
#include "erd/core/error.h"
#include "erd/eval/protocol.h"
#include "erd/kinematics/positions.h"
#include "erd/train/checkpoint.h"
#include "erd/train/mlp_training.h"
#include "erd/train/network_data.h"
#include "erd/train/resume_check.h"
#include "erd/train/run_loop.h"
#include "erd/zoo/predictors.h"

// The networks' runners (the ERD family, the MLP): their data and validation windows, their
// recipe from the flags, a resumed run's or a fine-tune's checks against its file (the flags
// it keeps are train/resume_check.h's; which of them were given is the CLI's), and their
// trainers as the library's run loop (train/run_loop.h) drives them.
namespace erd::cli {
namespace {

namespace fs = std::filesystem;

// The training data (train/network_data.h) and what the run validates on: the held-out
// tails or subject, the test subject's windows (--validate-on test), or a store's held-out
// streams when it is at 25 fps and has some.
struct RunData {
  train::NetworkData data;
  eval::TestSet validation;
  std::vector<std::string> notes;  // for the start-up line
};

RunData load_run_data(const TrainFlags& f, ProgressSink& progress) {
  RunData r;
  if (!f.store.empty()) {
    ERD_CHECK(f.actions.empty(), ErrorKind::kInvalidArgument,
              "--actions selects Human3.6M actions; a --store trains on all its training streams");
    r.data = train::load_store_data(f.store);
    const io::MotionStore& store = *r.data.store;
    if (store.split(io::StoreSplit::kTest).empty()) {
      r.notes.push_back("no held-out streams, so no validation");
    } else if (std::abs(store.info().fps - 25.0) > 1e-9) {
      r.notes.push_back("validation needs a 25 fps data set, this one is at " +
                        std::to_string(store.info().fps) + " fps");
    } else {
      std::vector<std::string> short_streams;
      r.validation = eval::load_store_test_set(store, 50, &short_streams);
      if (!short_streams.empty())
        r.notes.push_back(std::to_string(short_streams.size()) +
                          " held-out streams shorter than 150 frames are not validated on");
    }
    return r;
  }
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  const std::vector<std::string> actions = data::parse_actions(training_actions(f));
  r.data = train::load_h36m_data(dataset, actions, f.validation, progress);
  const data::TrainingSet& set = *r.data.set;
  if (f.validation.held_out()) {
    r.validation = eval::holdout_test_set(set.holdout, eval::kHoldoutStride);
    Index windows = 0;
    for (const auto& a : r.validation.actions) windows += static_cast<Index>(a.windows.size());
    r.notes.push_back("validated on " + f.validation.words() + " (" + std::to_string(windows) +
                      " windows)");
  }
  if (!set.excluded.empty()) {
    std::string names = "left out as test duplicates:";
    for (const auto& n : set.excluded) names += " " + n;
    r.notes.push_back(names);
  }
  // The test subject's files are read only when asked for (docs/spec/validation.md).
  if (f.validation.kind == data::ValidationKind::kTest) {
    NullProgress silent;
    r.validation = eval::load_test_set(dataset, actions, silent);
    r.notes.push_back("validated on the " + f.validation.words() +
                      "'s windows: reported only, never selecting a model");
  }
  return r;
}

double data_fps(const RunData& d) { return d.data.store ? d.data.store->info().fps : 25.0; }

// The start-up line: the model, its size, its data, the recipe's batch and length (`recipe`
// adds what else a recipe says), and where a resumed run resumes.
void print_start(const std::string& name, Index params, const RunData& d, Index windows,
                 Index frames, Index batch, long long iterations, const std::string& recipe,
                 std::optional<long long> resumed_at) {
  std::cerr << "train: " << name << ", " << params << " parameters, " << d.data.streams
            << " streams, " << windows << " windows of " << frames << " frames, batch " << batch
            << ", " << iterations << " iterations";
  if (dist::size() > 1) std::cerr << ", " << dist::size() << " MPI ranks";
  std::cerr << recipe;
  for (const auto& n : d.notes) std::cerr << "; " << n;
  std::cerr << (resumed_at ? "; resuming at iteration " + std::to_string(*resumed_at) : "") << "\n";
}

// The loop's options from the flags (checked by run_train).
train::RunOptions run_options(const TrainFlags& f, const RunData& d, bool resumed,
                              long long iterations, bool quiet) {
  train::RunOptions o;
  o.out = run_folder(f);
  o.iterations = iterations;
  o.checkpoint_every = f.checkpoint_every;
  o.keep_every = f.keep_every;
  o.resumed = resumed;
  train::ValidationOptions& v = o.validation;
  v.every = f.validate_every;
  v.patience = f.patience;
  if (f.validation.held_out()) {
    v.use = train::ValidationUse::kSelect;
    v.label = f.validation.words();
  } else if (f.validation.kind == data::ValidationKind::kTest || d.data.store) {
    v.use = train::ValidationUse::kReport;
    v.label = d.data.store ? "held-out streams" : f.validation.words();
    v.report_log = d.data.store ? "validation.csv" : "test.csv";
  }
  o.console = quiet ? nullptr : &std::cerr;
  o.tty = ::isatty(STDERR_FILENO) == 1;
  return o;
}

// What the two networks' runs share as the loop sees them: the data they validate on, and
// their files, which differ in their writer only.
class NetworkRun : public train::NetworkRunModel {
 public:
  NetworkRun(const TrainFlags& f, const RunData& d, const data::NormStats& norm)
      : provenance_(run_provenance(f, data_fps(d))), validation_(d.validation), norm_(norm) {}
  void save_checkpoint(const fs::path& path) final {
    save(path, true,
         train::provenance_json(provenance_, "iteration", iteration(), train::kIterationSelected));
  }
  void save_parameters(const fs::path& path, long long iteration, const char* selected) final {
    save(path, false, train::provenance_json(provenance_, "iteration", iteration, selected));
  }

 protected:
  // Writes the model file, with the trainer's state when `checkpoint`.
  virtual void save(const fs::path& path, bool checkpoint, std::string provenance) = 0;

  train::RunProvenance provenance_;
  const eval::TestSet& validation_;
  const data::NormStats& norm_;
  NullProgress silent_;
};

class ErdFamilyRun final : public NetworkRun {
 public:
  ErdFamilyRun(const TrainFlags& f, const RunData& d, const data::NormStats& norm,
               models::ErdModel& model, train::Trainer& trainer)
      : NetworkRun(f, d, norm), model_(model), trainer_(trainer) {}
  long long iteration() const override { return trainer_.state().iteration; }
  bool done() const override { return trainer_.done(); }
  train::RunStep step() override {
    const train::StepReport r = trainer_.step();
    return {r.iteration, r.loss, r.grad_norm, r.lr, r.noise};
  }
  // The windows of an action go through the network together (one GEMM a step, not one
  // matrix-vector product a window): the same numbers up to float rounding.
  std::vector<train::ActionErrors> validate() override {
    const eval::Metric euler[] = {eval::Metric::kEuler};
    return horizon_errors(eval::evaluate_metrics(zoo::model_predictor(model_, norm_), validation_,
                                                 euler, silent_,
                                                 zoo::model_batch_predictor(model_, norm_))
                              .front());
  }

 private:
  void save(const fs::path& path, bool checkpoint, std::string provenance) override {
    train::save_model(path, model_, norm_,
                      {checkpoint ? &trainer_ : nullptr, std::move(provenance)});
  }

  models::ErdModel& model_;
  train::Trainer& trainer_;
};

class MlpRun final : public NetworkRun {
 public:
  MlpRun(const TrainFlags& f, const RunData& d, const data::NormStats& norm,
         models::MotionMlp& model, train::MlpTrainer& trainer)
      : NetworkRun(f, d, norm), model_(model), trainer_(trainer) {}
  long long iteration() const override { return trainer_.iteration(); }
  bool done() const override { return trainer_.done(); }
  train::RunStep step() override {
    const train::MlpStepReport r = trainer_.step();
    return {r.iteration, r.loss, r.grad_norm, r.lr};
  }
  std::vector<train::ActionErrors> validate() override {
    const eval::Predictor predict = [this](const Frames& observed, Index n_future) {
      return train::mlp_predict(model_, norm_, observed, n_future);
    };
    return horizon_errors(eval::evaluate(predict, validation_, silent_));
  }

 private:
  void save(const fs::path& path, bool checkpoint, std::string provenance) override {
    train::save_mlp(path, model_, norm_, {checkpoint ? &trainer_ : nullptr, std::move(provenance)});
  }

  models::MotionMlp& model_;
  train::MlpTrainer& trainer_;
};

// What a resumed run's or a fine-tune's file held out must be what this run holds out:
// otherwise its held-out score would be measured on frames the network was trained on.
void check_held_out(const TrainFlags& f, const std::string& provenance, const std::string& source,
                    const std::string& prefix, const char* needs) {
  const data::ValidationSplit held = train::held_out_of(provenance, source);
  ERD_CHECK(held == f.validation.held_out_part(), ErrorKind::kInvalidArgument, prefix,
            " was trained with ", train::held_out_flags(held), "; ", needs, " (now ",
            train::held_out_flags(f.validation.held_out_part()), ")");
}

// "500r,500": layer sizes, "r" marking a ReLU.
std::vector<models::DenseSpec> parse_dense(const std::string& list, const std::string& flag) {
  std::vector<models::DenseSpec> out;
  if (list == "none") return out;
  for (std::string item : split_commas(list)) {
    const bool relu = !item.empty() && item.back() == 'r';
    if (relu) item.pop_back();
    out.push_back({parse_number<Index>(item, flag), relu});
  }
  return out;
}

models::ErdConfig model_config(const TrainFlags& f, Index dims) {
  models::ErdConfig c;
  if (f.model == "erd" || f.model == "erd-gmm") {
    c = models::erd_paper_config(dims);
    if (f.model == "erd-gmm") {
      c.name = "erd-gmm";
      c.output = models::OutputKind::kGmm;
      c.gmm = {f.gmm_components, f.gmm_pad};
    }
  } else {
    c = models::lstm3lr_paper_config(dims);
  }
  if (f.encoder) c.encoder = parse_dense(*f.encoder, "--encoder");
  if (f.decoder) c.decoder = parse_dense(*f.decoder, "--decoder");
  if (f.lstm) {
    c.lstm.clear();
    for (const auto& s : split_commas(*f.lstm)) c.lstm.push_back(parse_number<Index>(s, "--lstm"));
  }
  ERD_CHECK(f.bptt_truncate >= 0, ErrorKind::kInvalidArgument, "--bptt-truncate must be >= 0");
  c.bptt_truncate = f.bptt_truncate;
  return c;
}

// The architecture flags, all of them when `config` (a file's) is not what this command's
// flags make: one JSON comparison cannot say which flag differs, so callers name those given.
std::vector<std::string> architecture_changes(const TrainFlags& f,
                                              const models::ErdConfig& config) {
  if (train::config_to_json(model_config(f, config.input_dims)) == train::config_to_json(config))
    return {};
  return {"--encoder", "--lstm", "--decoder", "--bptt-truncate", "--gmm-components", "--gmm-pad"};
}

// A fine-tune of the ERD family starts from `start`, a model file: its configuration (flags
// that name another are refused) and its normalisation statistics, which replace the ones
// of this run's data, since the network was trained on inputs scaled by them. It must have
// held out the same data as this run.
void start_fine_tune(const TrainFlags& f, const train::LoadedModel& start, RunData& data) {
  const models::ErdConfig& c = start.model->config();
  ERD_CHECK(c.name == f.model, ErrorKind::kInvalidArgument, "--init ", f.init, " is an ", c.name,
            " and this run's --model is ", f.model);
  ERD_CHECK(start.norm.used == data.data.norm.used, ErrorKind::kInvalidArgument, "--init ", f.init,
            ": its model reads other dims than this data set's");
  const std::string names = given_among(f, architecture_changes(f, c));
  ERD_CHECK(names.empty(), ErrorKind::kInvalidArgument, "--init ", f.init,
            ": the model configuration is the file's, and ", names, " differ from it");
  check_held_out(f, start.provenance, f.init, "--init " + f.init,
                 "a fine-tune of it needs the same");
  data.data.norm = start.norm;
}

}  // namespace

// The ERD family: the reference recipe from the flags, or a resumed run's from its checkpoint.
int run_network_train(const TrainFlags& f, bool quiet) {
  train::TrainConfig tc;
  tc.windows = {f.seq, 16, f.stride};
  tc.batch = f.batch;
  tc.iterations = f.iterations;
  tc.optimizer = f.optimizer;
  tc.momentum = f.momentum;
  tc.lr = {f.lr, parse_schedule(f.lr_drops, "--lr-drops")};
  tc.clip = f.clip;
  tc.noise = parse_schedule(f.noise, "--noise");
  tc.posture_jitter = f.posture_jitter;
  if (!f.auto_condition.empty()) {
    ERD_CHECK(f.model == "erd" || f.model == "lstm3lr", ErrorKind::kInvalidArgument,
              "--auto-condition: for erd and lstm3lr (it feeds back output frames, which the ",
              f.model, "'s output is not)");
    const auto cycle = parse_schedule(f.auto_condition, "--auto-condition");
    ERD_CHECK(cycle.size() == 1 && cycle[0].first >= 1 && cycle[0].second >= 1 &&
                  cycle[0].second == std::floor(cycle[0].second),
              ErrorKind::kInvalidArgument, "--auto-condition ", f.auto_condition,
              ": expected G:C, two whole numbers >= 1 (e.g. 5:5)");
    tc.ac_ground_truth = static_cast<Index>(cycle[0].first);
    tc.ac_condition = static_cast<Index>(cycle[0].second);
  }
  tc.seed = f.seed;
  tc.init = f.init;
  const fs::path checkpoint = run_checkpoint(f, true);
  StderrProgress progress(quiet);
  RunData run_data = load_run_data(f, progress);
  std::optional<train::LoadedModel> fine_tune;
  if (!f.resume && !f.init.empty()) {
    fine_tune = train::load_model(f.init);
    start_fine_tune(f, *fine_tune, run_data);
  }
  const data::NormStats& norm = run_data.data.norm;
  const Index dims = static_cast<Index>(norm.used.size());

  std::unique_ptr<models::ErdModel> model;
  std::optional<train::LoadedModel> resumed;
  if (f.resume) {
    resumed = train::load_model(checkpoint);
    model = std::move(resumed->model);
    train::check_resumable(resumed->train_state.has_value(), checkpoint);
    const train::TrainConfig asked = tc;
    tc = *resumed->train_config;
    tc.iterations = f.iterations;  // a resumed run may be extended
    std::vector<std::string> changed = train::changed_flags(train::kept_flags(tc, asked));
    check_held_out(f, resumed->provenance, checkpoint.string(), checkpoint.string(),
                   "--resume needs the same");
    for (auto& flag : architecture_changes(f, model->config())) changed.push_back(std::move(flag));
    check_resumed_recipe(f, changed);
  } else if (fine_tune) {
    model = std::move(fine_tune->model);
  } else {
    model = std::make_unique<models::ErdModel>(model_config(f, dims));
    Rng init = Rng(f.seed).split("init");
    model->init(init);
  }
  train::Trainer trainer(*model, train::network_streams(run_data.data, norm.used, true), tc);
  if (resumed) {
    trainer.sgd() = resumed->sgd;
    trainer.adam() = resumed->adam;
    trainer.restore(*resumed->train_state);
  }
  if (!quiet) {
    std::ostringstream recipe;
    if (tc.posture_jitter > 0.0) recipe << ", posture jitter " << tc.posture_jitter;
    if (tc.ac_condition > 0)
      recipe << ", auto-conditioned " << tc.ac_ground_truth << ":" << tc.ac_condition;
    print_start(model->config().name, model->params().size(), run_data, trainer.windows(),
                tc.windows.length, tc.batch, tc.iterations, recipe.str(),
                resumed ? std::optional<long long>(trainer.state().iteration) : std::nullopt);
  }
  train::RunOptions options = run_options(f, run_data, resumed.has_value(), tc.iterations, quiet);
  options.log_noise = true;
  ErdFamilyRun run(f, run_data, norm, *model, trainer);
  train::run_training(run, options, progress);
  return 0;
}

// The all-MLP model: raw predicted dims of the training streams of all actions by default,
// Adam steps on random windows, siMLPe's recipe where the flags do not say otherwise.
int run_mlp_train(const TrainFlags& f, bool quiet) {
  const fs::path file = run_checkpoint(f, true);
  models::MotionMlpConfig mc;
  mc.observed = f.mlp_observed;
  mc.predicted = f.mlp_predicted;
  mc.blocks = f.mlp_blocks;
  mc.dct = !f.mlp_no_dct;
  mc.layer_norm = !f.mlp_no_norm;
  mc.residual_output = !f.mlp_no_residual;
  mc.velocity_weight = f.mlp_velocity_weight;
  mc.space = f.mlp_space == "positions" ? models::MlpSpace::kPositions : models::MlpSpace::kExpMap;
  train::MlpTrainConfig tc;
  if (given(f, "--batch")) tc.batch = f.batch;
  tc.iterations = given(f, "--iterations") ? f.iterations : 40000;
  if (given(f, "--lr")) tc.lr.base = f.lr;
  if (given(f, "--lr-drops")) tc.lr.boundaries = parse_schedule(f.lr_drops, "--lr-drops");
  tc.weight_decay = f.weight_decay;
  tc.reverse = !f.mlp_no_reverse;
  tc.seed = f.seed;
  tc.rollout = f.mlp_rollout;
  tc.init = f.init;

  StderrProgress progress(quiet);
  const RunData run_data = load_run_data(f, progress);
  const data::NormStats norm = train::mlp_norm_stats(run_data.data.norm);
  mc.dims = mc.space == models::MlpSpace::kPositions
                ? 3 * static_cast<Index>(kinematics::kPredictedJoints.size())
                : static_cast<Index>(norm.used.size());

  std::unique_ptr<models::MotionMlp> model;
  std::optional<train::MlpFile> resumed;
  if (f.resume) {
    resumed = train::load_mlp(file);
    train::check_resumable(resumed->train_config.has_value(), file);
    const train::MlpTrainConfig& saved = *resumed->train_config;
    std::vector<std::string> changed = train::changed_flags(train::kept_flags(saved, tc));
    for (auto& n : train::changed_flags(train::kept_flags(resumed->model().config(), mc)))
      changed.push_back(std::move(n));
    check_resumed_recipe(f, changed);
    ERD_CHECK(resumed->norm.used == norm.used, ErrorKind::kInvalidArgument, file.string(),
              ": its predicted dims differ from this data set's");
    check_held_out(f, resumed->provenance, file.string(), file.string(), "--resume needs the same");
    model = std::move(resumed->models.front());
    mc = model->config();  // flags not given take the saved recipe's values
    const long long iterations = tc.iterations;
    tc = saved;
    tc.iterations = iterations;  // a resumed run may be extended
  } else if (!f.init.empty()) {
    train::MlpFile start = train::load_mlp(f.init);
    ERD_CHECK(start.models.size() == 1, ErrorKind::kInvalidArgument, "--init ", f.init,
              ": an ensemble of ", start.models.size(), " models; give one member's file");
    const std::string names =
        given_among(f, train::changed_flags(train::kept_flags(start.model().config(), mc)));
    ERD_CHECK(names.empty(), ErrorKind::kInvalidArgument, "--init ", f.init,
              ": the model configuration is the file's, and ", names, " differ from it");
    ERD_CHECK(start.norm.used == norm.used, ErrorKind::kInvalidArgument, "--init ", f.init,
              ": its predicted dims differ from this data set's");
    model = std::move(start.models.front());
    mc = model->config();
  } else {
    model = std::make_unique<models::MotionMlp>(mc);
    Rng init = Rng(f.seed).split("init");
    model->init(init);
  }
  train::MlpTrainer trainer(*model, train::mlp_streams(run_data.data, norm, mc), tc);
  if (resumed) trainer.restore(resumed->iteration, std::move(resumed->adam));
  if (!quiet) {
    print_start("mlp", model->params().size(), run_data, trainer.windows(),
                train::mlp_window_frames(mc, tc), tc.batch, tc.iterations, "",
                resumed ? std::optional<long long>(trainer.iteration()) : std::nullopt);
  }
  train::RunOptions options = run_options(f, run_data, resumed.has_value(), tc.iterations, quiet);
  options.progress = train::ProgressStyle::kBar;
  MlpRun run(f, run_data, norm, *model, trainer);
  train::run_training(run, options, progress);
  return 0;
}

}  // namespace erd::cli
