#!/usr/bin/env bash
# Issue 40's accuracy guard for the MLP: the shipped recipe (scripts/mlp_recipe.sh) trained with
# its products in BF16 (--precision bf16, docs/spec/precision.md), exported as the shipped one
# is (--half), and scored on srnn8 beside the shipped F32 model, its twin: the same recipe and
# seed. results/bf16_guard.md says whether every cell is within 0.01. Resumable (--resume).
# ERD_SKIP_TRAIN=1 only evaluates runs/mlp-bf16.
# writes: results/bf16_guard_mlp.{md,csv,json}
# writes: results/bf16_guard.md
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
erd=${ERD:-build/erd}
source scripts/mlp_recipe.sh
if [ "${ERD_SKIP_TRAIN:-0}" != 1 ]; then
  resume=()
  [ -f runs/mlp-bf16/checkpoint.safetensors ] && resume=(--resume)
  "$erd" --threads 1 --precision bf16 train "${mlp_recipe[@]}" --out runs/mlp-bf16 "${resume[@]}"
fi
"$erd" export --half --model runs/mlp-bf16/checkpoint.safetensors --out runs/mlp-bf16/mlp-bf16.safetensors
"$erd" --threads 1 eval -q --model models/mlp.safetensors,runs/mlp-bf16/mlp-bf16.safetensors \
  --actions all --protocol srnn8 --metric euler --results results --name bf16_guard_mlp \
  --note "issue 40: the MLP recipe trained in F32 (shipped) and in BF16 (runs/mlp-bf16, the final iterate); no model selection"
# Beside it, F32 seed against F32 seed (results/mlp_ensemble.csv, scripts/train_mlp_ensemble.sh).
python3 tools/analysis/precision_gap.py results/bf16_guard_mlp.csv models/mlp runs/mlp-bf16 \
  results/mlp_ensemble.csv models/mlp.safetensors runs/mlp-seed6/checkpoint.safetensors \
  runs/mlp-seed7/checkpoint.safetensors > results/bf16_guard.md
