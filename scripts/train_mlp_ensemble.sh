#!/usr/bin/env bash
# An ensemble of three all-MLP models (issue 9): the shipped models/mlp.safetensors (seed 1,
# scripts/train_mlp.sh) and two more with the same recipe and seeds 2 and 3, trained side by
# side on one thread each (about 2 hours together on 2 free cores), checkpointing every 500
# iterations; run it again to resume. Exports models/mlp-ensemble.safetensors (F16; the
# three models' predictions averaged pass by pass, models::generate_mean) and evaluates it
# beside the single model into results/mlp_ensemble.md.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
[ -f models/mlp.safetensors ] || ERD_SKIP_BUILD=1 bash scripts/train_mlp.sh
mkdir -p runs
pids=()
for seed in 2 3; do
  out=runs/mlp-seed$seed
  [ -f "$out/done" ] && continue
  resume=()
  [ -f "$out/checkpoint.safetensors" ] && resume=(--resume)
  (build/erd -q --threads 1 train --model mlp --iterations 20000 --lr-drops 15000:0.0333333333333 \
     --checkpoint-every 500 --validate-every 2000 --seed "$seed" --out "$out" "${resume[@]}" \
     > "$out.out" 2>&1 && touch "$out/done") &
  pids+=($!)
done
for pid in "${pids[@]}"; do wait "$pid"; done
for seed in 2 3; do
  cp runs/mlp-seed$seed/log.csv models/mlp-seed$seed.log.csv
  cp runs/mlp-seed$seed/validation.csv models/mlp-seed$seed.validation.csv
done
build/erd export --half --model models/mlp.safetensors,runs/mlp-seed2/checkpoint.safetensors,runs/mlp-seed3/checkpoint.safetensors \
  --out models/mlp-ensemble.safetensors
# Beside the ensemble: each member alone (the seed-to-seed spread the averaging removes).
build/erd --threads 1 eval --model models/mlp-ensemble.safetensors,models/mlp.safetensors,runs/mlp-seed2/checkpoint.safetensors,runs/mlp-seed3/checkpoint.safetensors \
  --actions all --protocol srnn8,w256 --metric euler,mpjpe --compare hisrepitself \
  --note "mlp-ensemble: models/mlp.safetensors (seed 1) and two more of its recipe (seeds 2 and 3, runs/mlp-seed2 and runs/mlp-seed3, F32 checkpoints, not shipped: the ensemble file holds them), each the final iterate of 20,000, averaged pass by pass; no model selection on these windows" \
  --results results --name mlp_ensemble
