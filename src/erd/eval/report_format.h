// File: eval/report_format.h
//
// The report of one or several evaluations (eval/report.h) in the format a command line
// names: one evaluation gets the plain report of its protocol, several get the summary of
// their means first and then each one's report (report_*_many). With the parsers of the
// report's own flags (--horizons, --compare), so that every command reporting scores reads
// them alike.
//
//   options.horizons_ms = parse_horizons("80,160,320");
//   std::cout << report_in_format("csv", evaluations, options);
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "erd/eval/report.h"

namespace erd::eval {

// format: "md", "csv" or "json" (kInvalidArgument otherwise); evaluations non-empty.
// options.protocol is replaced by the evaluation's own.
// "all" (every scored frame, 40 .. 4000 ms) or comma-separated milliseconds, each a multiple of
// 40 within the scored frames; kInvalidArgument naming the bad item.
std::vector<int> parse_horizons(std::string_view list);
// Comma-separated published model names (eval/published.h) whose rows are printed under every
// model's; kInvalidArgument for a name with no published numbers.
std::vector<std::string> parse_compare(std::string_view list);

std::string report_in_format(std::string_view format, const std::vector<Evaluation>& evaluations,
                             const ReportOptions& options);

}  // namespace erd::eval
