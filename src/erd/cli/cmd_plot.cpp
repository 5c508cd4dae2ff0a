#include "erd/cli/cmd_plot.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>

#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/data/expmap_reader.h"
#include "erd/eval/protocol.h"
#include "erd/eval/published.h"
#include "erd/io/atomic_file.h"
#include "erd/io/image.h"
#include "erd/io/table.h"
#include "erd/render/plot.h"

namespace erd::cli {
namespace fs = std::filesystem;
namespace {

// A cell as a number; empty cells (missing actions) are NaN, anything else that is not a
// number is an error naming the file and the column.
double cell_number(const std::string& cell, const std::string& source, const std::string& column) {
  if (cell.empty()) return std::numeric_limits<double>::quiet_NaN();
  double v = 0.0;
  const auto [end, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
  ERD_CHECK(ec == std::errc() && end == cell.data() + cell.size(), ErrorKind::kParse, source,
            ": column ", column, ": expected a number, got \"", cell, "\"");
  return v;
}

Index column_of(const io::Table& t, const std::string& name, const std::string& source) {
  for (std::size_t k = 0; k < t.header.size(); ++k)
    if (t.header[k] == name) return static_cast<Index>(k);
  std::string have;
  for (const auto& h : t.header) have += (have.empty() ? "" : ", ") + h;
  throw Error(ErrorKind::kInvalidArgument,
              source + ": no column \"" + name + "\" (columns: " + have + ")");
}

io::Table read_csv(const std::string& path) {
  return io::parse_csv(data::read_text_file(path), path);
}

render::LinePlot results_plot(const PlotFlags& f) {
  const io::Table t = read_csv(f.results);
  const Index model_col = column_of(t, "model", f.results),
              action_col = column_of(t, "action", f.results);
  const Index status_col = column_of(t, "status", f.results);
  ERD_CHECK(!t.rows.empty(), ErrorKind::kInvalidArgument, f.results, ": no result rows");
  const std::string action =
      f.action.empty() ? t.rows[0][static_cast<std::size_t>(action_col)] : f.action;
  // Horizon columns are the numeric ones after "status".
  std::vector<std::pair<Index, double>> horizons;
  for (std::size_t k = static_cast<std::size_t>(status_col) + 1; k < t.header.size(); ++k)
    horizons.emplace_back(static_cast<Index>(k), cell_number(t.header[k], f.results, "header"));
  render::LinePlot p{f.title.empty() ? action : f.title,
                     "ms after the last observed frame",
                     "Euler-angle error (rad)",
                     {},
                     false};
  for (const auto& row : t.rows) {
    if (row[static_cast<std::size_t>(action_col)] != action) continue;
    if (row[static_cast<std::size_t>(status_col)] != "ok") continue;
    render::PlotSeries s{row[static_cast<std::size_t>(model_col)], {}, {}, false};
    for (const auto& [col, ms] : horizons) {
      s.x.push_back(ms);
      s.y.push_back(cell_number(row[static_cast<std::size_t>(col)], f.results,
                                t.header[static_cast<std::size_t>(col)]));
    }
    p.series.push_back(std::move(s));
  }
  ERD_CHECK(!p.series.empty(), ErrorKind::kInvalidArgument, f.results, ": no evaluated rows for \"",
            action, "\"");
  for (const std::string& name : split_commas(f.published)) {
    const auto row = eval::find_published(name, action);
    ERD_CHECK(row.has_value(), ErrorKind::kInvalidArgument,
              "--published: no published numbers of \"", name, "\" for ", action);
    render::PlotSeries s{name + " (published)", {}, {}, true};
    for (std::size_t k = 0; k < row->values.size(); ++k) {
      s.x.push_back(eval::kStandardHorizonsMs[k]);
      s.y.push_back(row->values[k]);
    }
    p.series.push_back(std::move(s));
  }
  return p;
}

render::LinePlot log_plot(const PlotFlags& f) {
  const std::vector<std::string> files = split_commas(f.logs);
  ERD_CHECK(!files.empty(), ErrorKind::kInvalidArgument, "--log: no file given");
  render::LinePlot p;
  for (const std::string& file : files) {
    const io::Table t = read_csv(file);
    const bool validation = !t.header.empty() && t.header.size() > 1 && t.header[1] == "action";
    const std::string column = !f.column.empty() ? f.column : (validation ? "80" : "loss");
    const Index y_col = column_of(t, column, file);
    std::string action = f.action;
    if (validation && action.empty() && !t.rows.empty()) action = t.rows[0][1];
    // The run folder names the series: runs/erd/log.csv -> erd.
    const fs::path parent = fs::path(file).parent_path();
    render::PlotSeries s{parent.empty() ? file : parent.filename().string(), {}, {}, false};
    if (files.size() == 1) s.name += validation ? " " + action : "";
    for (const auto& row : t.rows) {
      if (validation && row[1] != action) continue;
      s.x.push_back(cell_number(row[0], file, t.header[0]));
      s.y.push_back(cell_number(row[static_cast<std::size_t>(y_col)], file, column));
    }
    p.x_label = t.header[0];
    p.y_label = validation ? "Euler-angle error at " + column + " ms (rad)" : column;
    p.log_y = !validation && column == "loss";
    // A score that rises (a held-out PCK) leaves the upper right to its curves.
    p.legend_below = column.find("pck") != std::string::npos;
    p.title =
        f.title.empty() ? (validation ? "validation, " + action : "training " + column) : f.title;
    p.series.push_back(std::move(s));
  }
  const std::vector<std::string> names = split_commas(f.names);
  ERD_CHECK(names.empty() || names.size() == p.series.size(), ErrorKind::kInvalidArgument,
            "--names: ", names.size(), " names for ", p.series.size(), " logs");
  for (std::size_t k = 0; k < names.size(); ++k) p.series[k].name = names[k];
  return p;
}

// PCK curves of an `erd video-eval` CSV (method, joints, radius, pck): one curve per method
// for one joint group, in percent against the normalised radius (the paper's Figures 4, 6).
render::LinePlot pck_plot(const PlotFlags& f) {
  const io::Table t = read_csv(f.pck);
  const Index method_col = column_of(t, "method", f.pck),
              joints_col = column_of(t, "joints", f.pck);
  const Index radius_col = column_of(t, "radius", f.pck), pck_col = column_of(t, "pck", f.pck);
  const std::string joints = f.joints.empty() ? "all" : f.joints;
  const std::vector<std::string> only = split_commas(f.methods);
  render::LinePlot p{f.title.empty() ? "PCK, " + joints + " joints" : f.title,
                     "radius / (left hip to right shoulder distance)",
                     "joints within the radius (%)",
                     {},
                     false,
                     true};
  for (const auto& row : t.rows) {
    if (row[static_cast<std::size_t>(joints_col)] != joints) continue;
    const std::string& method = row[static_cast<std::size_t>(method_col)];
    if (!only.empty() && std::find(only.begin(), only.end(), method) == only.end()) continue;
    if (p.series.empty() || p.series.back().name != method) {
      // The exact-motion bounds and the Oracle are references, drawn dashed.
      const bool reference = method == "Oracle" || method.ends_with("-exact");
      p.series.push_back({method, {}, {}, reference});
    }
    p.series.back().x.push_back(
        cell_number(row[static_cast<std::size_t>(radius_col)], f.pck, "radius"));
    p.series.back().y.push_back(100.0 *
                                cell_number(row[static_cast<std::size_t>(pck_col)], f.pck, "pck"));
  }
  ERD_CHECK(!p.series.empty(), ErrorKind::kInvalidArgument, f.pck, ": no rows for the joints \"",
            joints, "\"");
  return p;
}

// A report names a model "erd (models/erd.safetensors)": the file's stem alone tells the
// curves apart (two MLP files share the name mlp) and leaves the axes their width.
std::string curve_name(const std::string& label) {
  const auto open = label.find(" (");
  if (open == std::string::npos || label.back() != ')') return label;
  const std::string inside = label.substr(open + 2, label.size() - open - 3);
  if (!inside.ends_with(".safetensors")) return label;
  return std::filesystem::path(inside).stem().string();
}

// Speed against time of an `erd generate --report` NAME.speed.csv (time_s, then one column
// "MODEL ACTION" per model and action): the curves of one action, with the bounds of a live
// synthesis (0.5 and 1.5 times the real motion's speed) dashed.
render::LinePlot speed_plot(const PlotFlags& f) {
  const io::Table t = read_csv(f.speed);
  const Index time_col = column_of(t, "time_s", f.speed);
  ERD_CHECK(t.header.size() > 1 && !t.rows.empty(), ErrorKind::kInvalidArgument, f.speed,
            ": no curves");
  auto action_of = [](const std::string& h) { return h.substr(h.rfind(' ') + 1); };
  const std::string action =
      f.action.empty() ? action_of(t.header[static_cast<std::size_t>(time_col == 0 ? 1 : 0)])
                       : f.action;
  render::LinePlot p{f.title.empty() ? action + ": speed over the synthesis" : f.title,
                     "s of synthesis (2 s windows, at their centres)",
                     "mean joint speed / real motion's",
                     {},
                     false};
  p.legend_right = true;  // the curves fill the plot
  std::vector<double> time;
  for (const auto& row : t.rows) {
    time.push_back(cell_number(row[static_cast<std::size_t>(time_col)], f.speed, "time_s"));
  }
  for (std::size_t k = 0; k < t.header.size(); ++k) {
    if (static_cast<Index>(k) == time_col || action_of(t.header[k]) != action) continue;
    render::PlotSeries s{curve_name(t.header[k].substr(0, t.header[k].rfind(' '))), time, {}};
    for (const auto& row : t.rows) s.y.push_back(cell_number(row[k], f.speed, t.header[k]));
    p.series.push_back(std::move(s));
  }
  ERD_CHECK(!p.series.empty(), ErrorKind::kInvalidArgument, f.speed, ": no curve of ", action);
  // The bounds span this action's curves, not the file's rows (other actions' real motion
  // runs longer).
  double first = std::numeric_limits<double>::infinity(), last = -first;
  for (const render::PlotSeries& c : p.series) {
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.y[i])) continue;
      first = std::min(first, c.x[i]);
      last = std::max(last, c.x[i]);
    }
  }
  for (const double bound : {0.5, 1.5}) {
    p.series.push_back(
        {"bound " + io::format_fixed(bound, 1), {first, last}, {bound, bound}, true});
  }
  return p;
}

}  // namespace

