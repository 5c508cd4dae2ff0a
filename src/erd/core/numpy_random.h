// File: core/numpy_random.h
//
// numpy's legacy `RandomState` re-created exactly, as far as the evaluation protocol needs
// it: MT19937 seeded from a 32-bit integer and the masked-rejection `randint(low, high)`
// of numpy's int64 path (docs/spec/protocol.md 2.3). The legacy stream is frozen by numpy's
// compatibility policy (NEP 19), so these numbers equal any numpy version's.
//
//   NumpyRandomState gen(1234567890);
//   int64_t s0 = gen.randint(16, 1350);   // 1087, the first walking test window
//
// This is not the project's general RNG (that is erd::Rng); it exists to reproduce the
// reference's test windows digit for digit.
#pragma once

#include <cstdint>
#include <random>

namespace erd {

class NumpyRandomState {
 public:
  explicit NumpyRandomState(std::uint32_t seed) : mt_(seed) {}

  std::uint32_t next32() { return static_cast<std::uint32_t>(mt_()); }
  // Two 32-bit outputs, the first as the high word (numpy's random_bounded_uint64).
  std::uint64_t next64();

  // Integer in [low, high), as numpy.random.RandomState.randint(low, high) with Python
  // ints; throws kInvalidArgument when high <= low, as numpy raises ValueError.
  std::int64_t randint(std::int64_t low, std::int64_t high);

 private:
  // std::mt19937's seeding recurrence is MT19937's init_genrand, which numpy also uses.
  std::mt19937 mt_;
};

}  // namespace erd
