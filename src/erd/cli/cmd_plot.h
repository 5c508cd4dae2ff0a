// File: cli/cmd_plot.h
//
// `erd plot`: pictures of numbers. With --results, the error-versus-horizon curves of an
// `erd eval` CSV for one action, published numbers as dashed reference curves
// (--published). With --log, training curves from `erd train` logs (log.csv: loss against
// iteration, on a log axis; validation.csv: the error at one horizon, --column 80). The
// output is SVG or PNG by the extension of --out.
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace erd::cli {

struct PlotFlags {
  std::string results;    // an erd eval CSV
  std::string logs;       // comma-separated erd train logs
  std::string names;      // --log: the curves' names
  std::string pck;        // an erd video-eval CSV
  std::string speed;      // an erd generate --report NAME.speed.csv
  std::string joints;     // --pck: the joint group (default all)
  std::string methods;    // --pck: the methods drawn (default all)
  std::string column;     // --log: the column to draw (default loss, or 80 for validation.csv)
  std::string action;     // the action to draw (default: the first in the file)
  std::string published;  // comma-separated published model names (eval/published.h)
  std::string title;
  std::string out;
  long long width = 800, height = 500;
};

CLI::App* add_plot(CLI::App& app, PlotFlags& flags);
int run_plot(const PlotFlags& flags, bool quiet);

}  // namespace erd::cli
