// The model files `erd eval`, `predict`, `generate` and `export` load (train/checkpoint.h,
// crbm_training.h, gpdm_training.h, mlp_training.h, and the video tasks' pose_training.h and
// video_erd_training.h): safetensors whose tensors and metadata
// come from the input. Each loader either returns a model or throws a clean error; none may
// crash, read out of bounds or allocate from an unchecked size. The bytes are parsed once in
// memory and handed to every loader (the file-reading entry points only add
// io::read_safetensors, fuzzed by fuzz_safetensors), which keeps this target fast.
#include <cstdint>
#include <string>
#include <string_view>

#include "erd/io/safetensors.h"
#include "erd/train/checkpoint.h"
#include "erd/train/crbm_training.h"
#include "erd/train/gpdm_training.h"
#include "erd/train/mlp_training.h"
#include "erd/train/pose_training.h"
#include "erd/train/video_erd_training.h"

#include "fuzz/fuzz_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace erd;
  const std::string source = "fuzz-model.safetensors";
  io::Safetensors st;
  try {
    st = io::parse_safetensors(std::string_view(reinterpret_cast<const char*>(data), size), source);
  } catch (const Error& e) {
    fuzz::expect_kind(e, {ErrorKind::kParse});
    return 0;
  }
  const std::initializer_list<ErrorKind> clean = {
      ErrorKind::kParse, ErrorKind::kShape, ErrorKind::kNotFound, ErrorKind::kInvalidArgument};
  // Each loader returns a model or throws one of `kinds`.
  const auto expect_clean = [&](const auto& load, std::initializer_list<ErrorKind> kinds) {
    try {
      (void)load();
    } catch (const Error& e) {
      fuzz::expect_kind(e, kinds);
    }
  };
  expect_clean([&] { return train::load_model(st, source); }, clean);
  expect_clean([&] { return train::load_crbm(st, source); }, clean);
  // The GPDM's Cholesky factorisations may also find a matrix that is not positive definite.
  expect_clean([&] { return train::load_gpdm(st, source); },
               {ErrorKind::kParse, ErrorKind::kShape, ErrorKind::kNotFound,
                ErrorKind::kInvalidArgument, ErrorKind::kNumeric});
  expect_clean([&] { return train::load_mlp(st, source); }, clean);
  expect_clean([&] { return train::load_pose_model(st, source); }, clean);
  expect_clean([&] { return train::load_video_erd(st, source); }, clean);
  return 0;
}
