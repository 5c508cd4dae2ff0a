#!/usr/bin/env bash
# The selection rule of docs/experiments/erd_autocondition.md, fixed before its run: every kept
# snapshot of RUN (and BASE, the model the run was fine-tuned from, as iteration 0) continues
# 12 prefixes of held-out subject 9 (walking and eating, the 50 frames before frames 100, 350
# and 600 of each even-phase file) for 60 s (erd generate --report --prefixes subject:9); a
# continuation is alive when no 2 s window breaks the bounds of docs/spec/long_synthesis.md.
# Among the iterates whose subject-9 forecast score (RUN/holdout.csv: the mean over walking and
# eating of the mean Euler error at 80-1000 ms; BASE_SCORE for the base) is at most 1.05 x
# BASE_SCORE, the one with the most alive continuations is chosen, ties to the lower score.
#
#   ERD=build/erd bash tools/analysis/select_long_synthesis.sh runs/erd-ac55 \
#     models/erd.safetensors 1.4740 > docs/experiments/erd_autocondition.selection.csv
#
# Prints one CSV row per iterate (iteration,s9_score,alive,continuations,eligible) and, on
# stderr, the chosen iterate. The per-continuation reports stay in RUN/long_synthesis/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/alive.sh"
run="${1:?usage: select_long_synthesis.sh RUN BASE_MODEL BASE_SCORE}"
base="${2:?usage: select_long_synthesis.sh RUN BASE_MODEL BASE_SCORE}"
base_score="${3:?usage: select_long_synthesis.sh RUN BASE_MODEL BASE_SCORE}"
erd="${ERD:-build/erd}"
out="$run/long_synthesis"
mkdir -p "$out"
# The mean of an iterate's holdout.csv rows (one per action) over their six horizons.
score_of() {
  awk -F, -v it="$1" 'NR > 1 && $1 == it { for (i = 3; i <= 8; ++i) { s += $i; n++ } }
    END { if (n) printf "%.4f", s / n }' "$run/holdout.csv"
}
echo "iteration,s9_score,alive,continuations,eligible"
best=""
best_alive=-1
best_score=""
for it in 0 $(ls "$run" | sed -n 's/^snapshot-\([0-9]*\)\.safetensors$/\1/p' | sort -n); do
  if [ "$it" = 0 ]; then model="$base"; score="$base_score"; else
    model="$run/snapshot-$it.safetensors"; score="$(score_of "$it")"
  fi
  [ -n "$score" ] || { echo "select_long_synthesis.sh: no holdout.csv score at $it" >&2; exit 1; }
  if [ ! -f "$out/s9-$it.csv" ]; then  # a rerun reuses the reports already made
    "$erd" --threads "${THREADS:-1}" -q generate --report "s9-$it" --results "$out" \
      --model "$model" --prefixes subject:9 --starts 100,350,600 --actions walking,eating \
      --seconds 60 > /dev/null
  fi
  read -r alive total < <(alive_of "$out/s9-$it.csv")
  eligible=$(within "$score" "$base_score")
  echo "$it,$score,$alive,$total,$eligible"
  if [ "$eligible" = 1 ]; then
    if [ "$(beats "$alive" "$score" "$best_alive" "$best_score")" = 1 ]; then
      best="$it" best_alive="$alive" best_score="$score"
    fi
  fi
done
if [ -n "$best" ]; then
  echo "chosen: iteration $best ($best_alive alive, subject-9 score $best_score)" >&2
else
  echo "chosen: none (no iterate within 1.05 x $base_score)" >&2
fi
