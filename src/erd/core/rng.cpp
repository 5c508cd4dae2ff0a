#include "erd/core/rng.h"

#include <cmath>
#include <numbers>

namespace erd {

Rng::Rng(std::uint64_t seed, std::uint64_t stream) : seed_(seed), stream_(stream) {
  // pcg32_srandom_r.
  inc_ = (stream << 1u) | 1u;
  next32();
  state_ += seed;
  next32();
}

std::uint32_t Rng::next32() {
  const std::uint64_t old = state_;
  state_ = old * 6364136223846793005ull + inc_;
  const auto xorshifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
  const auto rot = static_cast<std::uint32_t>(old >> 59u);
  return (xorshifted >> rot) | (xorshifted << ((32u - rot) & 31u));
}

double Rng::uniform() {
  const std::uint64_t hi = next32() >> 5;  // 27 bits
  const std::uint64_t lo = next32() >> 6;  // 26 bits
  return static_cast<double>((hi << 26) | lo) * (1.0 / 9007199254740992.0);
}

double Rng::uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

double Rng::normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  double u = 0.0;
  do {
    u = uniform();
  } while (u <= 0.0);
  const double v = uniform();
  const double r = std::sqrt(-2.0 * std::log(u));
  spare_ = r * std::sin(2.0 * std::numbers::pi * v);
  has_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * v);
}

std::uint64_t Rng::below(std::uint64_t n) {
  if (n <= 1) return 0;
  // Rejection on 64-bit draws keeps every value equally likely.
  const std::uint64_t limit = ~0ull - (~0ull % n);
  std::uint64_t x = 0;
  do {
    x = (static_cast<std::uint64_t>(next32()) << 32) | next32();
  } while (x >= limit);
  return x % n;
}

Rng Rng::split(std::string_view purpose) const {
  // FNV-1a of the name picks the stream; the seed is kept, so streams are independent
  // sequences of the same generator family.
  std::uint64_t h = 1469598103934665603ull ^ stream_;
  for (char c : purpose) {
    h ^= static_cast<unsigned char>(c);
    h *= 1099511628211ull;
  }
  return Rng(seed_, h);
}

}  // namespace erd
