#!/usr/bin/env bash
# The hardening build (issue 8): Clang 14 with AddressSanitizer and UndefinedBehaviorSanitizer
# (Debug, -O1), the library instrumented for libFuzzer, into build-fuzz/. Runs the whole test
# suite under the sanitizers (leak checking on); then ThreadSanitizer (build-tsan/) on the
# tests of the code with threads of its own (core::parallel_for: the parallel data-set
# loader, the N-gram search, and the video trainers rendering their batches while they train;
# OpenBLAS's and oneDNN's threads are their own business: oneDNN runs on one OpenMP thread
# there, because libgomp's barriers are invisible to TSan and read as races); then every fuzz
# target for SECONDS (default 20, the CI smoke run; scripts/fuzz.sh runs them longer).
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
tsan_tests=(core_parallel_test data_h36m_test baselines_baselines_test train_video_data_test)
CXX=clang++-14 cmake -S "$root" -B "$root/build-tsan" -DCMAKE_BUILD_TYPE=Debug -DERD_BUILD_BENCH=OFF -DERD_WITH_MPI=OFF \
  -DCMAKE_CXX_FLAGS="-O1 -fsanitize=thread -fno-omit-frame-pointer" \
  -DCMAKE_EXE_LINKER_FLAGS=-fsanitize=thread >&2
cmake --build "$root/build-tsan" -j"$(nproc)" --target "${tsan_tests[@]}" >&2
for t in "${tsan_tests[@]}"; do
  (cd "$root" && OMP_NUM_THREADS=1 TSAN_OPTIONS=halt_on_error=1 "$root/build-tsan/tests/$t" --gtest_brief=1)
done
if [ "$seconds" != 0 ]; then
  bash "$root/scripts/fuzz.sh" "$seconds"
fi
