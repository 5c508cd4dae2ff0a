#include "erd/cli/cmd_video_eval.h"

#include <iostream>

#include "erd/baselines/viterbi.h"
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
  cmd->add_option("--task", f.task, "label (the frame seen) or forecast (400 ms ahead)")
      ->check(CLI::IsMember({"label", "forecast"}))
      ->capture_default_str();
  cmd->add_option("--model", f.model, "A per-frame detector of erd video-train (else the Oracle only)");
  cmd->add_option("--actions", f.actions, "Test actions, or all")->capture_default_str();
  cmd->add_option("--subject", f.subject,
                  "Subject scored: 5 for results; a training subject to tune --viterbi-lambda")
      ->capture_default_str();
  cmd->add_option("--clip", f.clip, "Consecutive 25 fps frames per clip")
      ->check(CLI::Range(1LL, 10000LL))
      ->capture_default_str();
  cmd->add_option("--clip-every", f.clip_every, "25 fps frames between clip starts")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--viterbi-lambda", f.viterbi_lambda,
                  "VITERBI's weight of the distance between consecutive cells (per cell)")
      ->check(CLI::NonNegativeNumber)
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
  const train::VideoData test(dataset, {f.subject}, data::parse_actions(f.actions), f.seed, progress);
  std::optional<train::PoseFile> pf;
  if (!f.model.empty()) pf = train::load_pose_model(f.model);
  const bool forecast = f.task == "forecast";
  constexpr Index kAhead = 10;  // 400 ms at 25 fps
  struct Clip {
    Index sequence, start;
    int camera;
  };
  std::vector<Clip> clips;
  for (Index s = 0; s < test.sequences(); ++s)
    for (int c = 1; c <= 4; ++c)
      for (Index t = forecast ? 1 : 0; t + f.clip + (forecast ? kAhead : 0) <= test.frames(s);
           t += f.clip_every)
        clips.push_back({s, t, c});
  ERD_CHECK(!clips.empty(), ErrorKind::kInvalidArgument, "video-eval: no sequence holds a clip of ",
            f.clip, " frames");
  eval::PckAccumulator model_acc, viterbi_acc, oracle_acc, nm_exact_acc, cv_exact_acc;
  const Index S = pf ? pf->model->fine().config().input : 128, K = video::kVideoJointCount;
  const Index G = pf ? pf->model->grid() : 12, L = f.clip, GG = G * G;
  std::vector<float> fine(static_cast<std::size_t>(L * 3 * S * S)), coarse(fine.size() / 4);
  std::vector<float> clip_maps(static_cast<std::size_t>(L * K * GG)), joint_maps(static_cast<std::size_t>(L * GG));
  std::vector<train::VideoSample> samples(static_cast<std::size_t>(L));
  progress.begin("scoring clips", static_cast<Index>(clips.size()));
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const Clip& clip = clips[i];
    core::parallel_for(L, [&](Index b) {
      samples[static_cast<std::size_t>(b)] =
          test.render(clip.sequence, clip.camera, clip.start + b, {S, 0.0, G},
                      pf ? fine.data() + b * 3 * S * S : nullptr,
                      pf ? coarse.data() + b * 3 * (S / 2) * (S / 2) : nullptr, nullptr);
    });
    if (pf) {
      for (Index first = 0; first < L; first += f.batch) {
        const Index n = std::min<Index>(f.batch, L - first);
        const float* maps = pf->model->forward(fine.data() + first * 3 * S * S,
                                               coarse.data() + first * 3 * (S / 2) * (S / 2), n);
        std::copy_n(maps, n * K * GG, clip_maps.begin() + first * K * GG);
      }
    }
    if (forecast) {
      // Scored at t + 10 on the grid of the box at t; the truth's geometry only.
      for (Index t = 0; t < L; ++t) {
        const train::VideoSample& now = samples[static_cast<std::size_t>(t)];
        const train::VideoSample before =
            test.render(clip.sequence, clip.camera, clip.start + t - 1, {S, 0.0, G}, nullptr, nullptr, nullptr);
        const train::VideoSample ahead =
            test.render(clip.sequence, clip.camera, clip.start + t + kAhead, {S, 0.0, G}, nullptr, nullptr, nullptr);
        for (Index k = 0; k < K; ++k) {
          const auto kk = static_cast<std::size_t>(k);
          const Eigen::Vector2d truth = ahead.joints[kk];
          oracle_acc.add(k, video::cell_centre(truth, now.box, G), truth, ahead.normaliser);
          nm_exact_acc.add(k, now.joints[kk], truth, ahead.normaliser);
          cv_exact_acc.add(k, now.joints[kk] + static_cast<double>(kAhead) * (now.joints[kk] - before.joints[kk]),
                           truth, ahead.normaliser);
          if (pf)
            model_acc.add(k, video::map_argmax(clip_maps.data() + (t * K + k) * GG, G, now.box), truth,
                          ahead.normaliser);
        }
      }
      progress.advance(static_cast<Index>(i + 1));
      continue;
    }
    for (Index k = 0; k < K; ++k) {
      std::vector<Index> path;
      if (pf) {
        for (Index t = 0; t < L; ++t)
          std::copy_n(clip_maps.begin() + (t * K + k) * GG, GG, joint_maps.begin() + t * GG);
        path = baselines::viterbi_cells(joint_maps.data(), L, G, f.viterbi_lambda);
      }
      for (Index t = 0; t < L; ++t) {
        const train::VideoSample& s = samples[static_cast<std::size_t>(t)];
        const Eigen::Vector2d truth = s.joints[static_cast<std::size_t>(k)];
        oracle_acc.add(k, video::cell_centre(truth, s.box, G), truth, s.normaliser);
        if (!pf) continue;
        model_acc.add(k, video::map_argmax(joint_maps.data() + t * GG, G, s.box), truth, s.normaliser);
        // The chosen cell as a one-hot map, decoded like the detector's.
        std::vector<float> onehot(static_cast<std::size_t>(GG), 0.0f);
        onehot[static_cast<std::size_t>(path[static_cast<std::size_t>(t)])] = 1.0f;
        viterbi_acc.add(k, video::map_argmax(onehot.data(), G, s.box), truth, s.normaliser);
      }
    }
    progress.advance(static_cast<Index>(i + 1));
  }
  progress.end();
  const Index crops = static_cast<Index>(clips.size()) * L;

  const std::vector<double> radii = eval::pck_radii();
  std::vector<std::pair<std::string, const eval::PckAccumulator*>> methods;
  if (forecast) {
    if (pf) methods.push_back({"NM", &model_acc});
    methods.push_back({"NM-exact", &nm_exact_acc});
    methods.push_back({"CV-exact", &cv_exact_acc});
  } else if (pf) {
    methods.push_back({"PF", &model_acc});
    methods.push_back({"VITERBI", &viterbi_acc});
  }
  methods.push_back({"Oracle", &oracle_acc});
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
  std::string text = std::string(forecast ? "# Video forecasting (400 ms)" : "# Video labelling") +
                     ": PCK on subject " + std::to_string(f.subject) + " (rendered crops)\n\n";
  text += std::to_string(crops) + " crops (" + std::to_string(test.sequences()) +
          " sequences x 4 cameras, clips of " + std::to_string(L) + " frames at 25 fps every " +
          std::to_string(f.clip_every) + " frames, seed " + std::to_string(f.seed) +
          (forecast ? std::string("; scored 10 frames (400 ms) after each frame, on the grid of the box of the frame seen")
                    : "; VITERBI lambda " + io::format_fixed(f.viterbi_lambda, 3) + " per cell over each clip") +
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
