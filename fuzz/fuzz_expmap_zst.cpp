// zstd-compressed exp-map text (data/expmap_reader.h, decompress_zstd): any bytes either
// decompress within the size limit or are a clean parse error; what decompresses is then
// parsed as motion text.
#include <cstdint>
#include <string_view>

#include "erd/data/expmap_reader.h"

#include "fuzz/fuzz_check.h"

// 1 MiB instead of the 1 GiB default: the limit logic is the same, and executions are not
// spent expanding zip bombs inside libzstd.
constexpr std::size_t kLimit = std::size_t{1} << 20;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  data::TextBuffer text;
  try {
    text = data::decompress_zstd(bytes, "fuzz.txt.zst", kLimit);
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
    return 0;
  }
  FUZZ_ASSERT(text.size <= kLimit);
  try {
    const Frames f = data::parse_expmap_text(text.view(), "fuzz.txt.zst", -1);
    FUZZ_ASSERT(f.rows() >= 1);
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
  }
  return 0;
}
