#include "erd/eval/euler_error.h"

#include <cmath>

#include "erd/core/error.h"
#include "erd/kinematics/rotation.h"
#include "erd/kinematics/skeleton.h"

namespace erd::eval {

std::vector<double> to_protocol_euler(const Frames& expmap) {
  // The Human3.6M layout, or any skeleton's in the same layout (io/bvh_motion.h).
  const Index D = expmap.cols();
  ERD_CHECK(D >= 6 && (D - 3) % 3 == 0, ErrorKind::kShape, "Euler error: frames have ", D,
            " dims, expected 3 + 3 * joints (99 for Human3.6M)");
  std::vector<double> out(static_cast<std::size_t>(expmap.rows() * D), 0.0);
  for (Index t = 0; t < expmap.rows(); ++t) {
    const auto row = expmap.row(t);
    double* dst = out.data() + t * D;
    // Triple 0 is the root rotation: converted and zeroed in the reference, so skipped.
    for (Index k = 1; k < (D - 3) / 3; ++k) {
      const Index d = kinematics::h36m_rotation_dim(k);
      const Eigen::Vector3d r(row[static_cast<std::size_t>(d)],
                              row[static_cast<std::size_t>(d + 1)],
                              row[static_cast<std::size_t>(d + 2)]);
      const Eigen::Vector3d e =
          kinematics::rotmat_to_euler_protocol(kinematics::expmap_to_rotmat_protocol(r));
      dst[d] = e[0];
      dst[d + 1] = e[1];
      dst[d + 2] = e[2];
    }
  }
  return out;
}

EulerErrors euler_errors(const Frames& gt, const Frames& pred) {
  ERD_CHECK(gt.rows() == pred.rows() && gt.cols() == pred.cols(), ErrorKind::kShape,
            "Euler error: prediction is ", pred.rows(), "x", pred.cols(), ", ground truth ",
            gt.rows(), "x", gt.cols());
  ERD_CHECK(gt.rows() > 0, ErrorKind::kShape, "Euler error: no frames to score");
  const Index T = gt.rows();
  const Index D = gt.cols();
  const std::vector<double> g = to_protocol_euler(gt);
  const std::vector<double> p = to_protocol_euler(pred);
  // Dims compared: population std of the ground truth over this window > 1e-4 (protocol
  // 4.4). Filtering on the prediction instead would score a constant prediction as 0.
  std::vector<Index> dims;
  for (Index d = 0; d < D; ++d) {
    double mean = 0.0;
    for (Index t = 0; t < T; ++t) mean += g[static_cast<std::size_t>(t * D + d)];
    mean /= static_cast<double>(T);
    double var = 0.0;
    for (Index t = 0; t < T; ++t) {
      const double x = g[static_cast<std::size_t>(t * D + d)] - mean;
      var += x * x;
    }
    if (std::sqrt(var / static_cast<double>(T)) > 1e-4) dims.push_back(d);
  }
  EulerErrors out;
  out.joints = (D - 3) / 3;
  out.frame.assign(static_cast<std::size_t>(T), 0.0);
  out.joint_sq.assign(static_cast<std::size_t>(T * out.joints), 0.0);
  for (Index t = 0; t < T; ++t) {
    double s = 0.0;
    for (Index d : dims) {
      const double x =
          g[static_cast<std::size_t>(t * D + d)] - p[static_cast<std::size_t>(t * D + d)];
      s += x * x;
      // Dims 0-5 are zero in the ground truth (std 0) and never compared: d >= 6 here.
      out.joint_sq[static_cast<std::size_t>(t * out.joints + (d - 3) / 3)] += x * x;
    }
    out.frame[static_cast<std::size_t>(t)] = std::sqrt(s);
  }
  return out;
}

std::vector<double> euler_frame_errors(const Frames& gt, const Frames& pred) {
  return euler_errors(gt, pred).frame;
}

double cumulative_error(std::span<const double> frame_errors, Index frames) {
  ERD_CHECK(frames >= 1 && frames <= static_cast<Index>(frame_errors.size()),
            ErrorKind::kInvalidArgument, "cumulative_error: horizon of ", frames, " frames, have ",
            frame_errors.size());
  double s = 0.0;
  for (Index t = 0; t < frames; ++t)
    s += frame_errors[static_cast<std::size_t>(t)] * frame_errors[static_cast<std::size_t>(t)];
  return std::sqrt(s);
}

}  // namespace erd::eval
