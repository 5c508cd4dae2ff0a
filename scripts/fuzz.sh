#!/usr/bin/env bash
# Runs the libFuzzer targets (fuzz/) for SECONDS each, default 20, from their committed
# seeds (fuzz/corpus/<target>/) with their dictionaries (fuzz/dict/). The growing corpus,
# logs and any crashing input stay in build-fuzz/ (scripts/sanitize.sh builds it). Prints one
# line per target: executions, corpus size, coverage; exits 1 if a target found a crash, a
# leak, a timeout or a broken invariant.
#   bash scripts/fuzz.sh 20                  # the CI smoke run
#   bash scripts/fuzz.sh 3600 fuzz_bvh       # a long run of one target
#   FUZZ_RUNS=10000000 bash scripts/fuzz.sh 86400 fuzz_bvh   # 10 million executions (or a day)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build-fuzz"
seconds="${1:-20}"
shift || true
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(fuzz_expmap_text fuzz_expmap_zst fuzz_bvh fuzz_safetensors fuzz_json fuzz_store_index fuzz_model_file)
declare -A dict=([fuzz_expmap_text]=expmap [fuzz_bvh]=bvh [fuzz_safetensors]=safetensors
                 [fuzz_json]=json [fuzz_store_index]=json [fuzz_model_file]=safetensors)
failed=0
printf '%-18s %12s %8s %8s %s\n' target executions corpus cov result
for t in "${targets[@]}"; do
  bin="$build/fuzz/$t"
  [ -x "$bin" ] || { echo "fuzz.sh: $bin is not built: run scripts/sanitize.sh first" >&2; exit 2; }
  work="$build/corpus/$t"
  mkdir -p "$work" "$build/crashes"
  # A fixed seed keeps the CI smoke run repeatable; FUZZ_SEED=0 lets libFuzzer pick one.
  args=(-seed="${FUZZ_SEED:-1}" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 -print_final_stats=1
        -artifact_prefix="$build/crashes/$t-")
  [ -n "${dict[$t]:-}" ] && args+=(-dict="$root/fuzz/dict/${dict[$t]}.dict")
  [ -n "${FUZZ_RUNS:-}" ] && args+=(-runs="$FUZZ_RUNS")
  log="$build/$t.log"
  result=ok
  # Runs from a scratch directory so that stray files land there, not in the checkout.
  (cd "$build" && ASAN_OPTIONS=detect_leaks=1 "$bin" "${args[@]}" "$work" "$root/fuzz/corpus/${t#fuzz_}") \
    > "$log" 2>&1 || { result="FAILED (see $log)"; failed=1; }
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo ?)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || echo ?)
  corpus=$(find "$work" -type f | wc -l)
  printf '%-18s %12s %8s %8s %s\n' "$t" "$execs" "$corpus" "$cov" "$result"
done
exit "$failed"
