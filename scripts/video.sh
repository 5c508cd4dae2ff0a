#!/usr/bin/env bash
# The video tasks end to end (ERD paper section 4.2): trains from the shipped per-frame
# detector (models/pf.safetensors) the paper's ERD labeller and forecaster, the same with the
# detector's own conv6 maps added (--head, ours: the LSTM learns a correction of the per-frame
# maps), a labeller from 170 short videos (Figure 7) and, for Figure 3's loss curves only, a
# labeller from a random encoder; exports them to models/ as F16, scores everything on
# subject 5 into results/video_label.md and results/video_forecast.md and draws the figures
# into docs/images/. A model already in models/ is not trained again (shipped: the detector
# and the two --head models; the others are trained again); each training resumes from runs/
# when it was stopped.
#
# The recipe is shortened for a 2-core CPU: 500 Adam steps of 4 clips of 25 frames (50,000
# crops; 20-25 minutes per model on one core of an AVX-512 EPYC, two trainings side by side).
# writes: results/video_label.{md,csv} results/video_forecast.{md,csv}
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
  # Done when the model is in models/ (the random labeller, never shipped: when its log is).
  # The paper's labeller and forecaster and the 170-video labeller are not shipped (models/
  # has a 150 MB budget), so a run of this script trains them again.
  if [ "$name" = video-label-random ]; then
    [ -f "models/$name.log.csv" ] && return 0
  else
    [ -f "models/$name.safetensors" ] && return 0
  fi
  local resume=()
  [ -f "runs/$name/checkpoint.safetensors" ] && resume=(--resume)
  $erd --threads 1 video-train "$@" "${recipe[@]}" --out "runs/$name" "${resume[@]}"
  [ "$name" = video-label-random ] ||
    $erd export --half --model "runs/$name/checkpoint.safetensors" --out "models/$name.safetensors"
  cp "runs/$name/log.csv" "models/$name.log.csv"
  cp "runs/$name/test.csv" "models/$name.test.csv"
}
pf=(--init models/pf.safetensors)
train video-label --task label "${pf[@]}" &
train video-forecast --task forecast "${pf[@]}" &
wait
train video-label-head --task label "${pf[@]}" --head &
train video-forecast-head --task forecast "${pf[@]}" --head &
wait
# The small-data run (the paper's FlicMotion experiment, Figure 7): the labeller trained on 170
# fixed videos of 50 frames (8,500 frames instead of all of the training subjects).
train video-label-small --task label "${pf[@]}" --pool 170 --pool-frames 50 &
# Figure 3 needs only the first part of the curve: 200 steps from a random encoder.
recipe=(--clips 4 --clip-steps 25 --iterations 200 --lr 1e-3 --checkpoint-every 50 --validate-every 50
        --test-clips 8 --seed 1)
train video-label-random --task label --init random &
wait

eval=(--model models/pf.safetensors --clip 50 --clip-every 500 --results results)
$erd --threads 2 video-eval --task label "${eval[@]}" --viterbi-lambda 0.1 \
  --erd models/video-label.safetensors,models/video-label-head.safetensors,models/video-label-small.safetensors \
  --erd-names "ERD,ERD+head,ERD-170-videos" --name video_label --confusions docs/images/video_confusions.png
$erd --threads 2 video-eval --task forecast "${eval[@]}" \
  --erd models/video-forecast.safetensors,models/video-forecast-head.safetensors --erd-names "ERD,ERD+head" \
  --name video_forecast
$erd plot --pck results/video_label.csv --methods PF,VITERBI,ERD,ERD+head,Oracle --title "Labelling (Figure 4), all joints" \
  --out docs/images/video_label_pck.png
$erd plot --pck results/video_label.csv --methods PF,VITERBI,ERD,ERD-170-videos,Oracle \
  --title "Labelling after training on 170 videos (Figure 7)" --out docs/images/video_label_small_pck.png
for joints in all ankles knees shoulders; do
  $erd plot --pck results/video_forecast.csv --joints "$joints" --methods ERD,ERD+head,NM,OF,NM-exact,CV-exact,Oracle \
    --title "Forecasting 400 ms (Figure 6), $joints" \
    --out "docs/images/video_forecast_$joints.png"
done
$erd plot --log models/video-label.test.csv,models/video-label-random.test.csv --column test_loss \
  --names "encoder from PF,random encoder" --title "Pretraining (Figure 3): subject-5 test loss" \
  --out docs/images/video_pretraining_test.png
$erd plot --log models/video-label.log.csv,models/video-label-random.log.csv \
  --names "encoder from PF,random encoder" --title "Pretraining (Figure 3): training loss" \
  --out docs/images/video_pretraining_train.png
