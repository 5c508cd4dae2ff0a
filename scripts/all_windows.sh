#!/usr/bin/env bash
# Every shipped motion model on three sets of subject-5 windows (issue 41): the standard 8 a
# action (srnn8, the windows every published number and every past choice of ours looked at),
# HisRepItself's 256 (w256), and every start 5 frames apart (all): the population number no
# choice of windows can flatter. results/all_windows.md sets each model's error beside
# zero-velocity's on the same windows, so that how much harder a set is cancels out, and says how
# far the 8-window ratio sits from the all-windows one (tools/analysis/window_gap.py).
# About 15 minutes on one thread; ERD_SKIP_EVAL=1 only reassembles the page from the CSVs.
# writes: results/all_windows_{paper,mlp}.{md,csv,json} results/all_windows.md
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
erd=${ERD:-build/erd}
eval_set() {  # name, actions, models
  [ "${ERD_SKIP_EVAL:-0}" = 1 ] && return 0
  "$erd" --threads 1 eval -q --model "$3,zero-velocity" --actions "$2" --protocol srnn8,w256,all \
    --stride 5 --results results --name "$1" \
    --note "issue 41: the shipped models on three window sets; no model was chosen on any of them here"
}
eval_set all_windows_paper walking,eating,smoking \
  models/erd.safetensors,models/lstm3lr.safetensors,models/erd-gmm.safetensors,models/crbm.safetensors
eval_set all_windows_mlp all models/mlp.safetensors,models/mlp-ensemble.safetensors
# Not the GPDMs: their MAP conditioning costs about 7 s a window, 2 hours for the ~500 walking
# windows of `all` per model (results/gpdm.md has them on srnn8).
python3 tools/analysis/window_gap.py results/all_windows_paper.csv results/all_windows_mlp.csv \
  > results/all_windows.md
