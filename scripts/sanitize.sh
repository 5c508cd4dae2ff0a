#!/usr/bin/env bash
# The hardening build (issue 8): Clang 14 with AddressSanitizer and UndefinedBehaviorSanitizer
# (Debug, -O1), the library instrumented for libFuzzer, into build-fuzz/. Runs the whole test
# suite under the sanitizers (leak checking on), then every fuzz target for SECONDS (default
# 20, the CI smoke run; scripts/fuzz.sh runs them longer).
#   bash scripts/sanitize.sh        # build, sanitized tests, 20 s per fuzz target
#   bash scripts/sanitize.sh 0      # build and sanitized tests only
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
seconds="${1:-20}"
bash "$root/scripts/setup.sh"
CXX=clang++-14 cmake -S "$root" -B "$root/build-fuzz" -DCMAKE_BUILD_TYPE=Debug -DERD_WERROR=ON \
  -DERD_BUILD_BENCH=OFF -DERD_FUZZ=ON -DCMAKE_CXX_FLAGS="-O1" >&2
cmake --build "$root/build-fuzz" -j"$(nproc)" >&2
(cd "$root/build-fuzz" &&
  ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 ctest --output-on-failure -j"$(nproc)")
if [ "$seconds" != 0 ]; then
  bash "$root/scripts/fuzz.sh" "$seconds"
fi
