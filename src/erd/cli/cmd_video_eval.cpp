#include "erd/cli/cmd_video_eval.h"

#include <iostream>

#include "erd/cli/cmd_video.h"
#include "erd/cli/progress.h"
#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/data/h36m.h"
#include "erd/eval/video_eval.h"
#include "erd/io/atomic_file.h"
#include "erd/io/image.h"
#include "erd/io/table.h"
#include "erd/render/stick_panel.h"
#include "erd/train/video_eval.h"
#include "erd/video/targets.h"

namespace erd::cli {
namespace {

// The methods run by train/ and scored by eval/ (which train/ may not use): each frame goes
// to the scores. Figure 5's example frames are drawn as a row of three panels, the PF, the
// first ERD and the truth; Figure 8's (forecasting) as a row of four on the frame seen, the
// first ERD's forecast, NM's, OF's and the truth 400 ms later.
class Scoring final : public train::VideoFrameSink {
 public:
  Scoring(const train::VideoEvaluation& run, bool forecast, Index clip_length, bool confusions,
          bool forecasts)
      : scores_({run.methods(), run.pf_method(), run.viterbi_method(), run.erd_methods(),
                 run.baseline_methods(), forecast},
                confusions),
        forecasts_(forecasts),
        clips_(run.clips()),
        clip_length_(clip_length) {}
  void next_clip() override { scores_.next_clip(); }
  void add(const train::VideoScoredFrame& f) override {
    const bool confusion = scores_.add_frame(f.predicted, f.truth, f.normaliser);
    const eval::VideoMethods& m = scores_.methods();
    std::vector<Index> shown;
    if (confusion) shown = {m.pf, m.erds.front(), -1};
    if (forecasts_ && eval::is_forecast_example(f.clip, f.frame, clips_, clip_length_))
      shown = {m.erds.front(), m.baselines.at(0), m.baselines.at(1), -1};
    if (shown.empty()) return;
    const Index S = f.crop_side;
    const video::PersonBox window = video::crop_of(f.box);
    const Eigen::Vector2d origin(window.x0, window.y0);
    io::Image row(static_cast<Index>(shown.size()) * 2 * S, 2 * S);
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const Index method = shown[k];
      const auto at = static_cast<std::size_t>(method);
      const std::string label = method >= 0 ? m.names[at] : m.forecast ? "truth +400 ms" : "truth";
      row.paste(render::stick_panel(f.crop, S, origin, window.side,
                                    method >= 0 ? f.predicted[at] : f.truth, label),
                static_cast<Index>(k) * 2 * S, 0);
    }
    examples_.push_back(std::move(row));
  }
  const eval::VideoScores& scores() const { return scores_; }
  const std::vector<io::Image>& examples() const { return examples_; }

 private:
  eval::VideoScores scores_;
  bool forecasts_;
  Index clips_, clip_length_;
  std::vector<io::Image> examples_;  // Figure 5's or Figure 8's rows
};

// The example rows one under another, as one PNG.
void write_sheet(const std::string& path, const std::vector<io::Image>& rows, bool quiet) {
  io::Image sheet(rows.front().width(), rows.front().height() * static_cast<Index>(rows.size()));
  for (std::size_t k = 0; k < rows.size(); ++k)
    sheet.paste(rows[k], 0, static_cast<Index>(k) * rows[k].height());
  io::write_png(path, sheet);
  if (!quiet) std::cerr << "wrote " << path << " (" << rows.size() << " examples)\n";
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
  cmd->add_option("--forecasts", f.forecasts,
                  "With --task forecast, --model and --erd: a PNG of Figure 8's frames, the middle "
                  "frame of 6 clips spread evenly, with the (first) ERD's, NM's and OF's forecasts "
                  "and the truth 400 ms later drawn on the frame seen");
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
  const bool forecast = f.task == "forecast";
  train::VideoEvalOptions o;
  o.subject = f.subject;
  o.actions = data::parse_actions(f.actions);
  o.seed = f.seed;
  o.render = f.render;
  o.clip = f.clip;
  o.clip_every = f.clip_every;
  o.batch = f.batch;
  o.viterbi_lambda = f.viterbi_lambda;
  o.forecast = forecast;
  o.pf = f.model;
  o.erds = split_commas(f.erd);
  o.erd_names = split_commas(f.erd_names);
  ERD_CHECK(f.forecasts.empty() || (forecast && !f.model.empty() && !o.erds.empty()),
            ErrorKind::kInvalidArgument, "--forecasts needs --task forecast, --model and --erd");
  train::VideoEvaluation run(dataset, o, progress);
  Scoring scoring(run, forecast, f.clip, !f.confusions.empty(), !f.forecasts.empty());
  run.run(scoring, progress);
  const eval::VideoReport report = eval::video_report(
      scoring.scores(), {f.subject, run.sequences(), f.clip, f.clip_every, f.seed,
                         f.render.is_default() ? "" : f.render.describe(), f.viterbi_lambda});
  std::cout << report.text;
  if (!f.confusions.empty()) {
    ERD_CHECK(!scoring.examples().empty(), ErrorKind::kInvalidArgument,
              "--confusions: no frame where the ERD fixes two of "
              "the PF's left/right confusions (needs --model, --erd and --task label)");
    write_sheet(f.confusions, scoring.examples(), quiet);
  }
  if (!f.forecasts.empty()) write_sheet(f.forecasts, scoring.examples(), quiet);
  if (f.results) {
    const std::filesystem::path dir(*f.results);
    std::string header;
    for (const auto& line : provenance(data_dir.string())) header += "<!-- " + line + " -->\n";
    io::write_file_atomic(dir / (f.name + ".md"), header + "\n" + report.text);
    std::string csv_header;
    for (const auto& line : provenance(data_dir.string())) csv_header += "# " + line + "\n";
    io::write_file_atomic(dir / (f.name + ".csv"), csv_header + io::to_csv(report.csv));
    if (!quiet) std::cerr << "wrote " << (dir / f.name).string() << ".{md,csv}\n";
  }
  return 0;
}

}  // namespace erd::cli
