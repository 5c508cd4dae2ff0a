#!/usr/bin/env bash
# Installs every Debian 12 package that erd needs to build and test (oneDNN with the OpenCL
# files its CMake package insists on, only recommended by libdnnl-dev; clang-14 and its
# runtime for the sanitizer and fuzzing build, clang-format for the layout check, ffmpeg for MP4, blender and three.js under
# node for the BVH integration tests, ccache so that CI's three builds of a fresh clone reuse
# the objects of the last one; pybind11 and the Python headers for the Python module,
# docs/python.md); with --bench also what
# the side-by-side benchmarks run (PyTorch, GNU time). Idempotent: when everything is
# present it does nothing (no apt-get update).
set -euo pipefail
packages=(
  build-essential cmake pkg-config ccache
  libeigen3-dev libopenblas-dev libzstd-dev libcli11-dev libpng-dev zlib1g-dev
  libgtest-dev libgmock-dev
  libopencv-video-dev
  libdnnl-dev ocl-icd-opencl-dev
  zstd python3 python3-numpy python3-dev pybind11-dev python3-pybind11
  assimp-testmodels
  clang-14 libclang-rt-14-dev clang-format
  libopenmpi-dev openmpi-bin
  ffmpeg blender nodejs libjs-three
)
if [ "${1:-}" = "--bench" ]; then
  packages+=(python3-torch time)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}" >&2
  sudo_cmd=""
  [ "$(id -u)" -ne 0 ] && sudo_cmd="sudo"
  export DEBIAN_FRONTEND=noninteractive
  $sudo_cmd apt-get update -qq
  $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
