#!/usr/bin/env bash
# Every model we ship, under every test protocol and metric, beside the published numbers of
# the same protocol: srnn8 (the standard 8 windows), w256 (HisRepItself's 256 windows) and
# all (every start, stride 10), each scored with the Euler-angle error and the MPJPE, on the
# 11 actions our copy of the data can test. Writes results/protocols.{md,csv,json}.
#
# Shipped network models (models/*.safetensors) are included when present; the GPDM is left
# out: it is a walking-only model (docs/spec/baselines.md 2) and its MAP conditioning costs about
# 7 s per window, so 256 windows x 11 actions do not fit; results/gpdm.md has it on walking.
# writes: results/protocols.{md,csv,json}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
models=zero-velocity,constant-velocity,6-gram
notes=()
for m in erd lstm3lr erd-gmm crbm mlp mlp-ensemble; do
  if [ -f "models/$m.safetensors" ]; then
    models+=",models/$m.safetensors"
  else
    notes+=(--note "models/$m.safetensors is not trained yet (scripts/train_models.sh, scripts/train_mlp.sh, scripts/train_mlp_ensemble.sh), so it is absent")
  fi
done
notes+=(--note "the GPDM is absent: a walking-only model whose MAP conditioning costs about 7 s per window (results/gpdm.md has it)")
# The windows are shared out over ERD_RANKS MPI processes (default 2) when Open MPI is
# installed; the numbers do not depend on the count (tests/cli/mpi_test.cpp).
ranks="${ERD_RANKS:-2}"
erd=(build/erd)
if [ "$ranks" -gt 1 ] && command -v mpirun > /dev/null; then
  erd=(env OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun -np "$ranks"
       --oversubscribe build/erd)
fi
"${erd[@]}" --threads 1 eval -q --model "$models" --actions all --protocol srnn8,w256,all --stride 10 \
  --metric euler,mpjpe22 "${notes[@]}" --results results --name protocols
