#include "erd/train/data_parallel.h"

#include "erd/core/dist.h"

namespace erd::train {

Shard shard_of(Index batch) {
  const Index r = dist::rank(), n = dist::size();
  const Index begin = batch * r / n;
  return {begin, batch * (r + 1) / n - begin};
}

double reduce_step(std::span<float> grads, double local_loss, Index local, Index batch) {
  if (dist::size() == 1) return local_loss;
  const double share = static_cast<double>(local) / static_cast<double>(batch);
  const auto s = static_cast<float>(share);
  for (float& g : grads) g *= s;
  dist::allreduce_sum(grads);
  double loss[1] = {local > 0 ? local_loss * share : 0.0};
  dist::allreduce_sum(std::span<double>(loss));
  return loss[0];
}

}  // namespace erd::train
