// File: train/crbm_training.h
//
// Training the CRBM baseline on Human3.6M and its model file. The data are the 25 fps
// streams of the training set (both phases, each a sequence), z-scored with the training
// statistics on the used dims (docs/spec/baselines.md 1.5; population std where the reference uses
// N - 1, a relative difference of 3e-6 at 180,000 frames). The file is safetensors: W, A,
// B, b, c, the momentum increments, norm.*, and the configuration and epoch in metadata.
// The random hidden samples of epoch e come from Rng(seed).split("sample").split(e), so a
// resumed run continues exactly.
#pragma once

#include <filesystem>
#include <memory>
#include <string>

#include "erd/baselines/crbm.h"
#include "erd/data/normalization.h"
#include "erd/io/safetensors.h"

namespace erd::train {

struct CrbmFile {
  std::unique_ptr<baselines::Crbm> model;
  data::NormStats norm;
  Index epochs_done = 0;
  std::uint64_t seed = 1;
  std::string provenance;  // erd.provenance JSON (the training actions); "" in older files
};

// `provenance`: JSON text stored as erd.provenance, optional.
void save_crbm(const std::filesystem::path& path, baselines::Crbm& model,
               const data::NormStats& norm, Index epochs_done, std::uint64_t seed,
               const std::string& provenance = "");
CrbmFile load_crbm(const std::filesystem::path& path);
// The same from a file already parsed (the fuzzer, tools); `source` names it in errors.
CrbmFile load_crbm(const io::Safetensors& st, const std::string& source);

}  // namespace erd::train
