#include "erd/eval/video_eval.h"

#include <algorithm>
#include <utility>

#include "erd/core/error.h"
#include "erd/eval/pck.h"
#include "erd/io/table.h"

namespace erd::eval {
namespace {

// Figure 5's counts: the outcome of limb joint `slot` of `predicted` against the truth of the
// frame scored.
LimbOutcome outcome(const std::vector<Eigen::Vector2d>& predicted,
                    const std::vector<Eigen::Vector2d>& truth, double normaliser, Index slot) {
  const auto k = static_cast<std::size_t>(slot);
  return limb_outcome(predicted[k], truth[k],
                      truth[static_cast<std::size_t>(left_right_partner(slot))], normaliser);
}

}  // namespace

VideoScores::VideoScores(VideoMethods methods, bool examples)
    : methods_(std::move(methods)),
      choose_examples_(examples),
      scores_(methods_.names.size()),
      left_right_(methods_.names.size()),
      fixes_(methods_.names.size()),
      adds_(methods_.names.size()) {}

void VideoScores::next_clip() {
  for (MethodScore& s : scores_) s.next_clip();
  ++clips_;
}

bool VideoScores::add_frame(const std::vector<std::vector<Eigen::Vector2d>>& predicted,
                            const std::vector<Eigen::Vector2d>& truth, double normaliser) {
  ERD_CHECK(predicted.size() == scores_.size(), ErrorKind::kInvalidArgument,
            "video scores: ", predicted.size(), " methods' joints for ", scores_.size(),
            " methods");
  const auto joints = static_cast<Index>(truth.size());
  for (std::size_t m = 0; m < scores_.size(); ++m)
    for (Index k = 0; k < joints; ++k)
      scores_[m].add(k, predicted[m][static_cast<std::size_t>(k)],
                     truth[static_cast<std::size_t>(k)], normaliser);
  const Index pf = methods_.pf;
  std::vector<Index> counted = methods_.erds;
  if (pf >= 0) counted.push_back(pf);
  if (pf >= 0 && methods_.viterbi >= 0) counted.push_back(methods_.viterbi);
  Index fixed_here = 0;
  for (Index k = 0; k < joints; ++k) {
    if (left_right_partner(k) < 0) continue;  // the head and the neck have no other side
    const auto of = [&](Index method) {
      return outcome(predicted[static_cast<std::size_t>(method)], truth, normaliser, k);
    };
    for (Index m : counted) left_right_[static_cast<std::size_t>(m)].add(of(m));
    if (pf < 0) continue;
    const bool pf_confused = of(pf) == LimbOutcome::kConfused,
               pf_correct = of(pf) == LimbOutcome::kCorrect;
    for (std::size_t e = 0; e < methods_.erds.size(); ++e) {
      const Index m = methods_.erds[e];
      const bool fixed = pf_confused && of(m) == LimbOutcome::kCorrect;
      fixes_[static_cast<std::size_t>(m)].add(fixed);
      adds_[static_cast<std::size_t>(m)].add(of(m) == LimbOutcome::kConfused && pf_correct);
      if (e == 0 && fixed) ++fixed_here;
    }
  }
  const bool example = choose_examples_ && !methods_.forecast && fixed_here >= 2 &&
                       examples_ < kVideoExamples && last_example_clip_ != clips_;
  if (example) {
    ++examples_;
    last_example_clip_ = clips_;
  }
  return example;
}

VideoReport video_report(const VideoScores& scores, const VideoReportInfo& info) {
  const VideoMethods& m = scores.methods();
  const bool forecast = m.forecast, pf = m.pf >= 0;
  const auto name = [&](Index method) { return m.names[static_cast<std::size_t>(method)]; };
  const std::vector<double> radii = pck_radii();
  VideoReport report{{}, {{"method", "joints", "radius", "pck"}, {}}};
  io::Table md{{"method", "joints", "PCK@0.1", "PCK@0.2", "PCK@0.3"}, {}};
  for (std::size_t method = 0; method < m.names.size(); ++method) {
    for (const JointGroup& g : video_joint_groups()) {
      const std::vector<double> c =
          scores.score(static_cast<Index>(method)).pck.curve(radii, g.slots);
      md.rows.push_back({m.names[method], g.name, io::format_fixed(100 * c[10], 1),
                         io::format_fixed(100 * c[20], 1), io::format_fixed(100 * c[30], 1)});
      for (std::size_t r = 0; r < radii.size(); ++r)
        report.csv.rows.push_back(
            {m.names[method], g.name, io::format_fixed(radii[r], 2), io::format_fixed(c[r], 5)});
    }
  }
  const Index crops = scores.clips() * info.clip;
  std::string& text = report.text;
  text = std::string(forecast ? "# Video forecasting (400 ms)" : "# Video labelling") +
         ": PCK on subject " + std::to_string(info.subject) + " (rendered crops)\n\n";
  text += std::to_string(crops) + " crops (" + std::to_string(info.sequences) +
          " sequences x 4 cameras, clips of " + std::to_string(info.clip) +
          " frames at 25 fps every " + std::to_string(info.clip_every) + " frames, seed " +
          std::to_string(info.seed) +
          (info.rendering.empty() ? std::string() : ", rendering: " + info.rendering) +
          (forecast ? std::string("; scored 10 frames (400 ms) after each frame, on the grid of "
                                  "the box of the frame seen; "
                                  "OF: Farneback flow at the PF's detection from the frame before, "
                                  "times 10, snapped "
                                  "to the cell (OF) or not (OF-continuous); OF-exact-flow: the "
                                  "same with the joint's "
                                  "exact motion")
                    : "; VITERBI lambda " + io::format_fixed(info.viterbi_lambda, 3) +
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
    const auto row = [&](Index method) {
      const LeftRightCounts& c = scores.left_right(method);
      lr.rows.push_back({name(method), std::to_string(c.correct), std::to_string(c.confused),
                         std::to_string(c.neither), io::format_fixed(100.0 * c.confused_share(), 2),
                         io::format_fixed(100.0 * c.conditional_rate(), 2)});
    };
    row(m.pf);
    row(m.viterbi);
    for (Index e : m.erds) row(e);
    io::Table changes{{"change against the PF", "limb joints", "%"}, {}};
    for (Index e : m.erds) {
      for (const auto& [what, t] : {std::pair<std::string, const Tally*>{
                                        "PF confused, " + name(e) + " right", &scores.fixes(e)},
                                    {name(e) + " confused, PF right", &scores.adds(e)}}) {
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
        std::to_string(scores.left_right(m.pf).total()) +
        " limb joints scored. A method can lower the share of confused limb joints by landing on "
        "neither "
        "limb more often; the last column, the wrong side's share among the joints on a limb, it "
        "cannot.\n\n" +
        io::to_markdown(lr) + "\n" + io::to_markdown(changes);
  }
  // Every ERD against the baselines and against each other (its control), over all joints and
  // the lower limbs: the PCK@0.2 difference with a paired bootstrap over the clips.
  if (!m.erds.empty()) {
    io::Table diff{
        {"difference", "joints", "PCK@0.2 (points)", "95 % interval", "share of draws <= 0"}, {}};
    for (Index e : m.erds) {
      std::vector<Index> against = m.baselines;
      for (Index o : m.erds)
        if (o != e) against.push_back(o);
      for (Index o : against) {
        for (const char* group : {"all", "lower limbs"}) {
          const BootstrapInterval b =
              paired_bootstrap(scores.score(e).clips, scores.score(o).clips,
                               video_joint_group(group), kVideoBootstrapDraws, info.seed);
          diff.rows.push_back(
              {name(e) + " - " + name(o), group, io::format_fixed(100.0 * b.difference, 1),
               io::format_fixed(100.0 * b.low, 1) + " to " + io::format_fixed(100.0 * b.high, 1),
               io::format_fixed(b.p_not_above, 3)});
        }
      }
    }
    text += "\nDifferences of PCK@0.2 with a paired bootstrap over the " +
            std::to_string(scores.clips()) + " clips (" + std::to_string(kVideoBootstrapDraws) +
            " draws of the clips with replacement, seed " + std::to_string(info.seed) +
            "; percentile interval):\n\n" + io::to_markdown(diff);
  }
  return report;
}

bool is_forecast_example(Index clip, Index frame, Index clips, Index clip_length) {
  if (frame != clip_length / 2 || clip < 0 || clip >= clips) return false;
  const auto n = std::min<Index>(clips, static_cast<Index>(kVideoExamples));
  for (Index k = 0; k < n; ++k)
    if (k * clips / n == clip) return true;
  return false;
}

}  // namespace erd::eval
