#!/usr/bin/env bash
# Trains the three networks of the ERD paper's Table 1 on walking, eating and smoking with
# the SRNN recipe shortened for a 2-core CPU (docs/spec/protocol.md 7.5; what was changed is listed
# below), then exports them to models/ as F16 and evaluates them into results/erd.md.
# Each run checkpoints every 100 iterations into runs/<model>/ and resumes where it
# stopped when this script is run again. A model already in models/ is not trained again
# (delete its file to retrain it); MODELS="lstm3lr erd-gmm" picks the networks.
#
# The ERD and the LSTM-3LR run the reference's schedule (docs/spec/protocol.md 7.5: 5000 iterations,
# as the released SRNN models' 4500 or 5000; the learning rate x0.1 after 1500 and 4500; the
# noise curriculum at the reference's iterations, std 0.7 from 3300) with early stopping
# (erd train --holdout): the last 150 frames of every training file are held out, validated
# every 100 iterations, and the parameters of the lowest held-out error (best.safetensors)
# are shipped; training stops 1000 iterations after it. The ERD runs at the reference's
# batch of 100 windows with a posture jitter of 0.25 (erd train --posture-jitter), and is
# validated on subject 9 left out of training whole (--holdout-subject 9) instead of the
# tails: an unseen subject shows the pull of the first frame towards the training mean pose
# (docs/experiments/erd_jitter_seed1.md; about 3.7 s an iteration on 2 threads, with seed 1 stopped
# at 4100, about 4.5 hours). It keeps a snapshot every 100 iterations; every average of
# consecutive snapshots from the best iterate on is scored on subject 9
# (scripts/average_snapshots.sh) and the lower of the best average and the best iterate
# ships (for the shipped run the best iterate, 3100). The LSTM-3LR runs at a
# third of the batch, 32 (stopped at 3600, about 1.65 hours), and ships its best iterate.
# Selection is on training subjects' data, never on the subject-5 test windows. Without it
# (the final iterate of the same schedule, docs/experiments/lstm3lr_schedules.md) the LSTM-3LR was
# worse on all of smoking, because the noise at std 0.5-0.7 blurs its short-term forecasts.
# The ERD-GMM still ships from the older, shorter recipe at batch 32:
#   2000 iterations instead of 15,000, with the learning rate x0.1 after 1500;
#   the noise curriculum compressed 3x in iterations (it reaches std 0.7 at 1100 instead
#   of 3300), so the model sees the whole curriculum.
# writes: results/gpdm.{md,csv,json} results/gpdm_nearest.{md,csv,json}
# writes: results/gpdm_balanced.{md,csv,json} results/erd.{md,csv,json}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh
common=(--actions walking,eating,smoking --seq 150 --lr 1e-3
        --checkpoint-every 100 --validate-every 100)
reference=(--iterations 5000 --lr-drops 1500:0.1,4500:0.1
           --noise 0:1e-5,250:0.01,500:0.05,1000:0.1,1300:0.2,2000:0.3,2500:0.5,3300:0.7)
early=(--holdout 150 --patience 1000)  # early stopping on held-out tails; ship best.safetensors
short=(--iterations 2000 --lr-drops 1500:0.1,4000:0.1
       --noise 0:1e-5,83:0.01,167:0.05,333:0.1,433:0.2,667:0.3,833:0.5,1100:0.7)
