// File: eval/published.h
//
// Published numbers that erd's results are printed beside, each with its source
// (transcribed in docs/spec/protocol.md 5-6 and docs/spec/baselines.md 4.1) and the test protocol
// it was measured with (eval/protocol.h: "srnn8" or "w256") and the metric: Euler-angle errors, or
// 3-D MPJPE in the literature's form (eval/mpjpe.h, "mpjpe"), each with the observed length it was
// published with. Models are named as erd's CLI names them ("zero-velocity", "erd", "lstm-3lr",
// "srnn", "6-gram", "crbm", "gpdm"); "hisrepitself" and "ltd" are the later state of the art
// (docs/spec/protocol.md 6.4).
//
// Known misprint: Martinez et al. 2017 print 1.63 for zero-velocity sitting at 160 ms; the
// protocol gives 0.63 (docs/spec/protocol.md 5). The row keeps the printed value and says so.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string_view>

namespace erd::eval {

// Standard Euler protocol, at kStandardHorizonsMs (80, 160, 320, 400, 560, 1000 ms);
// NaN where nothing was published.
struct PublishedRow {
  std::string_view model;
  std::string_view action;  // "average" for the published 15-action average
  std::array<double, 6> values;
  std::string_view source;
  std::string_view note;  // empty, or a caveat such as a misprint
  int misprint = -1;      // index into values of a cell known to be misprinted, or -1
  std::string_view protocol = "srnn8";
  std::string_view metric = "euler";  // or "mpjpe" (eval/protocol.h metric_name)
  int observed = 50;                  // 25 fps frames the model saw
};
std::span<const PublishedRow> published_standard();
std::optional<PublishedRow> find_published(std::string_view model, std::string_view action,
                                           std::string_view protocol = "srnn8",
                                           std::string_view metric = "euler");

// ERD paper (Fragkiadaki et al. 2015) Table 1: walking, 80 .. 560 ms every 80 ms, a
// different test set and error definition from the standard protocol.
struct Table1Row {
  std::string_view model;
  std::string_view paper_name;
  std::array<double, 7> values;
};
std::span<const Table1Row> erd_paper_table1();
std::optional<Table1Row> find_table1(std::string_view model);

}  // namespace erd::eval
