// The shared gradient check of docs/style.md 2: central differences in double with eps 1e-6,
// passing when |analytic - numeric| <= 1e-5 + 1e-4 |numeric| for every checked element.
// For large tensors a seeded sample of max_checks elements is checked.
#pragma once

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "erd/core/types.h"
#include "erd/nn/param_store.h"

namespace erd::testing {

inline void expect_gradient(const std::string& name, std::vector<double>& x,
                            const std::vector<double>& analytic,
                            const std::function<double()>& loss, Index max_checks = 400,
                            unsigned seed = 1) {
  ASSERT_EQ(x.size(), analytic.size()) << name;
  std::vector<std::size_t> idx(x.size());
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
  if (static_cast<Index>(idx.size()) > max_checks) {
    std::mt19937 gen(seed);
    std::shuffle(idx.begin(), idx.end(), gen);
    idx.resize(static_cast<std::size_t>(max_checks));
  }
  constexpr double kEps = 1e-6;
  int failures = 0;
  for (std::size_t i : idx) {
    const double keep = x[i];
    x[i] = keep + kEps;
    const double up = loss();
    x[i] = keep - kEps;
    const double down = loss();
    x[i] = keep;
    const double numeric = (up - down) / (2 * kEps);
    if (std::abs(analytic[i] - numeric) > 1e-5 + 1e-4 * std::abs(numeric) && failures++ < 5) {
      ADD_FAILURE() << name << "[" << i << "]: analytic " << analytic[i] << ", numeric " << numeric;
    }
  }
  EXPECT_EQ(failures, 0) << name;
}

inline std::vector<double> random_vector(std::size_t n, std::mt19937& gen, double scale = 1.0) {
  std::uniform_real_distribution<double> u(-scale, scale);
  std::vector<double> v(n);
  for (auto& x : v) x = u(gen);
  return v;
}

inline double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += a[i] * b[i];
  return s;
}

// For whole float models (the ops are checked in double above): the analytic gradient along
// `trials` random directions of the parameters against central differences of the loss with
// eps 1e-3, passing within rtol |numeric| + 1e-4. `loss()` runs forward and loss; `backward()`
// adds the gradient of the last loss into params.grads(). With `tensors`, the directions move
// only those tensors (by name), so that a small tensor is checked on its own.
inline void expect_directional_gradients(nn::ParamStore& params,
                                         const std::function<double()>& loss,
                                         const std::function<void()>& backward, std::mt19937& gen,
                                         int trials = 4, double rtol = 2e-2,
                                         const std::vector<std::string>& tensors = {}) {
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  std::vector<char> moved(params.params().size(), tensors.empty() ? 1 : 0);
  for (const auto& name : tensors) {
    const auto& e = params.entry(*params.find(name));
    std::fill(moved.begin() + e.offset, moved.begin() + e.offset + e.size, 1);
  }
  for (int trial = 0; trial < trials; ++trial) {
    params.zero_grads();
    loss();
    backward();
    auto p = params.params();
    const auto g = params.grads();
    std::vector<float> dir(p.size(), 0.0f);
    double analytic = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (!moved[i]) continue;
      dir[i] = u(gen);
      analytic += static_cast<double>(dir[i]) * g[i];
    }
    const std::vector<float> saved(p.begin(), p.end());
    const float eps = 1e-3f;
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = saved[i] + eps * dir[i];
    const double up = loss();
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = saved[i] - eps * dir[i];
    const double down = loss();
    std::copy(saved.begin(), saved.end(), p.begin());
    const double numeric = (up - down) / (2.0 * eps);
    EXPECT_NEAR(analytic, numeric, rtol * std::abs(numeric) + 1e-4) << "trial " << trial;
  }
}

}  // namespace erd::testing
