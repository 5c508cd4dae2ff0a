#!/usr/bin/env bash
# Builds the library and the whole test suite with AddressSanitizer and
# UndefinedBehaviorSanitizer (Debug, -O1) into build-asan/ and runs it. About 6 minutes on
# 2 cores. Not part of .ci/run yet (issue 8 decides the CI budget for it).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
cmake -S "$root" -B "$root/build-asan" -DCMAKE_BUILD_TYPE=Debug -DERD_WERROR=ON -DERD_BUILD_BENCH=OFF \
  -DCMAKE_CXX_FLAGS="-O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined" >&2
cmake --build "$root/build-asan" -j"$(nproc)" >&2
cd "$root/build-asan"
ASAN_OPTIONS=detect_leaks=1 ctest --output-on-failure -j"$(nproc)"
