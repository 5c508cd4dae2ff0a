#include "erd/nn/loss.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "erd/core/error.h"

namespace erd::nn {

template <typename T>
double euclidean_loss(const T* y, const T* target, Index steps, Index B, Index D, T* dy) {
  const Index n = steps * B * D;
  const double scale = 1.0 / static_cast<double>(B);
  double sum = 0.0;
  for (Index k = 0; k < n; ++k) {
    const double e = static_cast<double>(y[k]) - static_cast<double>(target[k]);
    sum += e * e;
    dy[k] = static_cast<T>(2.0 * scale * e);
  }
  return sum * scale;
}

template <typename T>
double gmm_loss(const T* y, const T* target, Index steps, Index B, Index D, const GmmConfig& config,
                T* dy) {
  const Index K = config.components;
  const Index O = gmm_output_size(K, D);
  const double scale = 1.0 / static_cast<double>(B);
  const double log_2pi = std::log(2.0 * std::numbers::pi);
  std::vector<double> log_pi(static_cast<std::size_t>(K));
  std::vector<double> log_joint(static_cast<std::size_t>(K));
  double total = 0.0;
  for (Index r = 0; r < steps * B; ++r) {
    const T* row = y + r * O;
    const T* logits = row;
    const T* mu = row + K;
    const T* s = row + K + K * D;
    const T* x = target + r * D;
    T* drow = dy + r * O;
    // log softmax of the logits.
    double lmax = logits[0];
    for (Index k = 1; k < K; ++k) lmax = std::max(lmax, static_cast<double>(logits[k]));
    double lsum = 0.0;
    for (Index k = 0; k < K; ++k) lsum += std::exp(logits[k] - lmax);
    for (Index k = 0; k < K; ++k) log_pi[k] = logits[k] - lmax - std::log(lsum);
    // log pi_k + log N_k.
    for (Index k = 0; k < K; ++k) {
      double ll = 0.0;
      for (Index d = 0; d < D; ++d) {
        const double var = std::exp(static_cast<double>(s[k * D + d])) + config.variance_pad;
        const double e = static_cast<double>(x[d]) - mu[k * D + d];
        ll += std::log(var) + e * e / var;
      }
      log_joint[k] = log_pi[k] - 0.5 * (ll + static_cast<double>(D) * log_2pi);
    }
    const double jmax = *std::max_element(log_joint.begin(), log_joint.end());
    double jsum = 0.0;
    for (Index k = 0; k < K; ++k) jsum += std::exp(log_joint[k] - jmax);
    const double log_lik = jmax + std::log(jsum);
    total -= log_lik;
    // Responsibilities gamma_k = p(k | x); d(-log L)/d logit_k = pi_k - gamma_k, and each
    // component's terms are weighted by gamma_k.
    for (Index k = 0; k < K; ++k) {
      const double gamma = std::exp(log_joint[k] - log_lik);
      drow[k] = static_cast<T>(scale * (std::exp(log_pi[k]) - gamma));
      for (Index d = 0; d < D; ++d) {
        const double ev = std::exp(static_cast<double>(s[k * D + d]));
        const double var = ev + config.variance_pad;
        const double e = static_cast<double>(x[d]) - mu[k * D + d];
        drow[K + k * D + d] = static_cast<T>(scale * gamma * (-e / var));
        // d/dvar of 0.5 (log var + e^2/var) = 0.5 (1/var - e^2/var^2); dvar/ds = exp(s).
        drow[K + K * D + k * D + d] =
            static_cast<T>(scale * gamma * 0.5 * (1.0 / var - e * e / (var * var)) * ev);
      }
    }
  }
  return total * scale;
}

namespace {
template <typename T>
std::vector<double> mixture_weights(const T* logits, Index K, double temperature = 1.0) {
  double lmax = logits[0];
  for (Index k = 1; k < K; ++k) lmax = std::max(lmax, static_cast<double>(logits[k]));
  std::vector<double> w(static_cast<std::size_t>(K));
  double sum = 0.0;
  for (Index k = 0; k < K; ++k) sum += w[k] = std::exp((logits[k] - lmax) / temperature);
  for (double& v : w) v /= sum;
  return w;
}
}  // namespace

template <typename T>
void gmm_most_probable_mean(const T* y, Index D, const GmmConfig& config, T* frame) {
  const Index K = config.components;
  const auto w = mixture_weights(y, K);
  const Index best = std::max_element(w.begin(), w.end()) - w.begin();
  std::copy(y + K + best * D, y + K + (best + 1) * D, frame);
}

template <typename T>
void gmm_sample(const T* y, Index D, const GmmConfig& config, double u, const double* normals,
                T* frame, GmmTemperature temperature) {
  ERD_CHECK(temperature.mixture > 0.0 && temperature.variance >= 0.0, ErrorKind::kInvalidArgument,
            "GMM sampling: temperature ", temperature.mixture, " (mixture) and ",
            temperature.variance, " (variance): expected > 0 and >= 0");
  const Index K = config.components;
  const auto w = mixture_weights(y, K, temperature.mixture);
  Index k = 0;
  for (double acc = w[0]; k + 1 < K && u >= acc; acc += w[++k]) {
  }
  for (Index d = 0; d < D; ++d) {
    const double var =
        (std::exp(static_cast<double>(y[K + K * D + k * D + d])) + config.variance_pad) *
        temperature.variance;
    frame[d] = static_cast<T>(y[K + k * D + d] + std::sqrt(var) * normals[d]);
  }
}

template double euclidean_loss<float>(const float*, const float*, Index, Index, Index, float*);
template double euclidean_loss<double>(const double*, const double*, Index, Index, Index, double*);
template double gmm_loss<float>(const float*, const float*, Index, Index, Index, const GmmConfig&,
                                float*);
template double gmm_loss<double>(const double*, const double*, Index, Index, Index,
                                 const GmmConfig&, double*);
template void gmm_most_probable_mean<float>(const float*, Index, const GmmConfig&, float*);
template void gmm_most_probable_mean<double>(const double*, Index, const GmmConfig&, double*);
template void gmm_sample<float>(const float*, Index, const GmmConfig&, double, const double*,
                                float*, GmmTemperature);
template void gmm_sample<double>(const double*, Index, const GmmConfig&, double, const double*,
                                 double*, GmmTemperature);

}  // namespace erd::nn
