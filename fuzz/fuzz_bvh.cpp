// BVH (io/bvh.h). What parses and can be written (the writer refuses names other programs
// would not read) is parsed again: same hierarchy, channels and frame count, values equal to
// the written precision, and writing the second parse gives the same text.
#include <cmath>
#include <cstdint>
#include <string_view>

#include "erd/io/bvh.h"

#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::Bvh first;
  try {
    first = io::parse_bvh(text, "fuzz.bvh");
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
    return 0;
  }
  FUZZ_ASSERT(static_cast<Index>(first.values.size()) == first.frames * first.channels);
  if (first.frames > 0) (void)io::bvh_positions(first, first.frames - 1);
  std::string written;
  try {
    written = io::format_bvh(first);
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kInvalidArgument});
    return 0;
  }
  const io::Bvh second = io::parse_bvh(written, "written.bvh");
  FUZZ_ASSERT(second.nodes.size() == first.nodes.size());
  for (std::size_t i = 0; i < first.nodes.size(); ++i) {
    FUZZ_ASSERT(second.nodes[i].name == first.nodes[i].name);
    FUZZ_ASSERT(second.nodes[i].parent == first.nodes[i].parent);
    FUZZ_ASSERT(second.nodes[i].channels == first.nodes[i].channels);
    FUZZ_ASSERT(second.nodes[i].end_site == first.nodes[i].end_site);
  }
  FUZZ_ASSERT(second.frames == first.frames && second.channels == first.channels);
  for (std::size_t i = 0; i < first.values.size(); ++i)
    FUZZ_ASSERT(std::abs(second.values[i] - first.values[i]) <=
                5e-7 * (1.0 + std::abs(first.values[i])));
  FUZZ_ASSERT(io::format_bvh(second) == written);
  return 0;
}
