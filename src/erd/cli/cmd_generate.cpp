#include "erd/cli/cmd_generate.h"

#include <cmath>
#include <cstdio>
#include <iostream>

#include "erd/cli/cmd_predict.h"
#include "erd/core/error.h"
#include "erd/data/expmap_writer.h"
#include "erd/data/training_set.h"
#include "erd/eval/motion_stats.h"
#include "erd/io/atomic_file.h"
#include "erd/train/checkpoint.h"

namespace erd::cli {

CLI::App* add_generate(CLI::App& app, GenerateFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "generate", "Synthesise long motion from a prefix; report freezing and drift");
  add_model_flags(*cmd, f.model, f.sample, f.seed);
  add_prefix_flags(*cmd, f.prefix);
  cmd->add_option("--seconds", f.seconds, "Length of the synthesis")
      ->check(CLI::Range(0.08, 600.0))
      ->capture_default_str();
  cmd->add_option("--out", f.out, "Output file, or - for stdout")->capture_default_str();
  return cmd;
}

int run_generate(const GenerateFlags& f, bool quiet) {
  const double fps = model_fps(f.model);
  const Index frames = std::lround(f.seconds * fps);
  const Prefix prefix = load_prefix(f.prefix, frames, fps);
  const Frames motion = continue_and_write(f.model, prefix, frames, f.sample, f.seed, f.out, f.prefix.data);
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
