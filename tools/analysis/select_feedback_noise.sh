#!/usr/bin/env bash
# The rule of docs/experiments/erd_feedback_noise.md, fixed before its runs: MODEL continues
# subject 9's 12 prefixes (walking and eating, the 50 frames before frames 100, 350 and 600 of
# each even-phase file) for 60 s with each feedback-noise std S (erd generate --report
# --feedback-noise S, seed 1), and is scored on subject 9's forecasting windows with the same S
# (erd eval --holdout-subject 9: the mean over walking and eating of the mean Euler error at
# 80-1000 ms). Among the S whose score is at most 1.05 x that of S = 0, the one with the most
# alive continuations is chosen; ties go to the lower share of 2 s windows out of bounds, then
# to the smaller S.
#
#   ERD=build/erd bash tools/analysis/select_feedback_noise.sh models/erd.safetensors OUT \
#     0,0.05,0.1,0.2,0.4 > docs/experiments/erd_feedback_noise.csv
#
# Prints one CSV row per S (std,s9_score,alive,continuations,out_of_bounds_share,eligible) and,
# on stderr, the chosen S. The reports stay in OUT; a rerun reuses them.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/alive.sh"
model="${1:?usage: select_feedback_noise.sh MODEL OUT STDS}"
out="${2:?usage: select_feedback_noise.sh MODEL OUT STDS}"
stds="${3:?usage: select_feedback_noise.sh MODEL OUT STDS}"
erd="${ERD:-build/erd}"
threads="${THREADS:-1}"
# The ceiling is relative to today's generation, so S = 0 must come first.
[ "${stds%%,*}" = 0 ] || { echo "select_feedback_noise.sh: STDS must start with 0" >&2; exit 2; }
mkdir -p "$out"
echo "std,s9_score,alive,continuations,out_of_bounds_share,eligible"
base="" best="" best_alive=-1 best_share=""
for s in ${stds//,/ }; do
  if [ ! -f "$out/s9-$s.csv" ]; then
    "$erd" --threads "$threads" -q generate --report "s9-$s" --results "$out" --model "$model" \
      --prefixes subject:9 --starts 100,350,600 --actions walking,eating --seconds 60 \
      --feedback-noise "$s" --seed 1 > /dev/null
  fi
  if [ ! -f "$out/eval-$s.csv" ]; then
    "$erd" --threads "$threads" -q eval --model "$model" --holdout-subject 9 --feedback-noise "$s" \
      --format csv --out "$out/eval-$s.csv.tmp" > /dev/null
    mv "$out/eval-$s.csv.tmp" "$out/eval-$s.csv"
  fi
  # The eval CSV has a row per testable action (model,action,status,80,...,1000); the score
  # is the mean over those of each row's mean over the six horizons, as erd train's.
  score=$(awk -F, '!/^#/ && $3 == "ok" { a = 0; for (i = 4; i <= 9; ++i) a += $i; s += a / 6; k++ }
    END { if (k) printf "%.4f", s / k }' "$out/eval-$s.csv")
  read -r alive total < <(alive_of "$out/s9-$s.csv")
  share=$(grep '^| erd' "$out/s9-$s.md" | awk -F'|' '{ gsub(/[ %]/, "", $9); s += $9; n++ }
    END { if (n) printf "%.2f", s / n }')
  [ -n "$base" ] || base="$score"
  eligible=$(within "$score" "$base")
  echo "$s,$score,$alive,$total,$share,$eligible"
  if [ "$eligible" = 1 ]; then
    if [ "$(beats "$alive" "$share" "$best_alive" "$best_share")" = 1 ]; then
      best="$s" best_alive="$alive" best_share="$share"
    fi
  fi
done
echo "chosen: feedback noise $best ($best_alive alive, $best_share % of 2 s windows out of bounds)" >&2
