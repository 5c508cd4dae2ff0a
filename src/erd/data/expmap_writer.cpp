#include "erd/data/expmap_writer.h"

#include <charconv>

#include "erd/core/error.h"

namespace erd::data {

std::string format_expmap_text(const Frames& frames, int decimals) {
  ERD_CHECK(decimals >= 0 && decimals <= 9, ErrorKind::kInvalidArgument,
            "format_expmap_text: decimals = ", decimals);
  std::string out;
  out.reserve(static_cast<std::size_t>(frames.rows() * frames.cols() * (decimals + 4)));
  char buf[64];
  for (Index t = 0; t < frames.rows(); ++t) {
    for (Index d = 0; d < frames.cols(); ++d) {
      const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, static_cast<double>(frames(t, d)),
                                           std::chars_format::fixed, decimals);
      ERD_CHECK(ec == std::errc(), ErrorKind::kNumeric, "format_expmap_text: value ", frames(t, d),
                " does not fit (frame ", t, ", dim ", d, ")");
      out.append(buf, end);
      out += d + 1 == frames.cols() ? '\n' : ',';
    }
  }
  return out;
}

}  // namespace erd::data
