#include "erd/train/windows.h"

#include <numeric>

#include "erd/core/error.h"

namespace erd::train {

std::vector<char> auto_condition_flags(Index steps, Index ground_truth, Index condition) {
  std::vector<char> flags(static_cast<std::size_t>(steps), 0);
  for (Index t = 0; t < steps; ++t) {
    flags[static_cast<std::size_t>(t)] = t % (ground_truth + condition) >= ground_truth ? 1 : 0;
  }
  return flags;
}

std::vector<Window> make_windows(const data::Streams& streams, const WindowSpec& spec) {
  ERD_CHECK(spec.length >= 1 && spec.stride >= 1 && spec.first >= 0, ErrorKind::kInvalidArgument,
            "windows: length and stride must be >= 1");
  std::vector<Window> out;
  for (Index s = 0; s < streams.count(); ++s) {
    const Index n = streams.frames(s);
    for (Index a = spec.first; a + spec.length + 1 < n; a += spec.stride) out.push_back({s, a});
  }
  return out;
}

std::vector<Index> epoch_order(Index windows, std::uint64_t seed, Index epoch) {
  std::vector<Index> order(static_cast<std::size_t>(windows));
  std::iota(order.begin(), order.end(), Index{0});
  Rng rng = Rng(seed).split("shuffle").split(std::to_string(epoch));
  // Fisher-Yates with our own generator: std::shuffle's use of the engine is unspecified.
  for (Index i = windows - 1; i > 0; --i) {
    std::swap(order[i], order[static_cast<Index>(rng.below(static_cast<std::uint64_t>(i + 1)))]);
  }
  return order;
}

void fill_batch(const data::Streams& streams, const std::vector<Window>& windows,
                const std::vector<Index>& order, Index begin, Index batch, const WindowSpec& spec,
                double noise_std, double posture_std, std::uint64_t seed, Index epoch, float* x,
                float* y) {
  ERD_CHECK(begin >= 0 && begin + batch <= static_cast<Index>(order.size()),
            ErrorKind::kInvalidArgument, "fill_batch: windows [", begin, ", ", begin + batch,
            ") outside the epoch of ", order.size());
  const Index D = streams.dims();
  const Index L = spec.length;
  std::vector<float> rows(static_cast<std::size_t>((L + 1) * D));
  for (Index b = 0; b < batch; ++b) {
    const Window& w = windows[order[begin + b]];
    streams.read(w.stream, w.start, L + 1, rows.data());
    if (posture_std > 0.0) {
      // A stream of its own, so that the curriculum noise is the same with and without it.
      Rng jitter =
          Rng(seed).split("posture").split(std::to_string(epoch) + "/" + std::to_string(begin + b));
      for (Index d = 0; d < D; ++d) {
        const auto offset = static_cast<float>(posture_std * jitter.normal());
        for (Index t = 0; t <= L; ++t) rows[static_cast<std::size_t>(t * D + d)] += offset;
      }
    }
    // Noise of window (epoch, position in the shuffled order): independent of batch size.
    Rng rng =
        Rng(seed).split("noise").split(std::to_string(epoch) + "/" + std::to_string(begin + b));
    for (Index t = 0; t < L; ++t) {
      const float* in = rows.data() + t * D;
      const float* out = in + D;
      float* xr = x + (t * batch + b) * D;
      float* yr = y + (t * batch + b) * D;
      const bool noisy = noise_std > 0.0 && rng.uniform() < 0.5;
      for (Index d = 0; d < D; ++d) {
        xr[d] = in[d] + (noisy ? static_cast<float>(noise_std * rng.normal()) : 0.0f);
        yr[d] = out[d];
      }
    }
  }
}

}  // namespace erd::train
