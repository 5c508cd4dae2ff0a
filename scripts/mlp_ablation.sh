#!/usr/bin/env bash
# The all-MLP model's ablation (issue 9): what each design choice buys, each variant trained
# with the same shortened budget (5000 iterations, lr x1/30 after 4000, batch 256, seed 1) and
# scored on the 256 windows, into results/mlp_ablation.{md,csv,json}, and one line per variant
# into results/mlp_ablation_summary.md. One thread per run, two runs at a time (a pair took
# 18-26 minutes on the two cores, so the eight take about 1.5 hours); each run checkpoints
# and resumes, so the script can be run again after a kill.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
# One line per variant: name | what it changes on the erd train command line | what that
# means (the summary's words).
variant_table='
base||the shipped recipe (DCT, layer norm, residual output, time reversal, velocity loss, 50 observed frames, all 15 actions)
no-dct|--mlp-no-dct|no DCT: the blocks mix raw frames
no-residual|--mlp-no-residual|no residual output: the network predicts the poses, not their change from the last observed frame
no-norm|--mlp-no-norm|no layer norm in the blocks
no-reverse|--mlp-no-reverse|no time-reversed training windows
no-velocity-loss|--mlp-velocity-weight 0|pose loss only (no velocity term)
observe-25|--mlp-observed 25|25 observed frames instead of 50
three-actions|--actions walking,eating,smoking|trained on walking, eating and smoking only
'
order=()
declare -A variants what
while IFS='|' read -r name flags meaning; do
  [ -n "$name" ] || continue
  order+=("$name")
  variants[$name]=$flags
  what[$name]=$meaning
done <<< "$variant_table"
run() {
  local name=$1 out="runs/mlp-ablation/$1" resume=()
  [ -f "$out/checkpoint.safetensors" ] && resume=(--resume)
  # shellcheck disable=SC2086
  build/erd --threads 1 -q train --model mlp --iterations 5000 --lr-drops 4000:0.0333333333333 \
    --checkpoint-every 500 --validate-every 0 ${variants[$name]} --out "$out" "${resume[@]}"
}
for ((i = 0; i < ${#order[@]}; i += 2)); do
  run "${order[i]}" &
  run "${order[i + 1]}" &
  wait
done
models=""
for name in "${order[@]}"; do models+="${models:+,}runs/mlp-ablation/$name/checkpoint.safetensors"; done
build/erd --threads 1 eval --model "$models" --actions all --protocol w256 --compare hisrepitself \
  --note "mlp ablation: every variant 5000 iterations (lr 3e-4, x1/30 after 4000), seed 1; the row names say what was changed from the shipped recipe" \
  --results results --name mlp_ablation
# One line per variant: the mean over the 11 testable actions (as in each section of
# results/mlp_ablation.md) and its difference from the base recipe.
{
  echo "<!-- command: bash scripts/mlp_ablation.sh (from results/mlp_ablation.csv) -->"
  echo "<!-- commit: $(sed -n 's/^# commit: //p' results/mlp_ablation.csv) -->"
  echo
  echo "## The all-MLP model's ablation: mean Euler error over the 11 testable actions, 256 windows"
  echo
  echo "Every variant: 5000 iterations (lr 3e-4, x1/30 after 4000), batch 256, seed 1, one run each;"
  echo "the shipped model trains 20,000. Differences of 0.01 are within what another seed could give."
  echo "Each line is the mean of that variant's 11 per-action rows in results/mlp_ablation.md."
  echo
  echo "| variant | what changed | 80 | 160 | 320 | 400 | 560 | 1000 | 400 ms vs base | 1000 ms vs base |"
  echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
  for name in "${order[@]}"; do
    awk -F, -v m="mlp (runs/mlp-ablation/$name/checkpoint.safetensors)" -v name="$name" \
        -v what="${what[$name]}" '
      $1 == m && $3 == "ok" { n++; for (i = 4; i <= 9; i++) s[i] += $i }
      $1 == "mlp (runs/mlp-ablation/base/checkpoint.safetensors)" && $3 == "ok" {
        nb++; b400 += $7; b1000 += $9 }
      END {
        printf "| %s | %s |", name, what
        for (i = 4; i <= 9; i++) printf " %.3f |", s[i] / n
        printf " %+.3f | %+.3f |\n", s[7] / n - b400 / nb, s[9] / n - b1000 / nb
      }' results/mlp_ablation.csv
  done
} > results/mlp_ablation_summary.md.tmp
mv results/mlp_ablation_summary.md.tmp results/mlp_ablation_summary.md
echo "wrote results/mlp_ablation_summary.md"