CLI::App* add_plot(CLI::App& app, PlotFlags& f) {
  CLI::App* cmd = app.add_subcommand(
      "plot", "Draw error-versus-horizon curves of erd eval results, or training curves");
  cmd->add_option("--results", f.results, "An erd eval CSV (results/NAME.csv)");
  cmd->add_option("--pck", f.pck, "An erd video-eval CSV: PCK curves, one per method");
  cmd->add_option("--speed", f.speed,
                  "An erd generate --report NAME.speed.csv: speed against time, one curve per "
                  "model, of --action");
  cmd->add_option("--joints", f.joints,
                  "--pck: the joint group (all, head, shoulders, ..., ankles)");
  cmd->add_option("--methods", f.methods,
                  "--pck: the methods to draw, comma-separated (default all)");
  cmd->add_option("--names", f.names,
                  "--log: the curves' names, comma-separated (default the run folders)");
  cmd->add_option("--log", f.logs,
                  "erd train logs (run/log.csv or run/validation.csv), comma-separated");
  cmd->add_option("--column", f.column,
                  "--log: the column to draw (default loss; 80 for validation.csv)");
  cmd->add_option("--action", f.action, "The action to draw (default: the first in the file)");
  cmd->add_option("--published", f.published,
                  "--results: published rows to draw dashed, e.g. zero-velocity,erd,lstm-3lr");
  cmd->add_option("--title", f.title, "Plot title");
  cmd->add_option("--out", f.out, "Output file, .svg or .png")->required();
  cmd->add_option("--width", f.width, "Width in pixels")
      ->check(CLI::Range(200LL, 4000LL))
      ->capture_default_str();
  cmd->add_option("--height", f.height, "Height in pixels")
      ->check(CLI::Range(150LL, 4000LL))
      ->capture_default_str();
  return cmd;
}

int run_plot(const PlotFlags& f, bool quiet) {
  ERD_CHECK((f.results.empty() ? 0 : 1) + (f.logs.empty() ? 0 : 1) + (f.pck.empty() ? 0 : 1) +
                    (f.speed.empty() ? 0 : 1) ==
                1,
            ErrorKind::kInvalidArgument,
            "plot: give exactly one of --results, --log, --pck and --speed");
  const std::string ext = fs::path(f.out).extension().string();
  ERD_CHECK(ext == ".svg" || ext == ".png", ErrorKind::kInvalidArgument, "--out ", f.out,
            ": expected a .svg or .png file");
  const render::LinePlot p = !f.results.empty() ? results_plot(f)
                             : !f.logs.empty()  ? log_plot(f)
                             : !f.speed.empty() ? speed_plot(f)
                                                : pck_plot(f);
  if (ext == ".svg") {
    io::write_file_atomic(f.out, render::plot_svg(p, f.width, f.height));
  } else {
    io::write_png(f.out, render::plot_image(p, f.width, f.height));
  }
  if (!quiet) std::cerr << "plot: " << p.series.size() << " curves -> " << f.out << "\n";
  return 0;
}

}  // namespace erd::cli
