// JSON (io/json.h), the language of safetensors headers and model configs. What parses is
// written, parsed again, and written again to the same text.
#include <cstdint>
#include <string_view>

#include "erd/io/json.h"

#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  io::JsonValue first;
  try {
    first = io::parse_json(text, "fuzz.json");
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
    return 0;
  }
  const std::string written = io::to_json(first);
  const io::JsonValue second = io::parse_json(written, "written.json");
  FUZZ_ASSERT(io::to_json(second) == written);
  return 0;
}
