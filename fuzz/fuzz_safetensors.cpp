// safetensors (io/safetensors.h): header length, JSON header, dtypes, shapes and offsets all
// come from the input. What parses is serialised, parsed again to the same tensors and
// metadata, and serialises to the same bytes.
#include <cstdint>
#include <string_view>

#include "erd/io/safetensors.h"

#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  io::Safetensors first;
  try {
    first = io::parse_safetensors(bytes, "fuzz.safetensors");
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse, ErrorKind::kShape});
    return 0;
  }
  const std::string written = io::serialize_safetensors(first);
  const io::Safetensors second = io::parse_safetensors(written, "written.safetensors");
  FUZZ_ASSERT(second.metadata == first.metadata);
  FUZZ_ASSERT(second.tensors.size() == first.tensors.size());
  for (const io::Tensor& t : first.tensors) {
    const io::Tensor* u = second.find(t.name);
    FUZZ_ASSERT(u != nullptr);
    FUZZ_ASSERT(u->dtype == t.dtype && u->shape == t.shape && u->bytes == t.bytes);
  }
  FUZZ_ASSERT(io::serialize_safetensors(second) == written);
  return 0;
}
