#include "erd/nn/scg.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "erd/core/error.h"

namespace erd::nn {
namespace {

double dot(std::span<const double> a, std::span<const double> b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

}  // namespace

ScgResult scg_minimize(const ScgObjective& f, std::vector<double>& x, const ScgOptions& options) {
  ERD_CHECK(options.cycles >= 0, ErrorKind::kInvalidArgument, "scg: cycles must be >= 0");
  constexpr double kSigma0 = 1e-4, kBetaMin = 1e-15, kBetaMax = 1e100;
  const std::size_t n = x.size();
  std::vector<double> grad_new(n), grad_old(n), d(n), probe(n), grad_probe(n), x_new(n);
  ScgResult result;
  double f_old = f(x, grad_new);
  ERD_CHECK(std::isfinite(f_old), ErrorKind::kNumeric,
            "scg: the objective is not finite at the "
            "starting point");
  result.first_value = result.value = f_old;
  for (std::size_t i = 0; i < n; ++i) d[i] = -grad_new[i];
  bool success = true;
  Index n_success = 0;
  double beta = 1.0, mu = 0.0, kappa = 0.0, theta = 0.0;
  for (Index cycle = 1; cycle <= options.cycles; ++cycle) {
    result.cycles = cycle;
    if (success) {
      mu = dot(d, grad_new);
      if (mu >= 0.0) {
        for (std::size_t i = 0; i < n; ++i) d[i] = -grad_new[i];
        mu = dot(d, grad_new);
      }
      kappa = dot(d, d);
      if (kappa < std::numeric_limits<double>::epsilon()) {
        result.converged = true;
        return result;
      }
      const double sigma = kSigma0 / std::sqrt(kappa);
      for (std::size_t i = 0; i < n; ++i) probe[i] = x[i] + sigma * d[i];
      f(probe, grad_probe);
      theta = 0.0;
      for (std::size_t i = 0; i < n; ++i) theta += d[i] * (grad_probe[i] - grad_new[i]);
      theta /= sigma;
    }
    // Make the local quadratic model positive definite (Moller's scale).
    double delta = theta + beta * kappa;
    if (delta <= 0.0) {
      delta = beta * kappa;
      beta -= theta / kappa;
    }
    const double alpha = -mu / delta;
    for (std::size_t i = 0; i < n; ++i) x_new[i] = x[i] + alpha * d[i];
    const double f_new = f(x_new, {});
    // Ratio of the actual to the predicted decrease; a non-finite value is a rejection.
    double comparison = 2.0 * (f_new - f_old) / (alpha * mu);
    if (!std::isfinite(comparison)) comparison = -1.0;
    success = comparison >= 0.0;
    if (success) {
      double step = 0.0;
      for (std::size_t i = 0; i < n; ++i) step = std::max(step, std::abs(alpha * d[i]));
      x.swap(x_new);
      ++n_success;
      const double change = std::abs(f_new - f_old);
      result.value = f_new;
      if (step < options.tol_x && change < options.tol_f) {
        result.converged = true;
        return result;
      }
      f_old = f_new;
      grad_old.swap(grad_new);
      f(x, grad_new);
      if (dot(grad_new, grad_new) == 0.0) {
        result.converged = true;
        return result;
      }
    }
    if (comparison < 0.25) beta = std::min(4.0 * beta, kBetaMax);
    if (comparison > 0.75) beta = std::max(0.5 * beta, kBetaMin);
    if (n_success == static_cast<Index>(n)) {
      for (std::size_t i = 0; i < n; ++i) d[i] = -grad_new[i];
      n_success = 0;
    } else if (success) {
      double gamma = 0.0;
      for (std::size_t i = 0; i < n; ++i) gamma += (grad_old[i] - grad_new[i]) * grad_new[i];
      gamma /= mu;
      for (std::size_t i = 0; i < n; ++i) d[i] = gamma * d[i] - grad_new[i];
    }
  }
  return result;
}

}  // namespace erd::nn
