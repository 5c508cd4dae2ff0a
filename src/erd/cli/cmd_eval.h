// File: cli/cmd_eval.h
//
// `erd eval`: models/baselines x actions x horizons on a Human3.6M test protocol (the
// standard 8 windows by default; --protocol w256|all, --metric euler|mpjpe; or the held-out
// tails of the training files, --holdout, the data erd train selects its best model on), the
// table to stdout (md, csv or json), optionally files under a results folder.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "erd/cli/data_flags.h"
#include "erd/zoo/predictors.h"

namespace erd::cli {

struct EvalFlags {
  DataFlags data;
  std::optional<std::string> store;  // a data set of erd dataset: its held-out streams
  int holdout = 0;  // > 0: the last `holdout` frames of the training files (erd train --holdout)
  int holdout_subject = 0;  // > 0: all files of this training subject (--holdout-subject)
  bool holds_out() const { return holdout > 0 || holdout_subject > 0; }
  std::string models = "zero-velocity";
  // Unset: all 15, except with --holdout/--holdout-subject, where it is the model files'
  // training actions (erd train's held-out score is over those).
  std::optional<std::string> actions;
  std::string horizons = "80,160,320,400,560,1000";
  std::string protocol = "srnn8";
  int stride = 10;
  std::string metric = "euler";
  std::string format = "md";
  int decimals = 2;
  std::optional<std::string> out;
  std::optional<std::string> results;
  std::string name = "eval";
  zoo::PredictorOptions predictor;
  int seeds = 1;
  std::vector<std::string> notes;
  std::string compare;     // published models printed per action beside every model
  bool per_joint = false;  // the Euler error split over the joints instead of the action table
};

CLI::App* add_eval(CLI::App& app, EvalFlags& flags);
int run_eval(const EvalFlags& flags, bool quiet);

}  // namespace erd::cli
