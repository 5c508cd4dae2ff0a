#include "erd/eval/pck.h"

#include "erd/core/error.h"

namespace erd::eval {

std::vector<double> pck_radii() {
  std::vector<double> r;
  for (int k = 0; k <= 50; ++k) r.push_back(0.01 * k);
  return r;
}

void PckAccumulator::add(Index slot, const Eigen::Vector2d& predicted, const Eigen::Vector2d& truth,
                         double normaliser) {
  ERD_CHECK(slot >= 0 && slot < static_cast<Index>(errors_.size()), ErrorKind::kInvalidArgument,
            "pck: slot ", slot, " of ", errors_.size());
  ERD_CHECK(normaliser > 0, ErrorKind::kInvalidArgument, "pck: the normaliser must be positive");
  errors_[static_cast<std::size_t>(slot)].push_back((predicted - truth).norm() / normaliser);
}

std::vector<double> PckAccumulator::curve(const std::vector<double>& radii,
                                          const std::vector<Index>& slots) const {
  std::vector<Index> use = slots;
  if (use.empty())
    for (Index k = 0; k < static_cast<Index>(errors_.size()); ++k) use.push_back(k);
  std::vector<double> out(radii.size(), 0.0);
  Index n = 0;
  for (Index k : use) {
    for (double e : errors_.at(static_cast<std::size_t>(k))) {
      ++n;
      for (std::size_t r = 0; r < radii.size(); ++r) out[r] += e <= radii[r];
    }
  }
  for (double& v : out) v = n > 0 ? v / static_cast<double>(n) : 0.0;
  return out;
}

Index PckAccumulator::count() const {
  Index n = 0;
  for (const auto& e : errors_) n += static_cast<Index>(e.size());
  return n;
}

}  // namespace erd::eval
