#include "erd/baselines/zero_velocity.h"

#include <algorithm>

#include "erd/core/error.h"

namespace erd::baselines {

Frames zero_velocity_predict(const Frames& observed, Index n_future) {
  ERD_CHECK(observed.rows() >= 1, ErrorKind::kShape,
            "zero-velocity: needs at least 1 observed frame");
  ERD_CHECK(n_future >= 0, ErrorKind::kInvalidArgument, "zero-velocity: n_future = ", n_future);
  Frames out(n_future, observed.cols());
  const auto last = observed.row(observed.rows() - 1);
  for (Index t = 0; t < n_future; ++t) std::copy(last.begin(), last.end(), out.row(t).begin());
  return out;
}

}  // namespace erd::baselines
