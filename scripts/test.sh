#!/usr/bin/env bash
# Set up, build, and run the whole test suite (CTest + GoogleTest); then the hardening stage
# (scripts/sanitize.sh): the Clang ASan + UBSan build, the suite under it, and a 20 s fuzz
# smoke per target. `--fast` stops after the first suite. Three checks need no build: before it,
# that every file in results/ is named by a script as its output (tools/check_results.py) and
# that every C++ file is as clang-format writes it (tools/check_format.sh); after it, the
# module dependency table (tools/check_deps.py).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
bash "$root/scripts/setup.sh"
python3 "$root/tools/check_results.py" "$root"
bash "$root/tools/check_format.sh"
bash "$root/scripts/build.sh"
python3 "$root/tools/check_deps.py" "$root/src/erd"
(cd "$root/build" && ctest --output-on-failure -j"$(nproc)")
if [ "${1:-}" != "--fast" ]; then
  bash "$root/scripts/sanitize.sh" 20
fi
