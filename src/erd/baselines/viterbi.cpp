#include "erd/baselines/viterbi.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "erd/core/error.h"

namespace erd::baselines {

std::vector<Index> viterbi_cells(const float* maps, Index T, Index n, double lambda, double floor) {
  ERD_CHECK(T >= 1 && n >= 1 && lambda >= 0 && floor > 0, ErrorKind::kInvalidArgument,
            "viterbi: needs T >= 1, n >= 1, lambda >= 0, floor > 0");
  const Index C = n * n;
  std::vector<double> pair(static_cast<std::size_t>(C * C));
  for (Index a = 0; a < C; ++a)
    for (Index b = 0; b < C; ++b)
      pair[static_cast<std::size_t>(a * C + b)] =
          -lambda *
          std::hypot(static_cast<double>(a % n - b % n), static_cast<double>(a / n - b / n));
  auto unary = [&](Index t, Index c) { return std::log(std::max<double>(maps[t * C + c], floor)); };
  std::vector<double> score(static_cast<std::size_t>(C)), next(static_cast<std::size_t>(C));
  std::vector<Index> back(static_cast<std::size_t>(T * C), 0);
  for (Index c = 0; c < C; ++c) score[static_cast<std::size_t>(c)] = unary(0, c);
  for (Index t = 1; t < T; ++t) {
    for (Index c = 0; c < C; ++c) {
      double best = -std::numeric_limits<double>::infinity();
      Index arg = 0;
      for (Index p = 0; p < C; ++p) {
        const double v =
            score[static_cast<std::size_t>(p)] + pair[static_cast<std::size_t>(p * C + c)];
        if (v > best) {
          best = v;
          arg = p;
        }
      }
      next[static_cast<std::size_t>(c)] = best + unary(t, c);
      back[static_cast<std::size_t>(t * C + c)] = arg;
    }
    std::swap(score, next);
  }
  std::vector<Index> path(static_cast<std::size_t>(T));
  path.back() = std::max_element(score.begin(), score.end()) - score.begin();
  for (Index t = T - 1; t > 0; --t)
    path[static_cast<std::size_t>(t - 1)] =
        back[static_cast<std::size_t>(t * C + path[static_cast<std::size_t>(t)])];
  return path;
}

}  // namespace erd::baselines
