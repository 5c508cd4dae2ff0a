// The model files `erd eval`, `predict`, `generate` and `export` load (train/checkpoint.h,
// crbm_training.h, gpdm_training.h): safetensors whose tensors and metadata come from the
// input. Each loader either returns a model or throws a clean error; none may crash, read
// out of bounds or allocate from an unchecked size.
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <string>

#include "erd/train/checkpoint.h"
#include "erd/train/crbm_training.h"
#include "erd/train/gpdm_training.h"
#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  static const std::string path = "/tmp/erd-fuzz-model-" + std::to_string(::getpid()) + ".safetensors";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  const std::initializer_list<ErrorKind> clean = {ErrorKind::kParse, ErrorKind::kShape,
                                                  ErrorKind::kNotFound, ErrorKind::kInvalidArgument};
  try {
    (void)train::load_model(path);
  } catch (const Error& e) {
    fuzz::expect_kind(e, clean);
  }
  try {
    (void)train::load_crbm(path);
  } catch (const Error& e) {
    fuzz::expect_kind(e, clean);
  }
  try {
    (void)train::load_gpdm(path);
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse, ErrorKind::kShape, ErrorKind::kNotFound,
                          ErrorKind::kInvalidArgument, ErrorKind::kNumeric});
  }
  return 0;
}
