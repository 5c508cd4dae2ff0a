#include "erd/eval/report_format.h"

#include <algorithm>
#include <charconv>

#include "erd/core/comma_list.h"
#include "erd/core/error.h"
#include "erd/eval/published.h"

namespace erd::eval {

std::vector<int> parse_horizons(std::string_view list) {
  std::vector<int> out;
  if (list == "all") {
    for (Index t = 1; t <= data::kFutureFrames; ++t) out.push_back(static_cast<int>(40 * t));
    return out;
  }
  for (const std::string& item : split_commas(list)) {
    int ms = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), ms);
    ERD_CHECK(ec == std::errc() && end == item.data() + item.size(), ErrorKind::kInvalidArgument,
              "--horizons: \"", item,
              "\" is not a whole number of milliseconds; expected e.g. 80,160,320 or all");
    horizon_frame(ms);  // validates
    out.push_back(ms);
  }
  ERD_CHECK(!out.empty(), ErrorKind::kInvalidArgument,
            "--horizons: no horizon given; expected e.g. 80,160,320 or all");
  return out;
}

std::vector<std::string> parse_compare(std::string_view list) {
  const std::vector<std::string> names = split_commas(list);
  const auto rows = published_standard();
  for (const auto& name : names) {
    ERD_CHECK(std::any_of(rows.begin(), rows.end(), [&](const auto& r) { return r.model == name; }),
              ErrorKind::kInvalidArgument, "--compare: no published numbers of \"", name,
              "\" (see eval/published.cpp)");
  }
  return names;
}

std::string report_in_format(std::string_view format, const std::vector<Evaluation>& evaluations,
                             const ReportOptions& options) {
  ERD_CHECK(format == "md" || format == "csv" || format == "json", ErrorKind::kInvalidArgument,
            "report format \"", format, "\": expected md, csv or json");
  ERD_CHECK(!evaluations.empty(), ErrorKind::kInvalidArgument, "report: no evaluation to report");
  if (evaluations.size() == 1) {
    ReportOptions one = options;
    one.protocol = evaluations.front().protocol;
    const auto& r = evaluations.front().results;
    if (format == "md") return report_markdown(r, one);
    if (format == "csv") return report_csv(r, one);
    return report_json(r, one);
  }
  if (format == "md") return report_markdown_many(evaluations, options);
  if (format == "csv") return report_csv_many(evaluations, options);
  return report_json_many(evaluations, options);
}

}  // namespace erd::eval
