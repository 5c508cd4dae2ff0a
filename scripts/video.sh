#!/usr/bin/env bash
# The video tasks end to end (ERD paper section 4.2): trains the video ERD labeller and
# forecaster from the shipped per-frame detector (models/pf.safetensors), a labeller from a
# random encoder (Figure 3) and a labeller from 170 short videos (Figure 7), exports them to
# models/ as F16, then scores everything on subject 5 into results/video_label.md,
# video_label_small.md and video_forecast.md and draws the figures into docs/images/. A model
# already in models/ is not trained again; each training resumes from runs/ when it was stopped.
#
# The recipe is shortened for a 2-core CPU: 500 Adam steps of 4 clips of 25 frames (50,000
# crops; about 20-30 minutes per model on one core of an AVX-512 EPYC, two trainings side by
# side).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
bash scripts/setup.sh
bash scripts/build.sh
erd=build/erd
recipe=(--clips 4 --clip-steps 25 --iterations 500 --lr 1e-3 --lr-drops 400:0.1 --checkpoint-every 50
        --validate-every 50 --test-clips 8 --seed 1)
train() {  # name, then video-train flags
  local name=$1; shift
  [ -f "models/$name.safetensors" ] && return 0
  local resume=()
  [ -f "runs/$name/checkpoint.safetensors" ] && resume=(--resume)
  $erd --threads 1 video-train "$@" "${recipe[@]}" --out "runs/$name" "${resume[@]}"
  $erd export --half --model "runs/$name/checkpoint.safetensors" --out "models/$name.safetensors"
  cp "runs/$name/log.csv" "models/$name.log.csv"
  cp "runs/$name/test.csv" "models/$name.test.csv"
}
train video-label --task label --init models/pf.safetensors &
train video-forecast --task forecast --init models/pf.safetensors &
wait
# Figure 3 needs only the first part of the curve: 200 steps from a random encoder.
recipe=(--clips 4 --clip-steps 25 --iterations 200 --lr 1e-3 --checkpoint-every 50 --validate-every 50
        --test-clips 8 --seed 1)
train video-label-random --task label --init random
# The small-data run (the paper's FlicMotion experiment, Figure 7): the labeller trained on 170
# fixed videos of 50 frames (8,500 frames instead of all of the training subjects), 500 steps.
recipe=(--clips 4 --clip-steps 25 --iterations 500 --lr 1e-3 --lr-drops 400:0.1 --checkpoint-every 50
        --validate-every 50 --test-clips 8 --seed 1)
train video-label-small --task label --init models/pf.safetensors --pool 170 --pool-frames 50

eval=(--model models/pf.safetensors --clip 50 --clip-every 500 --results results)
$erd --threads 2 video-eval "${eval[@]}" --viterbi-lambda 0.1 --erd models/video-label.safetensors \
  --name video_label --confusions docs/images/video_confusions.png
$erd --threads 2 video-eval "${eval[@]}" --viterbi-lambda 0.1 --erd models/video-label-small.safetensors \
  --name video_label_small
$erd --threads 2 video-eval --task forecast "${eval[@]}" --erd models/video-forecast.safetensors --name video_forecast
$erd plot --pck results/video_label.csv --title "Labelling (Figure 4), all joints" --out docs/images/video_label_pck.png
$erd plot --pck results/video_label_small.csv --title "Labelling after training on 170 videos (Figure 7)" \
  --out docs/images/video_label_small_pck.png
for joints in all ankles knees shoulders; do
  $erd plot --pck results/video_forecast.csv --joints "$joints" --title "Forecasting 400 ms (Figure 6), $joints" \
    --out "docs/images/video_forecast_$joints.png"
done
$erd plot --log models/video-label.test.csv,models/video-label-random.test.csv --column test_loss \
  --names "encoder from PF,random encoder" --title "Pretraining (Figure 3): subject-5 test loss" \
  --out docs/images/video_pretraining_test.png
$erd plot --log models/video-label.log.csv,models/video-label-random.log.csv \
  --names "encoder from PF,random encoder" --title "Pretraining (Figure 3): training loss" \
  --out docs/images/video_pretraining_train.png
