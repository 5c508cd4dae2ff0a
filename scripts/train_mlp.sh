#!/usr/bin/env bash
# The all-MLP model (models/motion_mlp.h, issue 9) with siMLPe's recipe shortened for a 2-core
# CPU: 48 temporal-FC blocks, 50 observed and 10 predicted frames, DCT, layer norm, residual
# output, pose + velocity loss, time reversal; Adam, batch 256, lr 3e-4 then 1e-5, weight
# decay 1e-4; 20,000 iterations with the drop after 15,000 (siMLPe: 40,000 and 30,000).
# All 15 actions of subjects 1, 6, 7, 8, 9, 11 (test duplicates left out), both 25 fps phases.
# One thread (about 3 iterations per second alone, so about 2 hours), checkpoints every 500
# iterations; run it again to resume. Exports models/mlp.safetensors (F16) and its logs, and
# evaluates it into results/mlp.md.
# writes: results/mlp.{md,csv,json}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
source scripts/mlp_recipe.sh
resume=()
[ -f runs/mlp/checkpoint.safetensors ] && resume=(--resume)
build/erd --threads 1 train "${mlp_recipe[@]}" --out runs/mlp "${resume[@]}"
build/erd export --half --model runs/mlp/checkpoint.safetensors --out models/mlp.safetensors
cp runs/mlp/log.csv models/mlp.log.csv
cp runs/mlp/test.csv models/mlp.validation.csv  # the shipped file's name for its test monitoring
# results/mlp.{md,csv,json}: the standard 8 and the 256 windows, Euler and MPJPE.
build/erd --threads 1 eval --model models/mlp.safetensors,zero-velocity --actions all \
  --protocol srnn8,w256 --metric euler,mpjpe22 --compare hisrepitself \
  --note "mlp: the all-MLP model of scripts/train_mlp.sh (siMLPe-style, 131,712 parameters), the final iterate of 20,000; no model selection on these windows" \
  --results results --name mlp
