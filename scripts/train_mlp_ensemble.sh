#!/usr/bin/env bash
# An ensemble of five all-MLP models (issue 9): the shipped models/mlp.safetensors (seed 1,
# scripts/train_mlp.sh) and four more with the same recipe and seeds 2 to 5, trained two at a
# time side by side on one thread each (about 1.1-1.3 hours a pair on 2 free cores),
# checkpointing every 500 iterations; run it again to resume. Exports
# models/mlp-ensemble.safetensors (F16; the five models' predictions averaged pass by pass,
# models::generate_mean) and evaluates it beside each member into results/mlp_ensemble.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
[ -f models/mlp.safetensors ] || ERD_SKIP_BUILD=1 bash scripts/train_mlp.sh
source scripts/mlp_recipe.sh
mkdir -p runs
train_seed() {
  local seed=$1 out=runs/mlp-seed$1 resume=()
  [ -f "$out/done" ] && return 0
  [ -f "$out/checkpoint.safetensors" ] && resume=(--resume)
  build/erd -q --threads 1 train "${mlp_recipe[@]}" --seed "$seed" --out "$out" "${resume[@]}" \
    > "$out.out" 2>&1 && touch "$out/done"
}
seeds=(2 3 4 5)
for ((i = 0; i < ${#seeds[@]}; i += 2)); do
  train_seed "${seeds[i]}" &
  train_seed "${seeds[i + 1]}" &
  wait
done
members=models/mlp.safetensors
for seed in "${seeds[@]}"; do
  [ -f "runs/mlp-seed$seed/done" ] || { echo "runs/mlp-seed$seed did not finish" >&2; exit 1; }
  cp "runs/mlp-seed$seed/log.csv" "models/mlp-seed$seed.log.csv"
  cp "runs/mlp-seed$seed/validation.csv" "models/mlp-seed$seed.validation.csv"
  members+=",runs/mlp-seed$seed/checkpoint.safetensors"
done
build/erd export --half --model "$members" --out models/mlp-ensemble.safetensors
# Beside the ensemble: each member alone (the seed-to-seed spread the averaging removes).
build/erd --threads 1 eval --model "models/mlp-ensemble.safetensors,$members" \
  --actions all --protocol srnn8,w256 --metric euler,mpjpe --compare hisrepitself \
  --note "mlp-ensemble: models/mlp.safetensors (seed 1) and four more of its recipe (seeds 2 to 5, runs/mlp-seed2 to runs/mlp-seed5, F32 checkpoints, not shipped: the ensemble file holds them), each the final iterate of 20,000, averaged pass by pass; no model selection on these windows" \
  --results results --name mlp_ensemble
