#include "erd/cli/cmd_video_eval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <iostream>

#include "erd/baselines/optical_flow.h"
#include "erd/baselines/viterbi.h"
#include "erd/cli/cmd_video.h"
#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/core/parallel.h"
#include "erd/data/h36m.h"
#include "erd/eval/pck.h"
#include "erd/eval/video_scores.h"
#include "erd/io/atomic_file.h"
#include "erd/io/image.h"
#include "erd/io/table.h"
#include "erd/render/draw.h"
#include "erd/render/font.h"
#include "erd/train/pose_training.h"
#include "erd/train/video_erd_training.h"
#include "erd/video/targets.h"

namespace erd::cli {
namespace {

constexpr Index kBootstrapDraws = 2000;

// Figure 5's counts: the outcome of limb joint `slot` of `predicted` against the truth of the
// frame scored (eval/video_scores.h).
eval::LimbOutcome outcome(const std::vector<Eigen::Vector2d>& predicted,
                          const train::VideoSample& s, Index slot) {
  const auto k = static_cast<std::size_t>(slot);
  return eval::limb_outcome(predicted[k], s.joints[k],
                            s.joints[static_cast<std::size_t>(eval::left_right_partner(slot))],
                            s.normaliser);
}
bool correct(const std::vector<Eigen::Vector2d>& predicted, const train::VideoSample& s,
             Index slot) {
  return eval::left_right_partner(slot) >= 0
             ? outcome(predicted, s, slot) == eval::LimbOutcome::kCorrect
             : false;
}
bool confused(const std::vector<Eigen::Vector2d>& predicted, const train::VideoSample& s,
              Index slot) {
  return eval::left_right_partner(slot) >= 0 &&
         outcome(predicted, s, slot) == eval::LimbOutcome::kConfused;
}
// How often one event happens among the limb joints scored.
struct Tally {
  Index hits = 0, limb_joints = 0;
  void add(bool hit) {
    hits += hit ? 1 : 0;
    ++limb_joints;
  }
};

// Figure 5's panels: a crop (planes in [-0.5, 0.5]) enlarged 2x with joints drawn as a stick
// figure, left limbs blue and right limbs orange, so that a left/right confusion shows as
// crossed colours.
io::Image stick_panel(const float* planes, Index S, const video::PersonBox& box,
                      const std::vector<Eigen::Vector2d>& joints, const std::string& label) {
  constexpr Index kZoom = 2;
  io::Image img(S * kZoom, S * kZoom);
  for (Index y = 0; y < S * kZoom; ++y)
    for (Index x = 0; x < S * kZoom; ++x) {
      const Index i = (y / kZoom) * S + x / kZoom;
      const auto channel = [&](Index c) {
        return static_cast<std::uint8_t>(
            std::clamp(std::lround((planes[c * S * S + i] + 0.5) * 255.0), 0L, 255L));
      };
      img.at(x, y) = {channel(0), channel(1), channel(2)};
    }
  const video::PersonBox window = video::crop_of(box);
  const auto at = [&](Index slot) {
    return Eigen::Vector2d(
        (joints[static_cast<std::size_t>(slot)] - Eigen::Vector2d(window.x0, window.y0)) *
        static_cast<double>(S * kZoom) / window.side);
  };
  const auto colour = [](Index slot) -> io::Rgb {
    return slot < 2        ? io::Rgb{255, 255, 255}
           : slot % 2 == 0 ? io::Rgb{40, 110, 255}
                           : io::Rgb{255, 140, 0};
  };
  static constexpr std::array<std::array<Index, 2>, 13> kBones = {{{0, 1},
                                                                   {1, 2},
                                                                   {1, 3},
                                                                   {2, 4},
                                                                   {3, 5},
                                                                   {4, 6},
                                                                   {5, 7},
                                                                   {1, 8},
                                                                   {1, 9},
                                                                   {8, 10},
                                                                   {9, 11},
                                                                   {10, 12},
                                                                   {11, 13}}};
  for (const auto& [a, b] : kBones) {
    const Eigen::Vector2d p = at(a), q = at(b);
    render::draw_line(img, p.x(), p.y(), q.x(), q.y(), colour(b), 3);
  }
  for (Index k = 0; k < static_cast<Index>(joints.size()); ++k)
    render::draw_disc(img, at(k).x(), at(k).y(), 4, colour(k));
  render::draw_text(img, 6, 6, label, {255, 255, 255}, 2);
  return img;
}

}  // namespace

CLI::App* add_video_eval(CLI::App& app, VideoEvalFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "video-eval", "PCK curves of the video labelling task on subject 5's rendered crops");
  add_data_flags(*cmd, f.data);
  cmd->add_option("--task", f.task, "label (the frame seen) or forecast (400 ms ahead)")
      ->check(CLI::IsMember({"label", "forecast"}))
      ->capture_default_str();
  cmd->add_option("--model", f.model,
                  "A per-frame detector of erd video-train (else the Oracle only)");
  cmd->add_option("--erd", f.erd,
                  "Video ERDs of erd video-train, comma-separated (labellers, or forecasters with "
                  "--task forecast)");
  cmd->add_option("--erd-names", f.erd_names,
                  "Their method names, comma-separated (default ERD, ERD-2, ...)");
  cmd->add_option("--confusions", f.confusions,
                  "With --model and --erd: a PNG of frames where the (first) ERD fixes the PF's "
                  "left/right confusions");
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
  cmd->add_option("--batch", f.batch, "Crops per forward pass")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--results", f.results, "Write NAME.md and NAME.csv into this folder");
  cmd->add_option("--name", f.name, "File stem for --results")->capture_default_str();
  add_render_options(*cmd, f.render);
  return cmd;
}