for model in ${MODELS:-erd lstm3lr erd-gmm}; do
  [ -f "models/$model.safetensors" ] && continue
  resume=()
  [ -f "runs/$model/checkpoint.safetensors" ] && resume=(--resume)
  # The ERD-GMM's shipped run held nothing out and monitored the test subject (reported only).
  schedule=("${short[@]}" --batch 32 --seed 1 --validate-on test)
  shipped=checkpoint
  case "$model" in
    erd) schedule=("${reference[@]}" --posture-jitter 0.25 --holdout-subject 9 --patience 1000
                   --batch 100 --keep-every 100 --seed 1)
         shipped=average-best ;;
    lstm3lr) schedule=("${reference[@]}" "${early[@]}" --batch 32 --seed 1); shipped=best ;;
  esac
  build/erd --threads 2 train --model "$model" "${common[@]}" "${schedule[@]}" --out "runs/$model" "${resume[@]}"
  if [ "$shipped" = average-best ]; then
    # From the best iterate on (the iteration erd train recorded in best.safetensors); the
    # single snapshots' scores are rows of the same CSV.
    best="$(build/erd info --model "runs/$model/best.safetensors" |
      sed -n 's/^provenance:.*"iteration":\([0-9]*\).*/\1/p')"
    bash scripts/average_snapshots.sh "runs/$model" subject:9 walking,eating,smoking 2 "$best" \
      > "models/$model.averages.csv"
    # The best iterate's own score (a single snapshot, its first row) against the best average's.
    single="$(awk -F, -v b="$best" '$1 == b && $3 == 1 { print $4 }' "models/$model.averages.csv")"
    average="$(awk -F, 'NR > 1 && $3 > 1 && (m == "" || $4 < m) { m = $4 } END { print m }' "models/$model.averages.csv")"
    awk -v s="$single" -v a="$average" 'BEGIN { exit !(s <= a) }' && shipped=best
  fi
  build/erd export --half --model "runs/$model/$shipped.safetensors" --out "models/$model.safetensors"
  cp "runs/$model/log.csv" "models/$model.log.csv"
  # The test subject's monitoring (--validate-on test only), under the shipped files' name.
  if [ -f "runs/$model/test.csv" ]; then cp "runs/$model/test.csv" "models/$model.validation.csv"; fi
  if [ -f "runs/$model/holdout.csv" ]; then cp "runs/$model/holdout.csv" "models/$model.holdout.csv"; fi
done
# The CRBM baseline with its authors' recipe (docs/spec/baselines.md 1.3): 150 hidden units,
# order 3, 2000 epochs of CD-1 (about 25 minutes on 2 cores).
if [ ! -f models/crbm.safetensors ]; then
  resume=()
  [ -f runs/crbm/checkpoint.safetensors ] && resume=(--resume)
  build/erd train --model crbm --actions walking,eating,smoking --epochs 2000 --checkpoint-every 50 --seed 1 \
    --out runs/crbm "${resume[@]}"
  cp runs/crbm/log.csv models/crbm.log.csv
  cp runs/crbm/checkpoint.safetensors models/crbm.safetensors
fi
# The GPDM baseline with its authors' recipe (docs/spec/baselines.md 2): 12 walking blocks of 100
# frames, 100 outer iterations of closed-form W + 10 SCG cycles (about 10 minutes on 2 quiet cores).
# F64: the GP's Cholesky factors need double precision.
if [ ! -f models/gpdm.safetensors ]; then
  resume=()
  [ -f runs/gpdm/checkpoint.safetensors ] && resume=(--resume)
  build/erd train --model gpdm --checkpoint-every 5 --out runs/gpdm "${resume[@]}"
  cp runs/gpdm/log.csv models/gpdm.log.csv
  cp runs/gpdm/checkpoint.safetensors models/gpdm.safetensors
fi
# The balanced GPDM (Wang et al. 2008, section 3.3): the same fit with the dynamics term
# weighted by D / q = 54 / 3, which the authors propose for smoother latent trajectories
# (about 6 minutes on one core).
if [ ! -f models/gpdm-balanced.safetensors ]; then
  resume=()
  [ -f runs/gpdm-balanced/checkpoint.safetensors ] && resume=(--resume)
  build/erd --threads 1 train --model gpdm --gpdm-balance 18 --checkpoint-every 5 \
    --out runs/gpdm-balanced "${resume[@]}"
  cp runs/gpdm-balanced/log.csv models/gpdm-balanced.log.csv
  cp runs/gpdm-balanced/checkpoint.safetensors models/gpdm-balanced.safetensors
fi
build/erd --threads 1 eval -q --model models/gpdm.safetensors,6-gram,zero-velocity --actions walking \
  --results results --name gpdm
build/erd --threads 1 eval -q --gpdm-conditioning nearest --model models/gpdm.safetensors \
  --actions walking --results results --name gpdm_nearest
build/erd --threads 1 eval -q --model models/gpdm-balanced.safetensors,models/gpdm.safetensors \
  --actions walking --results results --name gpdm_balanced \
  --note "gpdm-balanced: the dynamics term weighted by D/q = 18 (--gpdm-balance 18), otherwise the reference recipe of models/gpdm.safetensors"
build/erd eval --model models/erd.safetensors,models/lstm3lr.safetensors,models/erd-gmm.safetensors,models/crbm.safetensors,zero-velocity \
  --actions walking,eating,smoking --results results --name erd
