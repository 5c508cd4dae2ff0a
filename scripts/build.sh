#!/usr/bin/env bash
# Configures and builds erd (Release by default) into build/. BUILD_TYPE and BUILD_DIR override.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${BUILD_DIR:-$root/build}"
# Build output goes to stderr: the main job's stdout is its result table.
cmake -S "$root" -B "$build_dir" -DCMAKE_BUILD_TYPE="${BUILD_TYPE:-Release}" -DERD_WERROR=ON >&2
cmake --build "$build_dir" -j"$(nproc)" >&2
