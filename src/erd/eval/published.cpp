#include "erd/eval/published.h"

#include <limits>

namespace erd::eval {
namespace {

constexpr double kNa = std::numeric_limits<double>::quiet_NaN();
constexpr std::string_view kZvSource =
    "Martinez et al. 2017, Tables 1-2 (80-400 ms); Mao et al. 2019 (560, 1000 ms)";
constexpr std::string_view kMartinezSource =
    "Martinez et al. 2017, Table 1 (80-400 ms) and RNNexp issue #6 (560, 1000 ms), "
    "re-evaluation of the SRNN authors' models";

constexpr PublishedRow kRows[] = {
    {"zero-velocity", "walking", {0.39, 0.68, 0.99, 1.15, 1.35, 1.32}, kZvSource, ""},
    {"zero-velocity", "eating", {0.27, 0.48, 0.73, 0.86, 1.04, 1.38}, kZvSource, ""},
    {"zero-velocity", "smoking", {0.26, 0.48, 0.97, 0.95, 1.02, 1.69}, kZvSource, ""},
    {"zero-velocity", "discussion", {0.31, 0.67, 0.94, 1.04, 1.41, 1.96}, kZvSource, ""},
    {"zero-velocity",
     "directions",
     {0.39, 0.59, 0.79, 0.89, 1.02, 1.50},
     "Martinez et al. 2017, Table 2 (80-400 ms); ST-HRN project page (560, 1000 ms)",
     ""},
    {"zero-velocity", "greeting", {0.54, 0.89, 1.30, 1.49, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "phoning", {0.64, 1.21, 1.65, 1.83, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "posing", {0.28, 0.57, 1.13, 1.37, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "purchases", {0.62, 0.88, 1.19, 1.27, kNa, kNa}, kZvSource, ""},
    {"zero-velocity",
     "sitting",
     {0.40, 1.63, 1.02, 1.18, kNa, kNa},
     kZvSource,
     "160 ms: the printed 1.63 is a misprint for 0.63 (protocol.md 5)",
     1},
    {"zero-velocity", "sittingdown", {0.39, 0.74, 1.07, 1.19, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "takingphoto", {0.25, 0.51, 0.79, 0.92, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "waiting", {0.34, 0.67, 1.22, 1.47, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "walkingdog", {0.60, 0.98, 1.36, 1.50, kNa, kNa}, kZvSource, ""},
    {"zero-velocity", "walkingtogether", {0.33, 0.66, 0.94, 0.99, kNa, kNa}, kZvSource, ""},
    {"zero-velocity",
     "average",
     {0.40, 0.78, 1.07, 1.21, kNa, kNa},
     kZvSource,
     "average of 15 actions, computed by the authors with the 160 ms misprint"},
    {"erd", "walking", {0.93, 1.18, 1.59, 1.78, 1.97, 2.24}, kMartinezSource, ""},
    {"erd", "eating", {1.27, 1.45, 1.66, 1.80, 1.95, 2.02}, kMartinezSource, ""},
    {"erd", "smoking", {1.66, 1.95, 2.35, 2.42, 2.63, 3.61}, kMartinezSource, ""},
    {"erd", "discussion", {2.27, 2.47, 2.68, 2.76, 2.92, 3.16}, kMartinezSource, ""},
    {"lstm-3lr", "walking", {0.77, 1.00, 1.29, 1.47, 1.74, 1.84}, kMartinezSource, ""},
    {"lstm-3lr", "eating", {0.89, 1.09, 1.35, 1.46, 1.66, 1.97}, kMartinezSource, ""},
    {"lstm-3lr", "smoking", {1.34, 1.65, 2.04, 2.16, 2.30, 2.59}, kMartinezSource, ""},
    {"lstm-3lr", "discussion", {1.88, 2.12, 2.25, 2.23, 2.33, 2.45}, kMartinezSource, ""},
    {"srnn", "walking", {0.81, 0.94, 1.16, 1.30, 1.48, 1.78}, kMartinezSource, ""},
    {"srnn", "eating", {0.97, 1.14, 1.35, 1.46, 1.62, 2.09}, kMartinezSource, ""},
    {"srnn", "smoking", {1.45, 1.68, 1.94, 2.08, 2.24, 2.64}, kMartinezSource, ""},
    {"srnn", "discussion", {1.22, 1.49, 1.83, 1.93, 2.07, 2.24}, kMartinezSource, ""},
};

constexpr Table1Row kTable1[] = {
    {"erd", "ERD", {0.89, 1.39, 1.93, 2.38, 2.76, 3.09, 3.41}},
    {"lstm-3lr", "LSTM-3LR", {0.41, 0.67, 1.15, 1.50, 1.78, 2.02, 2.26}},
    {"crbm", "CRBM [34]", {0.68, 1.13, 1.55, 2.00, 2.45, 2.90, 3.34}},
    {"6-gram", "6GRAM", {1.67, 2.36, 2.94, 3.43, 3.83, 4.19, 4.53}},
    {"gpdm", "GPDM [44]", {1.76, 2.50, 3.04, 3.52, 3.92, 4.28, 4.61}},
};

}  // namespace

std::span<const PublishedRow> published_standard() { return kRows; }

std::optional<PublishedRow> find_published(std::string_view model, std::string_view action) {
  for (const auto& r : kRows) {
    if (r.model == model && r.action == action) return r;
  }
  return std::nullopt;
}

std::span<const Table1Row> erd_paper_table1() { return kTable1; }

std::optional<Table1Row> find_table1(std::string_view model) {
  for (const auto& r : kTable1) {
    if (r.model == model) return r;
  }
  return std::nullopt;
}

}  // namespace erd::eval
