#!/usr/bin/env bash
# The ERD paper's Table 1 in one command: ERD, LSTM-3LR, CRBM (mean of 10 seeds), 6-gram and
# GPDM on subject 5 walking, in the paper's own form (our readings of its metric, every 80 ms
# from 80 to 560 ms) beside the paper's rows, and in the standard Euler protocol beside the
# published numbers where they exist. Writes results/table1.{md,csv,json}.
# Needs the shipped models (scripts/train_models.sh makes them).
# writes: results/table1.{md,csv,json}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
models=(models/erd.safetensors models/lstm3lr.safetensors models/crbm.safetensors models/gpdm.safetensors)
missing=()
for m in "${models[@]}"; do [ -f "$m" ] || missing+=("$m"); done
if [ ${#missing[@]} -gt 0 ]; then
  echo "table1.sh: missing ${missing[*]}; train them with scripts/train_models.sh" >&2
  exit 1
fi
bash scripts/setup.sh
bash scripts/build.sh
# The balanced GPDM (--gpdm-balance 18, scripts/train_models.sh) is a row of its own when present.
extra=""
[ -f models/gpdm-balanced.safetensors ] && extra=",models/gpdm-balanced.safetensors"
build/erd eval -q --model models/erd.safetensors,models/lstm3lr.safetensors,models/crbm.safetensors,6-gram,models/gpdm.safetensors$extra \
  --seeds 10 --actions walking --results results --name table1
