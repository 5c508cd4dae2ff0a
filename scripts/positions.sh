#!/usr/bin/env bash
# results/positions.{md,csv,json}: our models in the 3-D form the literature prints
# (docs/spec/mpjpe.md: MPJPE in mm over 32 joints, the root zeroed), beside the published rows
# of the same protocol and observed length (50 frames): the 256 windows of HisRepItself and
# siMLPe (w256), LTD's 8 (srnn8) and every start (all, stride 1, MSR-GCN and PGBIG).
# Zero-velocity, and the Euler-trained MLP and MLP ensemble through our forward kinematics.
# No model was chosen on these windows.
# writes: results/positions.{md,csv,json}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
"${ERD:-build/erd}" --threads 1 eval -q --model zero-velocity,models/mlp.safetensors,models/mlp-ensemble.safetensors \
  --actions all --protocol w256,srnn8,all --stride 1 --metric mpjpe --compare hisrepitself \
  --note "positions: the Euler-trained MLP (models/mlp.json) and its ensemble (models/mlp-ensemble.json) scored through our forward kinematics; no model trained on positions yet (issue 37)" \
  --results results --name positions > /dev/null
