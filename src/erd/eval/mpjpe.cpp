#include "erd/eval/mpjpe.h"

#include "erd/core/error.h"
#include "erd/kinematics/forward_kinematics.h"

namespace erd::eval {

std::vector<double> mpjpe_frame_errors(const Frames& gt, const Frames& pred) {
  ERD_CHECK(gt.rows() == pred.rows() && gt.cols() == pred.cols(), ErrorKind::kShape,
            "MPJPE: prediction is ", pred.rows(), "x", pred.cols(), ", ground truth ", gt.rows(),
            "x", gt.cols());
  ERD_CHECK(gt.cols() == kinematics::kH36mDims, ErrorKind::kShape, "MPJPE: frames have ",
            gt.cols(), " dims, expected ", kinematics::kH36mDims);
  const kinematics::Skeleton& skeleton = kinematics::h36m_skeleton();
  std::vector<double> e(static_cast<std::size_t>(gt.rows()));
  for (Index t = 0; t < gt.rows(); ++t) {
    const auto g = kinematics::joint_positions_root_relative(skeleton, gt.row(t));
    const auto p = kinematics::joint_positions_root_relative(skeleton, pred.row(t));
    double s = 0.0;
    for (const int j : kMpjpeJoints) s += (g[j] - p[j]).norm();
    e[static_cast<std::size_t>(t)] = s / static_cast<double>(kMpjpeJoints.size());
  }
  return e;
}

}  // namespace erd::eval
