// File: eval/report.h
//
// Result tables of `erd eval`: one row per (model, action) with the error at each
// requested horizon, the published numbers beside ours (with their sources), actions that
// cannot be tested as named gaps, the mean over the testable actions (never called
// "average": it is not the published 15-action average), and for walking the ERD paper's
// Table 1 form. Markdown for people, CSV and JSON for tools.
#pragma once

#include <string>
#include <vector>

#include "erd/eval/protocol.h"

namespace erd::eval {

struct ModelResults {
  std::string model;         // the label printed
  std::string published_as;  // the name its published numbers are filed under, or empty
  std::vector<ActionResult> actions;
};

struct ReportOptions {
  TestProtocol protocol;  // what the results were measured with: picks the published rows
  std::vector<int> horizons_ms = {kStandardHorizonsMs.begin(), kStandardHorizonsMs.end()};
  int decimals = 2;                     // Markdown only; CSV and JSON keep full precision
  std::vector<std::string> provenance;  // written first, as comments / a "provenance" field
  std::vector<std::string> notes;  // caveats about the data or the models, printed with the tables
  // Published models (eval/published.h names, e.g. "hisrepitself") whose per-action numbers of
  // the same protocol are printed under every model's own, in the Markdown tables.
  std::vector<std::string> compare;
};

std::string report_markdown(const std::vector<ModelResults>& results, const ReportOptions& options);
std::string report_csv(const std::vector<ModelResults>& results, const ReportOptions& options);
std::string report_json(const std::vector<ModelResults>& results, const ReportOptions& options);

// The Euler error split over the joints (erd eval --per-joint), Euler results only: for every
// model and testable action, each compared joint's RMS angle error over the windows at every
// horizon, sqrt(mean_i |joint j's differences|^2), and its share of the mean of e_i(t)^2; the
// shares of a horizon add up to 1, and the "all joints" row is the RMS of e_i(t) (at least the
// mean error of the main table). joint_names[j] names joint j (Euler angles in dims 3j+3..3j+5).
std::string report_joints_markdown(const std::vector<ModelResults>& results,
                                   const ReportOptions& options,
                                   const std::vector<std::string>& joint_names);
std::string report_joints_csv(const std::vector<ModelResults>& results,
                              const ReportOptions& options,
                              const std::vector<std::string>& joint_names);
std::string report_joints_json(const std::vector<ModelResults>& results,
                               const ReportOptions& options,
                               const std::vector<std::string>& joint_names);

// Several protocols or metrics in one report: a summary first (per protocol and metric, each
// model's mean over the testable actions beside the published means of the same protocol),
// then each one's full report. options.protocol is ignored (each Evaluation has its own).
struct Evaluation {
  TestProtocol protocol;
  std::vector<ModelResults> results;
};
std::string report_markdown_many(const std::vector<Evaluation>& evaluations,
                                 const ReportOptions& options);
std::string report_csv_many(const std::vector<Evaluation>& evaluations,
                            const ReportOptions& options);
std::string report_json_many(const std::vector<Evaluation>& evaluations,
                             const ReportOptions& options);

}  // namespace erd::eval
