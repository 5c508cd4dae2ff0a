// File: core/rng.h
//
// The project's random generator: PCG32 (O'Neill 2014, the pcg32 "XSH RR" variant) with
// our own uniform and normal samplers, so the same seed gives the same numbers with every
// compiler and standard library (std::normal_distribution does not). Every function that
// draws takes an Rng&; there is no global generator. Independent streams for different
// purposes come from one seed by name, so adding draws in one place leaves the others
// unchanged:
//
//   Rng root(seed);
//   Rng init = root.split("init"), noise = root.split("noise");
#pragma once

#include <cstdint>
#include <string_view>

namespace erd {

class Rng {
 public:
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0);

  std::uint32_t next32();
  double uniform();  // [0, 1), 53 random bits
  double uniform(double lo, double hi);
  double normal();                       // standard normal (Box-Muller)
  std::uint64_t below(std::uint64_t n);  // uniform integer in [0, n), unbiased

  // A generator for one purpose, determined by this generator's seed and the name only.
  Rng split(std::string_view purpose) const;

  std::uint64_t seed() const { return seed_; }
  std::uint64_t stream() const { return stream_; }

 private:
  std::uint64_t seed_;
  std::uint64_t stream_;
  std::uint64_t state_ = 0;
  std::uint64_t inc_ = 0;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace erd
