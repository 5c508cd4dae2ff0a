// File: cli/train_runs.h
//
// The runners of `erd train` (cli/cmd_train.h), one per model family, and what they share.
// A runner turns the flags into the library's configurations and data (the networks' loop
// is train/run_loop.h) and checks a resumed run or a fine-tune against the file it continues,
// naming the flags that differ from it: which flags were given is the CLI's to know.
#pragma once

#include <charconv>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "erd/cli/cmd_train.h"
#include "erd/core/error.h"
#include "erd/train/provenance.h"

namespace erd::cli {

// Each takes the flags as run_train has resolved (TrainFlags::validation) and checked them.
int run_network_train(const TrainFlags& f, bool quiet);  // erd, erd-gmm, lstm3lr
int run_mlp_train(const TrainFlags& f, bool quiet);
int run_crbm_train(const TrainFlags& f, bool quiet);
int run_gpdm_train(const TrainFlags& f, bool quiet);

template <typename T>
T parse_number(const std::string& s, const std::string& flag) {
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  ERD_CHECK(ec == std::errc() && end == s.data() + s.size(), ErrorKind::kInvalidArgument, flag,
            ": \"", s, "\" is not a number");
  return v;
}
// "1500:0.1,4500:0.1" -> (iteration, value) pairs.
std::vector<std::pair<long long, double>> parse_schedule(const std::string& list,
                                                         const std::string& flag);

// Whether `flag`, a recipe flag, was given on the command line.
bool given(const TrainFlags& f, std::string_view flag);
// The flags of `changed` that this command was given, comma-separated ("" if none).
std::string given_among(const TrainFlags& f, const std::vector<std::string>& changed);
// A resumed run continues the recipe saved in its checkpoint, so that it is the run it
// continues: a recipe flag of this command that disagrees with it is a usage error, never
// silently ignored. `changed` lists the flags whose values differ from the saved ones
// (train::changed_flags).
void check_resumed_recipe(const TrainFlags& f, const std::vector<std::string>& changed);

// --actions, or the model's default.
std::string training_actions(const TrainFlags& f);
// What the run's model files record of it (train/provenance.h); `fps` of its data.
train::RunProvenance run_provenance(const TrainFlags& f, double fps);

// --out, by default runs/<model>.
std::filesystem::path run_folder(const TrainFlags& f);
// The run folder's checkpoint.safetensors, which a new run may not overwrite and, where
// `resume_needs_it`, a resumed run must find.
std::filesystem::path run_checkpoint(const TrainFlags& f, bool resume_needs_it);

}  // namespace erd::cli
