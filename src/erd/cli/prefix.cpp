#include "erd/cli/prefix.h"

#include <cmath>

#include "erd/core/error.h"
#include "erd/core/progress.h"
#include "erd/data/expmap_reader.h"
#include "erd/data/h36m.h"
#include "erd/eval/protocol.h"
#include "erd/kinematics/skeleton.h"

namespace erd::cli {

void add_prefix_flags(CLI::App& cmd, PrefixFlags& f) {
  add_data_flags(cmd, f.data);
  cmd.add_option("--input", f.input,
                 "Exp-map text file (.txt or .txt.zst, 99 values a line) to continue");
  cmd.add_option("--input-fps", f.input_fps, "Frame rate of --input (a multiple of 25)")
      ->capture_default_str();
  cmd.add_option("--action", f.action, "Without --input: the subject-5 test action")
      ->capture_default_str();
  cmd.add_option("--window", f.window, "Without --input: the test window, 0..7")
      ->check(CLI::Range(0, 7))
      ->capture_default_str();
  cmd.add_option("--observe", f.observe, "Observed frames (25 fps) before the prediction")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
}

Prefix load_prefix(const PrefixFlags& f, Index future_frames) {
  if (f.input) {
    const long step = std::lround(f.input_fps / 25.0);
    ERD_CHECK(step >= 1 && std::abs(f.input_fps - 25.0 * static_cast<double>(step)) < 1e-9,
              ErrorKind::kInvalidArgument, "--input-fps: ", f.input_fps,
              " is not a multiple of 25");
    const Frames raw = data::read_expmap_file(*f.input, kinematics::kH36mDims);
    const data::Motion m =
        data::subsample({raw, f.input_fps, &kinematics::h36m_skeleton(), *f.input}, step);
    ERD_CHECK(m.frames.rows() >= f.observe, ErrorKind::kInvalidArgument, *f.input, ": ",
              m.frames.rows(), " frames at 25 fps, fewer than --observe ", f.observe);
    return {m.frames.slice_rows(m.frames.rows() - f.observe, f.observe), std::nullopt,
            "the last " + std::to_string(f.observe) + " frames of " + *f.input};
  }
  const data::H36mDataset dataset(data::resolve_data_dir(f.data.data));
  NullProgress quiet;
  const eval::TestSet test = eval::load_test_set(dataset, data::parse_actions(f.action), quiet);
  const eval::TestAction& a = test.actions.at(0);
  ERD_CHECK(a.testable(), ErrorKind::kNotFound, "--action ", f.action, ": not testable, missing ",
            a.missing.front());
  const data::TestWindow& w = a.windows.at(static_cast<std::size_t>(f.window));
  const Frames& seq = a.sequences[static_cast<std::size_t>(w.subaction - 1)];
  const Index end = w.start + data::kObservedFrames;
  ERD_CHECK(f.observe <= end, ErrorKind::kInvalidArgument, "--observe ", f.observe,
            " reaches before the sequence");
  const Index truth = std::min<Index>(future_frames, seq.rows() - end);
  return {seq.slice_rows(end - f.observe, f.observe), seq.slice_rows(end, truth),
          "S5/" + f.action + "_" + std::to_string(w.subaction) + " test window " +
              std::to_string(f.window) + " (frames " + std::to_string(end - f.observe) + ".." +
              std::to_string(end - 1) + " at 25 fps)"};
}

}  // namespace erd::cli
