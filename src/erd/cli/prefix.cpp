#include "erd/cli/prefix.h"

#include <cmath>

#include "erd/core/error.h"
#include "erd/core/progress.h"
#include "erd/data/expmap_reader.h"
#include "erd/data/h36m.h"
#include "erd/eval/protocol.h"
#include "erd/io/bvh.h"
#include "erd/io/bvh_motion.h"
#include "erd/io/json.h"
#include "erd/io/safetensors.h"
#include "erd/kinematics/skeleton.h"

namespace erd::cli {

void add_prefix_flags(CLI::App& cmd, PrefixFlags& f) {
  add_data_flags(cmd, f.data);
  cmd.add_option("--input", f.input,
                 "Motion to continue: exp-map text (.txt or .txt.zst, 99 values a line) or BVH "
                 "of the skeleton the model was trained on (resampled to the model's rate)");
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

double model_fps(const std::string& model) {
  if (!model.ends_with(".safetensors")) return 25.0;
  const auto prov = io::read_safetensors(model).meta("erd.provenance");
  if (!prov || prov->empty()) return 25.0;
  const io::JsonValue v = io::parse_json(*prov, model + " (erd.provenance)");
  const io::JsonValue* fps = v.find("fps");
  return fps != nullptr && fps->is_number() && fps->as_double() > 0 ? fps->as_double() : 25.0;
}

Prefix load_prefix(const PrefixFlags& f, Index future_frames, double fps) {
  if (f.input && (f.input->ends_with(".bvh") || f.input->ends_with(".BVH"))) {
    io::BvhMotion m = io::bvh_to_motion(io::read_bvh(*f.input), {fps, 1.0});
    ERD_CHECK(m.frames.rows() >= f.observe, ErrorKind::kInvalidArgument, *f.input, ": ",
              m.frames.rows(), " frames at ", fps, " fps, fewer than --observe ", f.observe);
    Prefix p{m.frames.slice_rows(m.frames.rows() - f.observe, f.observe), std::nullopt,
             "the last " + std::to_string(f.observe) + " frames of " + *f.input, std::nullopt, fps};
    p.skeleton.emplace(std::move(m.skeleton));
    return p;
  }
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
            "the last " + std::to_string(f.observe) + " frames of " + *f.input, std::nullopt, 25.0};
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
              std::to_string(end - 1) + " at 25 fps)",
          std::nullopt, 25.0};
}

}  // namespace erd::cli
