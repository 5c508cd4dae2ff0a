// File: cli/cmd_export.h
//
// `erd export`: turns a training checkpoint into a model file to ship or share (the
// parameters as F32, F16 or BF16, the normalisation statistics and the configuration,
// without the optimiser buffers and training state); several MLP files make an ensemble,
// several ERD-family files with --average one network of their mean parameters; or, with --motion,
// writes Human3.6M exp-map text as BVH that Blender, three.js and assimp import (io/bvh_h36m.h).
#pragma once

#include <string>

#include <CLI/CLI.hpp>

namespace erd::cli {

struct ExportFlags {
  std::string model;
  std::string motion;  // an exp-map text file to write as BVH instead
  double fps = 50.0;
  double scale = 1.0;
  bool no_lift = false;
  double root_steps = 1.0;
  std::string out;
  std::string dtype = "f32";  // of the parameters: f32, f16 or bf16 (--half: f16)
  bool half = false;
  bool average = false;  // comma-separated ERD-family files -> their mean parameters
};

CLI::App* add_export(CLI::App& app, ExportFlags& flags);
int run_export(const ExportFlags& flags, bool quiet);

}  // namespace erd::cli
