#include "erd/nn/lstm.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/nn/gradcheck.h"

namespace erd::nn {
namespace {

using erd::testing::dot;
using erd::testing::expect_gradient;
using erd::testing::random_vector;

struct Case {
  Index T, B, D, H;
  bool peep, initial_state;
};

double sigmoid(double v) { return 1 / (1 + std::exp(-v)); }

TEST(Lstm, OneStepMatchesTheCellEquationsWrittenOut) {
  // H = 1, D = 1: every gate is a scalar.
  const std::vector<double> w_ih = {0.1, 0.2, 0.3, 0.4}, w_hh = {0.5, 0.6, 0.7, 0.8},
                            b = {0.01, 0.02, 0.03, 0.04}, peep = {0.3, -0.2, 0.1};
  const double x = 0.7, h0 = -0.4, c0 = 0.9;
  std::vector<double> gates(4), c(1), tc(1), h(1);
  lstm_forward<double>(&x, {w_ih.data(), w_hh.data(), b.data(), peep.data()}, 1, 1, 1, 1, &h0, &c0,
                       {gates.data(), c.data(), tc.data(), h.data()});
  const double i = sigmoid(0.1 * x + 0.5 * h0 + 0.3 * c0 + 0.01);
  const double f = sigmoid(0.2 * x + 0.6 * h0 - 0.2 * c0 + 0.02);
  const double g = std::tanh(0.3 * x + 0.7 * h0 + 0.03);
  const double cn = f * c0 + i * g;
  const double o = sigmoid(0.4 * x + 0.8 * h0 + 0.1 * cn + 0.04);
  EXPECT_NEAR(c[0], cn, 1e-14);
  EXPECT_NEAR(h[0], o * std::tanh(cn), 1e-14);
}

TEST(Lstm, GradientsMatchFiniteDifferences) {
  const Case cases[] = {{3, 2, 5, 4, true, false},
                        {4, 3, 2, 3, false, true},
                        {1, 1, 3, 2, true, true},
                        {5, 2, 3, 1, true, true}};
  unsigned seed = 10;
  for (const Case& k : cases) {
    std::mt19937 gen(++seed);
    const Index G = 4 * k.H;
    auto x = random_vector(k.T * k.B * k.D, gen);
    auto w_ih = random_vector(G * k.D, gen, 0.5), w_hh = random_vector(G * k.H, gen, 0.5),
         b = random_vector(G, gen, 0.5), peep = random_vector(3 * k.H, gen, 0.5);
    auto h0 = random_vector(k.B * k.H, gen), c0 = random_vector(k.B * k.H, gen);
    const auto R = random_vector(k.T * k.B * k.H, gen);
    std::vector<double> gates(k.T * k.B * G), c(k.T * k.B * k.H), tc(c.size()), h(c.size());
    const LstmCache<double> cache{gates.data(), c.data(), tc.data(), h.data()};
    auto params = [&] {
      return LstmParams<double>{w_ih.data(), w_hh.data(), b.data(), k.peep ? peep.data() : nullptr};
    };
    const double* h0p = k.initial_state ? h0.data() : nullptr;
    const double* c0p = k.initial_state ? c0.data() : nullptr;
    auto loss = [&] {
      lstm_forward<double>(x.data(), params(), k.T, k.B, k.D, k.H, h0p, c0p, cache);
      return dot(h, R);
    };
    loss();
    std::vector<double> dx(x.size()), dw_ih(w_ih.size()), dw_hh(w_hh.size()), db(b.size()),
        dpeep(peep.size()), scratch(lstm_scratch_size(k.T, k.B, k.H));
    lstm_backward<double>(
        R.data(), x.data(), params(), k.T, k.B, k.D, k.H, h0p, c0p, cache, 0.0, 0, scratch.data(),
        {dw_ih.data(), dw_hh.data(), db.data(), k.peep ? dpeep.data() : nullptr}, dx.data());
    const std::string name = "T" + std::to_string(k.T) + "B" + std::to_string(k.B) + " ";
    expect_gradient(name + "dx", x, dx, loss);
    expect_gradient(name + "dw_ih", w_ih, dw_ih, loss);
    expect_gradient(name + "dw_hh", w_hh, dw_hh, loss);
    expect_gradient(name + "db", b, db, loss);
    if (k.peep) expect_gradient(name + "dpeep", peep, dpeep, loss);
  }
}

TEST(Lstm, RecurrentClipBoundsTheCarriedGradient) {
  // With a tiny clip the gradient reaching step 0 shrinks; the last step is unchanged.
  const Index T = 4, B = 1, D = 2, H = 3, G = 12;
  std::mt19937 gen(3);
  auto x = random_vector(T * B * D, gen), w_ih = random_vector(G * D, gen, 2.0),
       w_hh = random_vector(G * H, gen, 2.0), b = random_vector(G, gen);
  const auto R = random_vector(T * B * H, gen, 10.0);
  std::vector<double> gates(T * B * G), c(T * B * H), tc(c.size()), h(c.size());
  const LstmCache<double> cache{gates.data(), c.data(), tc.data(), h.data()};
  const LstmParams<double> p{w_ih.data(), w_hh.data(), b.data(), nullptr};
  lstm_forward<double>(x.data(), p, T, B, D, H, nullptr, nullptr, cache);
  auto dx_with = [&](double clip) {
    std::vector<double> dx(x.size()), a(w_ih.size()), bb(w_hh.size()), cc(b.size()),
        s(lstm_scratch_size(T, B, H));
    lstm_backward<double>(R.data(), x.data(), p, T, B, D, H, nullptr, nullptr, cache, clip, 0,
                          s.data(), {a.data(), bb.data(), cc.data(), nullptr}, dx.data());
    return dx;
  };
  const auto free = dx_with(0.0), clipped = dx_with(1e-3);
  for (Index d = 0; d < D; ++d) EXPECT_DOUBLE_EQ(free[(T - 1) * D + d], clipped[(T - 1) * D + d]);
  EXPECT_LT(std::abs(clipped[0]), std::abs(free[0]));
}

TEST(Lstm, TruncatedBpttIsTheGradientOfTheLastStepsFromAFixedState) {
  // Theano's truncate_gradient = K: the gradient of L = sum(h * R) where the first T - K
  // steps run with fixed weights and inputs, and the last K steps start from their state as
  // a constant. So finite differences of a two-part forward: steps [0, T-K) once, with the
  // unperturbed parameters; steps [T-K, T) from that state, with the perturbed ones.
  const Index T = 6, B = 2, D = 3, H = 2, G = 8, K = 4, first = T - K;
  std::mt19937 gen(21);
  auto x = random_vector(T * B * D, gen), w_ih = random_vector(G * D, gen, 0.5),
       w_hh = random_vector(G * H, gen, 0.5), b = random_vector(G, gen, 0.5),
       peep = random_vector(3 * H, gen, 0.5), h0 = random_vector(B * H, gen),
       c0 = random_vector(B * H, gen);
  const auto R = random_vector(T * B * H, gen);
  auto params = [&] { return LstmParams<double>{w_ih.data(), w_hh.data(), b.data(), peep.data()}; };
  std::vector<double> gates(T * B * G), c(T * B * H), tc(c.size()), h(c.size());
  const LstmCache<double> cache{gates.data(), c.data(), tc.data(), h.data()};
  lstm_forward<double>(x.data(), params(), T, B, D, H, h0.data(), c0.data(), cache);
  const std::vector<double> h_start(h.begin() + (first - 1) * B * H, h.begin() + first * B * H),
      c_start(c.begin() + (first - 1) * B * H, c.begin() + first * B * H);
  std::vector<double> x_late(x.begin() + first * B * D, x.end());
  auto late_loss = [&] {
    std::vector<double> g2(K * B * G), c2(K * B * H), t2(c2.size()), h2(c2.size());
    lstm_forward<double>(x_late.data(), params(), K, B, D, H, h_start.data(), c_start.data(),
                         {g2.data(), c2.data(), t2.data(), h2.data()});
    double s = 0.0;
    for (std::size_t i = 0; i < h2.size(); ++i) s += h2[i] * R[first * B * H + i];
    return s;
  };
  std::vector<double> dx(x.size()), dw_ih(w_ih.size()), dw_hh(w_hh.size()), db(b.size()),
      dpeep(peep.size()), scratch(lstm_scratch_size(T, B, H));
  lstm_backward<double>(R.data(), x.data(), params(), T, B, D, H, h0.data(), c0.data(), cache, 0.0,
                        K, scratch.data(), {dw_ih.data(), dw_hh.data(), db.data(), dpeep.data()},
                        dx.data());
  for (Index i = 0; i < first * B * D; ++i) EXPECT_EQ(dx[i], 0.0) << i;
  std::vector<double> dx_late(dx.begin() + first * B * D, dx.end());
  expect_gradient("dx (kept steps)", x_late, dx_late, late_loss);
  expect_gradient("dw_ih", w_ih, dw_ih, late_loss);
  expect_gradient("dw_hh", w_hh, dw_hh, late_loss);
  expect_gradient("db", b, db, late_loss);
  expect_gradient("dpeep", peep, dpeep, late_loss);
  // Truncation at or beyond the window is full BPTT, bit for bit.
  auto full = [&](Index truncate) {
    std::vector<double> a(x.size()), w1(w_ih.size()), w2(w_hh.size()), bb(b.size()),
        pp(peep.size()), s(lstm_scratch_size(T, B, H));
    lstm_backward<double>(R.data(), x.data(), params(), T, B, D, H, h0.data(), c0.data(), cache,
                          0.0, truncate, s.data(), {w1.data(), w2.data(), bb.data(), pp.data()},
                          a.data());
    return std::make_pair(a, w2);
  };
  EXPECT_EQ(full(0), full(T));
  EXPECT_EQ(full(0), full(T + 5));
}

}  // namespace
}  // namespace erd::nn
