#!/usr/bin/env bash
# The all-MLP model's ablation (issue 9): what each design choice buys, each variant trained
# with the same shortened budget (5000 iterations, lr x1/30 after 4000, batch 256, seed 1) and
# scored on the 256 windows, into results/mlp_ablation.{md,csv,json}. One thread per run, two
# runs at a time (about 30 minutes per run alone, so about 2 hours for the eight); each run
# checkpoints and resumes, so the script can be run again after a kill.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
declare -A variants=(
  [base]=""
  [no-dct]="--mlp-no-dct"
  [no-residual]="--mlp-no-residual"
  [no-norm]="--mlp-no-norm"
  [no-reverse]="--mlp-no-reverse"
  [no-velocity-loss]="--mlp-velocity-weight 0"
  [observe-25]="--mlp-observed 25"
  [three-actions]="--actions walking,eating,smoking"
)
order=(base no-dct no-residual no-norm no-reverse no-velocity-loss observe-25 three-actions)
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
