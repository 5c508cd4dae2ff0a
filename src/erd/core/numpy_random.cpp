#include "erd/core/numpy_random.h"

#include "erd/core/error.h"

namespace erd {

std::uint64_t NumpyRandomState::next64() {
  const std::uint64_t high = next32();
  const std::uint64_t low = next32();
  return (high << 32) | low;
}

std::int64_t NumpyRandomState::randint(std::int64_t low, std::int64_t high) {
  ERD_CHECK(high > low, ErrorKind::kInvalidArgument, "randint: high (", high,
            ") must be greater than low (", low, ")");
  // The largest offset; computed unsigned so that the full int64 range does not overflow.
  const std::uint64_t range =
      static_cast<std::uint64_t>(high) - static_cast<std::uint64_t>(low) - 1u;
  if (range == 0) return low;  // numpy returns without drawing
  std::uint64_t mask = range;
  mask |= mask >> 1;
  mask |= mask >> 2;
  mask |= mask >> 4;
  mask |= mask >> 8;
  mask |= mask >> 16;
  mask |= mask >> 32;
  std::uint64_t v = 0;
  if (range <= 0xFFFFFFFFull) {
    if (range == 0xFFFFFFFFull) {
      v = next32();
    } else {
      // Masked rejection: each failed try consumes one 32-bit output.
      do {
        v = next32() & mask;
      } while (v > range);
    }
  } else if (range == ~0ull) {
    v = next64();
  } else {
    do {
      v = next64() & mask;
    } while (v > range);
  }
  return static_cast<std::int64_t>(static_cast<std::uint64_t>(low) + v);
}

}  // namespace erd
