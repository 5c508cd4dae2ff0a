#!/usr/bin/env bash
# clang-tidy (Clang 14) with the checks of .clang-tidy (warnings are errors) over the library
# and the CLI, on the compile commands of the sanitizer build (scripts/sanitize.sh makes
# build-fuzz/). About 10 minutes of CPU on 2 cores, so CI leaves it out; run it by hand
# after large changes. Prints the findings; exits non-zero if there are any.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
[ -f "$root/build-fuzz/compile_commands.json" ] || bash "$root/scripts/sanitize.sh" 0
cd "$root"
log="$(mktemp)"
status=0
run-clang-tidy-14 -quiet -p build-fuzz -j "$(nproc)" "$root/src/erd/.*\.cpp" > "$log" 2>&1 || status=$?
grep -E "(warning|error):" "$log" || true
rm -f "$log"
exit "$status"
