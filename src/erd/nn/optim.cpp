#include "erd/nn/optim.h"

#include <cmath>

#include "erd/core/error.h"

namespace erd::nn {

double global_norm(std::span<const float> g) {
  double s = 0.0;
  for (float v : g) s += static_cast<double>(v) * v;
  return std::sqrt(s);
}

double clip_global_norm(std::span<float> g, double max_norm) {
  const double norm = global_norm(g);
  if (norm >= max_norm && norm > 0.0) {
    const auto scale = static_cast<float>(max_norm / norm);
    for (float& v : g) v *= scale;
  }
  return norm;
}

void SgdMomentum::step(std::span<float> params, std::span<const float> grads, double lr) {
  ERD_CHECK(params.size() == grads.size(), ErrorKind::kShape, "SGD: ", params.size(),
            " parameters, ", grads.size(), " gradients");
  if (velocity.size() != params.size()) velocity.assign(params.size(), 0.0f);
  const auto mu = static_cast<float>(momentum);
  const auto rate = static_cast<float>(lr);
  for (std::size_t k = 0; k < params.size(); ++k) {
    velocity[k] = mu * velocity[k] - rate * grads[k];
    params[k] += velocity[k];
  }
}

void Adam::step(std::span<float> params, std::span<const float> grads, double lr) {
  ERD_CHECK(params.size() == grads.size(), ErrorKind::kShape, "Adam: ", params.size(),
            " parameters, ", grads.size(), " gradients");
  if (m.size() != params.size()) {
    m.assign(params.size(), 0.0f);
    v.assign(params.size(), 0.0f);
  }
  ++t;
  const double c1 = 1.0 - std::pow(beta1, static_cast<double>(t));
  const double c2 = 1.0 - std::pow(beta2, static_cast<double>(t));
  const auto b1 = static_cast<float>(beta1);
  const auto b2 = static_cast<float>(beta2);
  const auto step = static_cast<float>(lr * std::sqrt(c2) / c1);
  const auto e = static_cast<float>(eps * std::sqrt(c2));
  for (std::size_t k = 0; k < params.size(); ++k) {
    m[k] = b1 * m[k] + (1.0f - b1) * grads[k];
    v[k] = b2 * v[k] + (1.0f - b2) * grads[k] * grads[k];
    params[k] -= step * m[k] / (std::sqrt(v[k]) + e);
  }
}

double StepSchedule::at(long long iteration) const {
  double lr = base;
  for (const auto& [at_iteration, factor] : boundaries) {
    if (iteration > at_iteration) lr *= factor;
  }
  return lr;
}

}  // namespace erd::nn
