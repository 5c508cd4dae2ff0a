#include "erd/nn/dct.h"

#include <cmath>
#include <numbers>

#include "erd/core/error.h"

namespace erd::nn {

std::vector<double> dct_matrix(Index n) {
  ERD_CHECK(n >= 1, ErrorKind::kInvalidArgument, "dct_matrix: size ", n);
  std::vector<double> c(static_cast<std::size_t>(n * n));
  const double nd = static_cast<double>(n);
  for (Index k = 0; k < n; ++k) {
    const double w = std::sqrt((k == 0 ? 1.0 : 2.0) / nd);
    for (Index i = 0; i < n; ++i) {
      c[static_cast<std::size_t>(k * n + i)] =
          w *
          std::cos(std::numbers::pi * (static_cast<double>(i) + 0.5) * static_cast<double>(k) / nd);
    }
  }
  return c;
}

}  // namespace erd::nn