int run_video_eval(const VideoEvalFlags& f, bool quiet) {
  const auto data_dir = data::resolve_data_dir(f.data.data);
  const data::H36mDataset dataset(data_dir);
  StderrProgress progress(quiet);
  const train::VideoData test(dataset, {f.subject}, data::parse_actions(f.actions), f.seed,
                              progress, f.render);
  const bool forecast = f.task == "forecast";
  constexpr Index kAhead = 10;  // 400 ms at 25 fps
  std::optional<train::PoseFile> pf;
  if (!f.model.empty()) pf = train::load_pose_model(f.model);
  // Each ERD with its maps, detections and scores.
  struct ErdRun {
    std::string name, path;
    train::VideoErdFile file;
    std::vector<float> maps;
    std::vector<Eigen::Vector2d> at;
    eval::MethodScore score;
    eval::LeftRightCounts left_right;
    Tally fixes, adds;
  };
  std::vector<ErdRun> erds;
  const std::vector<std::string> erd_paths = split_commas(f.erd),
                                 erd_names = split_commas(f.erd_names);
  ERD_CHECK(erd_names.empty() || erd_names.size() == erd_paths.size(), ErrorKind::kInvalidArgument,
            "--erd-names: ", erd_names.size(), " names for ", erd_paths.size(), " --erd files");
  for (std::size_t e = 0; e < erd_paths.size(); ++e) {
    ErdRun run;
    run.path = erd_paths[e];
    run.name = !erd_names.empty() ? erd_names[e] : e == 0 ? "ERD" : "ERD-" + std::to_string(e + 1);
    run.file = train::load_video_erd(run.path);
    ERD_CHECK(run.file.ahead == (forecast ? kAhead : 0), ErrorKind::kInvalidArgument, run.path,
              " predicts ", run.file.ahead, " frames ahead; --task ", f.task, " needs a ",
              forecast ? "forecaster (10)" : "labeller (0)");
    erds.push_back(std::move(run));
  }
  const bool erd = !erds.empty();
  const models::VideoErd* first_erd = erd ? erds.front().file.model.get() : nullptr;
  const Index S = pf ? pf->model->fine().config().input : erd ? first_erd->config().input : 128;
  const Index G = pf ? pf->model->grid() : erd ? first_erd->grid() : 12;
  for (const ErdRun& r : erds)
    ERD_CHECK(r.file.model->config().input == S && r.file.model->grid() == G,
              ErrorKind::kInvalidArgument, r.path, " reads ", r.file.model->config().input,
              " px crops, not ", S, " px as the others");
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
  eval::MethodScore pf_acc, viterbi_acc, oracle_acc, nm_exact_acc, cv_exact_acc, of_acc,
      of_continuous_acc, of_exact_acc;
  eval::LeftRightCounts pf_confused, viterbi_confused;
  const Index K = video::kVideoJointCount, L = f.clip, GG = G * G;
  const bool images = pf || erd;
  std::vector<float> fine(images ? static_cast<std::size_t>(L * 3 * S * S) : 0),
      coarse(fine.size() / 4);
  std::vector<float> pf_maps(static_cast<std::size_t>(L * K * GG));
  for (ErdRun& r : erds) {
    r.maps.resize(pf_maps.size());
    r.at.resize(static_cast<std::size_t>(K));
  }
  std::vector<float> joint_maps(static_cast<std::size_t>(L * GG));
  std::vector<train::VideoSample> samples(static_cast<std::size_t>(L));
  std::vector<Eigen::Vector2d> pf_at(static_cast<std::size_t>(K)), viterbi_at(pf_at);
  std::vector<std::vector<Index>> paths(static_cast<std::size_t>(K));
  std::vector<Eigen::Vector2d> of_at(static_cast<std::size_t>(L * K)), of_exact_at(of_at.size());
  std::vector<io::Image> examples;  // Figure 5
  std::vector<std::size_t> example_clips;
  progress.begin("scoring clips", static_cast<Index>(clips.size()));
  for (std::size_t i = 0; i < clips.size(); ++i) {
    const Clip& clip = clips[i];
    // Each clip is one unit of the paired bootstrap.
    for (eval::MethodScore* m : {&pf_acc, &viterbi_acc, &oracle_acc, &nm_exact_acc, &cv_exact_acc,
                                 &of_acc, &of_continuous_acc, &of_exact_acc})
      m->next_clip();
    for (ErdRun& r : erds) r.score.next_clip();
    core::parallel_for(L, [&](Index b) {
      samples[static_cast<std::size_t>(b)] =
          test.render(clip.sequence, clip.camera, clip.start + b, {S, 0.0, G},
                      images ? fine.data() + b * 3 * S * S : nullptr,
                      images ? coarse.data() + b * 3 * (S / 2) * (S / 2) : nullptr, nullptr);
    });
    if (pf) {
      for (Index first = 0; first < L; first += f.batch) {
        const Index n = std::min<Index>(f.batch, L - first);
        const float* maps = pf->model->forward(fine.data() + first * 3 * S * S,
                                               coarse.data() + first * 3 * (S / 2) * (S / 2), n);
        std::copy_n(maps, n * K * GG, pf_maps.begin() + first * K * GG);
      }
    }
    // The ERD reads the clip causally from its first frame (state reset per clip, B = 1).
    for (ErdRun& r : erds)
      std::copy_n(r.file.model->forward(fine.data(), coarse.data(), L, 1), L * K * GG,
                  r.maps.begin());
    if (pf && forecast) {
      // OF (docs/spec/video.md 7.2): the flow at the PF's detection between frame t and frame t - 1
      // rendered in t's window, extrapolated 10 frames; and the same with the exact motion of
      // the joint (the oracle-flow check, which separates flow errors from the constant-velocity
      // model's).
      core::parallel_for(L, [&](Index t) {
        const train::VideoSample& now = samples[static_cast<std::size_t>(t)];
        std::vector<float> before(static_cast<std::size_t>(3 * S * S));
        train::RenderSpec spec{S, 0.0, G};
        spec.box = now.box;
        const train::VideoSample prev = test.render(clip.sequence, clip.camera, clip.start + t - 1,
                                                    spec, before.data(), nullptr, nullptr);
        const baselines::FlowField flow(fine.data() + t * 3 * S * S, before.data(), S);
        const video::PersonBox window = video::crop_of(now.box);
        const double scale = static_cast<double>(S) / window.side;  // crop px per image px
        for (Index k = 0; k < K; ++k) {
          const auto kk = static_cast<std::size_t>(k), at = static_cast<std::size_t>(t * K + k);
          const Eigen::Vector2d x =
              video::map_argmax(pf_maps.data() + (t * K + k) * GG, G, now.box);
          const Eigen::Vector2d v =
              flow.velocity_at((x - Eigen::Vector2d(window.x0, window.y0)) * scale) / scale;
          of_at[at] = x + static_cast<double>(kAhead) * v;
          of_exact_at[at] = x + static_cast<double>(kAhead) * (now.joints[kk] - prev.joints[kk]);
        }
      });
    }
    if (pf && !forecast) {
      for (Index k = 0; k < K; ++k) {
        for (Index t = 0; t < L; ++t)
          std::copy_n(pf_maps.begin() + (t * K + k) * GG, GG, joint_maps.begin() + t * GG);
        paths[static_cast<std::size_t>(k)] =
            baselines::viterbi_cells(joint_maps.data(), L, G, f.viterbi_lambda);
      }
    }
    for (Index t = 0; t < L; ++t) {
      const train::VideoSample& now = samples[static_cast<std::size_t>(t)];
      // Forecasting scores frame t + 10 on the grid of the box at t.
      const train::VideoSample scored =
          forecast ? test.render(clip.sequence, clip.camera, clip.start + t + kAhead, {S, 0.0, G},
                                 nullptr, nullptr, nullptr)
                   : now;
      for (Index k = 0; k < K; ++k) {
        const auto kk = static_cast<std::size_t>(k);
        const Eigen::Vector2d truth = scored.joints[kk];
        oracle_acc.add(k, video::cell_centre(truth, now.box, G), truth, scored.normaliser);
        if (pf) pf_at[kk] = video::map_argmax(pf_maps.data() + (t * K + k) * GG, G, now.box);
        if (pf && !forecast)
          viterbi_at[kk] = video::cell_pixel(paths[kk][static_cast<std::size_t>(t)], G, now.box);
        for (ErdRun& r : erds)
          r.at[kk] = video::map_argmax(r.maps.data() + (t * K + k) * GG, G, now.box);
        if (pf) pf_acc.add(k, pf_at[kk], truth, scored.normaliser);
        if (pf && !forecast) viterbi_acc.add(k, viterbi_at[kk], truth, scored.normaliser);
        for (ErdRun& r : erds) r.score.add(k, r.at[kk], truth, scored.normaliser);
      }
      if (forecast) {
        const train::VideoSample before = test.render(
            clip.sequence, clip.camera, clip.start + t - 1, {S, 0.0, G}, nullptr, nullptr, nullptr);
        for (Index k = 0; k < K; ++k) {
          const auto kk = static_cast<std::size_t>(k);
          nm_exact_acc.add(k, now.joints[kk], scored.joints[kk], scored.normaliser);
          if (pf) {
            const Eigen::Vector2d of = of_at[static_cast<std::size_t>(t * K + k)];
            of_acc.add(k, video::cell_centre(of, now.box, G), scored.joints[kk], scored.normaliser);
            of_continuous_acc.add(k, of, scored.joints[kk], scored.normaliser);
            of_exact_acc.add(k, of_exact_at[static_cast<std::size_t>(t * K + k)], scored.joints[kk],
                             scored.normaliser);
          }
          cv_exact_acc.add(
              k,
              now.joints[kk] + static_cast<double>(kAhead) * (now.joints[kk] - before.joints[kk]),
              scored.joints[kk], scored.normaliser);
        }
      }
      Index fixed_here = 0;
      for (Index k = 0; k < K; ++k)
        fixed_here +=
            pf && erd && confused(pf_at, scored, k) && correct(erds.front().at, scored, k) ? 1 : 0;
      // One example per clip, of a frame where the ERD fixes at least two of the PF's confusions.
      if (!f.confusions.empty() && !forecast && fixed_here >= 2 && examples.size() < 6 &&
          (example_clips.empty() || example_clips.back() != i)) {
        const float* planes = fine.data() + t * 3 * S * S;
        io::Image row(3 * 2 * S, 2 * S);
        row.paste(stick_panel(planes, S, now.box, pf_at, "PF"), 0, 0);
        row.paste(stick_panel(planes, S, now.box, erds.front().at, erds.front().name), 2 * S, 0);
        row.paste(stick_panel(planes, S, now.box, scored.joints, "truth"), 4 * S, 0);
        examples.push_back(std::move(row));
        example_clips.push_back(i);
      }
      for (Index k = 0; k < K; ++k) {
        if (eval::left_right_partner(k) < 0) continue;  // the head and the neck have no other side
        if (pf) pf_confused.add(outcome(pf_at, scored, k));
        if (pf && !forecast) viterbi_confused.add(outcome(viterbi_at, scored, k));
        for (ErdRun& r : erds) {
          r.left_right.add(outcome(r.at, scored, k));
          if (!pf) continue;
          r.fixes.add(confused(pf_at, scored, k) && correct(r.at, scored, k));
          r.adds.add(confused(r.at, scored, k) && correct(pf_at, scored, k));
        }
      }
    }
    progress.advance(static_cast<Index>(i + 1));
  }
  progress.end();
  const Index crops = static_cast<Index>(clips.size()) * L;

  const std::vector<double> radii = eval::pck_radii();
  std::vector<std::pair<std::string, const eval::MethodScore*>> methods;
  if (forecast) {
    for (const ErdRun& r : erds) methods.push_back({r.name, &r.score});
    if (pf) {
      methods.push_back({"NM", &pf_acc});
      methods.push_back({"OF", &of_acc});
      methods.push_back({"OF-continuous", &of_continuous_acc});
      methods.push_back({"OF-exact-flow", &of_exact_acc});
    }
    methods.push_back({"NM-exact", &nm_exact_acc});
    methods.push_back({"CV-exact", &cv_exact_acc});
  } else {
    if (pf) methods.push_back({"PF", &pf_acc});
    if (pf) methods.push_back({"VITERBI", &viterbi_acc});
    for (const ErdRun& r : erds) methods.push_back({r.name, &r.score});
  }
  methods.push_back({"Oracle", &oracle_acc});
  io::Table md{{"method", "joints", "PCK@0.1", "PCK@0.2", "PCK@0.3"}, {}};
  io::Table csv{{"method", "joints", "radius", "pck"}, {}};
  for (const auto& [name, score] : methods) {
    for (const eval::JointGroup& g : eval::video_joint_groups()) {
      const std::vector<double> c = score->pck.curve(radii, g.slots);
      md.rows.push_back({name, g.name, io::format_fixed(100 * c[10], 1),
                         io::format_fixed(100 * c[20], 1), io::format_fixed(100 * c[30], 1)});
      for (std::size_t r = 0; r < radii.size(); ++r)
        csv.rows.push_back(
            {name, g.name, io::format_fixed(radii[r], 2), io::format_fixed(c[r], 5)});
    }
  }
  std::string text = std::string(forecast ? "# Video forecasting (400 ms)" : "# Video labelling") +
                     ": PCK on subject " + std::to_string(f.subject) + " (rendered crops)\n\n";
  text += std::to_string(crops) + " crops (" + std::to_string(test.sequences()) +
          " sequences x 4 cameras, clips of " + std::to_string(L) + " frames at 25 fps every " +
          std::to_string(f.clip_every) + " frames, seed " + std::to_string(f.seed) +
          (f.render.is_default() ? std::string() : ", rendering: " + f.render.describe()) +
          (forecast ? std::string("; scored 10 frames (400 ms) after each frame, on the grid of "
                                  "the box of the frame seen; "
                                  "OF: Farneback flow at the PF's detection from the frame before, "
                                  "times 10, snapped "
                                  "to the cell (OF) or not (OF-continuous); OF-exact-flow: the "
                                  "same with the joint's "
                                  "exact motion")
                    : "; VITERBI lambda " + io::format_fixed(f.viterbi_lambda, 3) +
                          " per cell over each clip") +
          "); radius normalised by the left-hip to right-shoulder distance; the predicted location "
          "is the centre of the highest cell of the 12 x 12 map; the Oracle scores the true cell's "
          "centre (the grid's bound).\n\n" +
          io::to_markdown(md);
  if (!forecast && pf) {
    // Figure 5 in numbers: how often each method puts a limb joint on the other side's limb,
    // and, of the limb joints it puts on a limb, how often on the wrong one.
    io::Table lr{{"method", "correct", "confused", "on neither limb", "confused, % of limb joints",
                  "confused / (correct + confused), %"},
                 {}};
    const auto row = [&](const std::string& name, const eval::LeftRightCounts& c) {
      lr.rows.push_back({name, std::to_string(c.correct), std::to_string(c.confused),
                         std::to_string(c.neither), io::format_fixed(100.0 * c.confused_share(), 2),
                         io::format_fixed(100.0 * c.conditional_rate(), 2)});
    };
    row("PF", pf_confused);
    row("VITERBI", viterbi_confused);
    for (const ErdRun& r : erds) row(r.name, r.left_right);
    io::Table changes{{"change against the PF", "limb joints", "%"}, {}};
    for (const ErdRun& r : erds) {
      for (const auto& [what, t] :
           {std::pair<std::string, const Tally*>{"PF confused, " + r.name + " right", &r.fixes},
            {r.name + " confused, PF right", &r.adds}}) {
        changes.rows.push_back(
            {what, std::to_string(t->hits),
             io::format_fixed(100.0 * static_cast<double>(t->hits) /
                                  static_cast<double>(std::max<Index>(1, t->limb_joints)),
                              2)});
      }
    }
    text +=
        "\nLeft/right confusions (Figure 5): a limb joint (shoulder, elbow, wrist, hip, knee, "
        "ankle) is "
        "correct within 0.2 of its own truth, confused within 0.2 of the other side's same joint "
        "and not "
        "of its own, else on neither limb; " +
        std::to_string(pf_confused.total()) +
        " limb joints scored. A method can lower the share of confused limb joints by landing on "
        "neither "
        "limb more often; the last column, the wrong side's share among the joints on a limb, it "
        "cannot.\n\n" +
        io::to_markdown(lr) + "\n" + io::to_markdown(changes);
  }
  // Every ERD against the baselines and against each other (its control), over all joints and the
  // lower limbs: the PCK@0.2 difference with a paired bootstrap over the clips.
  if (erd) {
    std::vector<std::pair<std::string, const eval::MethodScore*>> others;
    if (pf && !forecast) others = {{"PF", &pf_acc}, {"VITERBI", &viterbi_acc}};
    if (pf && forecast) others = {{"NM", &pf_acc}, {"OF", &of_acc}};
    io::Table diff{
        {"difference", "joints", "PCK@0.2 (points)", "95 % interval", "share of draws <= 0"}, {}};
    for (std::size_t e = 0; e < erds.size(); ++e) {
      std::vector<std::pair<std::string, const eval::MethodScore*>> against = others;
      for (std::size_t o = 0; o < erds.size(); ++o)
        if (o != e) against.push_back({erds[o].name, &erds[o].score});
      for (const auto& [name, score] : against) {
        for (const char* group : {"all", "lower limbs"}) {
          const eval::BootstrapInterval b =
              eval::paired_bootstrap(erds[e].score.clips, score->clips,
                                     eval::video_joint_group(group), kBootstrapDraws, f.seed);
          diff.rows.push_back(
              {erds[e].name + " - " + name, group, io::format_fixed(100.0 * b.difference, 1),
               io::format_fixed(100.0 * b.low, 1) + " to " + io::format_fixed(100.0 * b.high, 1),
               io::format_fixed(b.p_not_above, 3)});
        }
      }
    }
    text += "\nDifferences of PCK@0.2 with a paired bootstrap over the " +
            std::to_string(clips.size()) + " clips (" + std::to_string(kBootstrapDraws) +
            " draws of the clips with replacement, seed " + std::to_string(f.seed) +
            "; percentile interval):\n\n" + io::to_markdown(diff);
  }
  std::cout << text;
  if (!f.confusions.empty()) {
    ERD_CHECK(!examples.empty(), ErrorKind::kInvalidArgument,
              "--confusions: no frame where the ERD fixes two of "
              "the PF's left/right confusions (needs --model, --erd and --task label)");
    io::Image sheet(examples.front().width(),
                    examples.front().height() * static_cast<Index>(examples.size()));
    for (std::size_t k = 0; k < examples.size(); ++k)
      sheet.paste(examples[k], 0, static_cast<Index>(k) * examples[k].height());
    io::write_png(f.confusions, sheet);
    if (!quiet) std::cerr << "wrote " << f.confusions << " (" << examples.size() << " examples)\n";
  }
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
