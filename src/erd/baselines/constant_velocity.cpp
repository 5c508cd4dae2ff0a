#include "erd/baselines/constant_velocity.h"

#include "erd/core/error.h"

namespace erd::baselines {

Frames constant_velocity_predict(const Frames& observed, Index n_future) {
  ERD_CHECK(observed.rows() >= 2, ErrorKind::kShape,
            "constant-velocity: needs at least 2 observed frames, got ", observed.rows());
  ERD_CHECK(n_future >= 0, ErrorKind::kInvalidArgument, "constant-velocity: n_future = ", n_future);
  const Index n = observed.rows();
  Frames out(n_future, observed.cols());
  for (Index d = 0; d < observed.cols(); ++d) {
    // In double, so that k * velocity does not lose the last frame's low bits.
    const double last = observed(n - 1, d);
    const double velocity = last - static_cast<double>(observed(n - 2, d));
    for (Index k = 1; k <= n_future; ++k)
      out(k - 1, d) = static_cast<float>(last + static_cast<double>(k) * velocity);
  }
  return out;
}

}  // namespace erd::baselines
