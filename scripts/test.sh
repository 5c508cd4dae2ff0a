#!/usr/bin/env bash
# Set up, build, and run the whole test suite (CTest + GoogleTest).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
bash "$root/scripts/build.sh"
python3 "$root/tools/check_deps.py" "$root/src/erd"
cd "$root/build"
ctest --output-on-failure -j"$(nproc)"
