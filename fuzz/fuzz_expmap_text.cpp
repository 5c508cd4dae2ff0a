// Exp-map motion text (data/expmap_reader.h), any column count. What parses is written with
// 9 decimals, parsed again and written again: the two texts are equal and the values agree
// to the written precision.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "erd/data/expmap_reader.h"
#include "erd/data/expmap_writer.h"

#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  Frames first;
  try {
    first = data::parse_expmap_text(text, "fuzz.txt", -1);
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
    return 0;
  }
  FUZZ_ASSERT(first.rows() >= 1 && first.cols() >= 1);
  for (float v : first.values()) FUZZ_ASSERT(std::isfinite(v));
  const std::string written = data::format_expmap_text(first, 9);
  const Frames second = data::parse_expmap_text(written, "written.txt", first.cols());
  FUZZ_ASSERT(second.rows() == first.rows() && second.cols() == first.cols());
  for (Index i = 0; i < first.rows() * first.cols(); ++i) {
    const double a = first.values()[static_cast<std::size_t>(i)];
    const double b = second.values()[static_cast<std::size_t>(i)];
    FUZZ_ASSERT(std::abs(a - b) <= 1e-9 + 1e-7 * std::abs(a));
  }
  FUZZ_ASSERT(data::format_expmap_text(second, 9) == written);
  return 0;
}
