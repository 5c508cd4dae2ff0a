#include "erd/cli/cmd_video_eval.h"

#include <iostream>

#include "erd/cli/progress.h"
#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/data/h36m.h"
#include "erd/eval/pck.h"
#include "erd/io/atomic_file.h"
#include "erd/io/table.h"
#include "erd/train/pose_training.h"
#include "erd/video/targets.h"

namespace erd::cli {
namespace {

// Joint groups of the paper's figures, as slots of video::kVideoJoints.
struct Group {
  const char* name;
  std::vector<Index> slots;
};
const std::vector<Group>& groups() {
  static const std::vector<Group> g = {{"all", {}},         {"head", {0}},      {"shoulders", {2, 3}},
                                       {"elbows", {4, 5}},  {"wrists", {6, 7}}, {"hips", {8, 9}},
                                       {"knees", {10, 11}}, {"ankles", {12, 13}}};
  return g;
}

}  // namespace

CLI::App* add_video_eval(CLI::App& app, VideoEvalFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-eval", "PCK curves of the video labelling task on subject 5's rendered crops");
  add_data_flags(*cmd, f.data);
  cmd->add_option("--model", f.model, "A per-frame detector of erd video-train (else the Oracle only)");
  cmd->add_option("--actions", f.actions, "Test actions, or all")->capture_default_str();
  cmd->add_option("--every", f.every, "25 fps frames between scored frames")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--seed", f.seed, "Seed of the looks, rooms and noise of the test crops")
      ->capture_default_str();
  cmd->add_option("--batch", f.batch, "Crops per forward pass")->check(CLI::PositiveNumber)->capture_default_str();
  cmd->add_option("--results", f.results, "Write NAME.md and NAME.csv into this folder");
  cmd->add_option("--name", f.name, "File stem for --results")->capture_default_str();
  return cmd;
}

int run_video_eval(const VideoEvalFlags& f, bool quiet) {
  const auto data_dir = data::resolve_data_dir(f.data.data);
  const data::H36mDataset dataset(data_dir);
  StderrProgress progress(quiet);
  const train::VideoData test(dataset, {data::kTestSubject}, data::parse_actions(f.actions), f.seed,
                              progress);
  std::optional<train::PoseFile> pf;
  if (!f.model.empty()) pf = train::load_pose_model(f.model);
  struct Item {
    Index sequence, frame;
    int camera;
  };
  std::vector<Item> items;
  for (Index s = 0; s < test.sequences(); ++s)
    for (int c = 1; c <= 4; ++c)
      for (Index t = 0; t < test.frames(s); t += f.every) items.push_back({s, t, c});
  eval::PckAccumulator model_acc, oracle_acc;
  const Index S = pf ? pf->model->fine().config().input : 128, K = video::kVideoJointCount;
  const Index G = pf ? pf->model->grid() : 12;
  std::vector<float> fine(static_cast<std::size_t>(f.batch * 3 * S * S)), coarse(fine.size() / 4);
  std::vector<train::VideoSample> samples(static_cast<std::size_t>(f.batch));
  progress.begin("scoring crops", static_cast<Index>(items.size()));
  for (std::size_t first = 0; first < items.size(); first += static_cast<std::size_t>(f.batch)) {
    const Index n = std::min<Index>(f.batch, static_cast<Index>(items.size() - first));
    core::parallel_for(n, [&](Index b) {
      const Item& it = items[first + static_cast<std::size_t>(b)];
      samples[static_cast<std::size_t>(b)] =
          test.render(it.sequence, it.camera, it.frame, {S, 0.0, G}, pf ? fine.data() + b * 3 * S * S : nullptr,
                      pf ? coarse.data() + b * 3 * (S / 2) * (S / 2) : nullptr, nullptr);
    });
    const float* maps = pf ? pf->model->forward(fine.data(), coarse.data(), n) : nullptr;
    for (Index b = 0; b < n; ++b) {
      const train::VideoSample& s = samples[static_cast<std::size_t>(b)];
      for (Index k = 0; k < K; ++k) {
        const Eigen::Vector2d truth = s.joints[static_cast<std::size_t>(k)];
        oracle_acc.add(k, video::cell_centre(truth, s.box, G), truth, s.normaliser);
        if (maps != nullptr)
          model_acc.add(k, video::map_argmax(maps + (b * K + k) * G * G, G, s.box), truth, s.normaliser);
      }
    }
    progress.advance(static_cast<Index>(first) + n);
  }
  progress.end();

  const std::vector<double> radii = eval::pck_radii();
  const std::vector<std::pair<std::string, const eval::PckAccumulator*>> methods =
      pf ? std::vector<std::pair<std::string, const eval::PckAccumulator*>>{{"PF", &model_acc},
                                                                           {"Oracle", &oracle_acc}}
         : std::vector<std::pair<std::string, const eval::PckAccumulator*>>{{"Oracle", &oracle_acc}};
  io::Table md{{"method", "joints", "PCK@0.1", "PCK@0.2", "PCK@0.3"}, {}};
  io::Table csv{{"method", "joints", "radius", "pck"}, {}};
  for (const auto& [name, acc] : methods) {
    for (const Group& g : groups()) {
      const std::vector<double> c = acc->curve(radii, g.slots);
      md.rows.push_back({name, g.name, io::format_fixed(100 * c[10], 1), io::format_fixed(100 * c[20], 1),
                         io::format_fixed(100 * c[30], 1)});
      for (std::size_t r = 0; r < radii.size(); ++r)
        csv.rows.push_back({name, g.name, io::format_fixed(radii[r], 2), io::format_fixed(c[r], 5)});
    }
  }
  std::string text = "# Video labelling: PCK on subject 5 (rendered crops)\n\n";
  text += std::to_string(items.size()) + " crops (" + std::to_string(test.sequences()) +
          " sequences, 4 cameras, every " + std::to_string(f.every) +
          " frames at 25 fps, seed " + std::to_string(f.seed) +
          "); radius normalised by the left-hip to right-shoulder distance; the predicted location "
          "is the centre of the highest cell of the 12 x 12 map; the Oracle scores the true cell's "
          "centre (the grid's bound).\n\n" +
          io::to_markdown(md);
  std::cout << text;
  if (f.results) {
    const std::filesystem::path dir(*f.results);
    std::string header;
    for (const auto& line : provenance(data_dir.string())) header += "<!-- " + line + " -->\n";
    io::write_file_atomic(dir / (f.name + ".md"), header + "\n" + text);
    std::string csv_header;
    for (const auto& line : provenance(data_dir.string())) csv_header += "# " + line + "\n";
    io::write_file_atomic(dir / (f.name + ".csv"), csv_header + io::to_csv(csv));
    if (!quiet) std::cerr << "wrote " << (dir / f.name).string() << ".{md,csv}\n";
  }
  return 0;
}

}  // namespace erd::cli
