// The index.json of a motion store (io/motion_store.h), read from any data-set folder a user
// is given. What parses is written, parsed again, and written again to the same text, with
// the same streams and statistics.
#include <cstdint>
#include <string_view>

#include "erd/io/motion_store.h"

#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::StoreIndex first;
  try {
    first = io::parse_store_index(text, "fuzz/index.json");
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
    return 0;
  }
  FUZZ_ASSERT(first.rows() >= 0);
  const std::string written = io::format_store_index(first);
  const io::StoreIndex second = io::parse_store_index(written, "written/index.json");
  FUZZ_ASSERT(second.streams.size() == first.streams.size());
  FUZZ_ASSERT(second.mean == first.mean && second.std == first.std);
  FUZZ_ASSERT(second.rows() == first.rows());
  FUZZ_ASSERT(io::format_store_index(second) == written);
  return 0;
}
