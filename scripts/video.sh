#!/usr/bin/env bash
# The video tasks end to end (ERD paper section 4.2) with the recipe of
# docs/experiments/video_recipe.md, fixed before its runs: the per-frame detector (PF), the
# paper's ERD labeller and 400 ms forecaster, each beside its no-context control, the
# small-data pair of Figure 7 (a labeller and a PF fine-tune on the same 170 videos), and the
# labeller from a random encoder for Figure 3. Subject 9 is held out of every training and
# chooses every checkpoint (best.safetensors) and VITERBI's weight (0.02); subject 5 is scored
# once per task, into results/, and the figures are drawn into docs/images/.
#
# Every run lives in runs/NAME and is skipped once runs/NAME/done exists; a stopped run
# resumes from its checkpoint. Two runs go side by side, one thread each (about 2.5 h for
# each ERD run and 1 h for the PF alone on this 2-core machine; about 15 h from nothing).
# What ships follows video_recipe.md ("What ships"): the PF, and the labeller in F16 only when
# F16 leaves its held-out subject-9 scores unchanged.
# writes: results/video_label.{md,csv} results/video_forecast.{md,csv} results/video_label_small.{md,csv}
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
erd="${ERD:-build/erd}"
# The rendering every run and every score uses (video_recipe.md).
R=(--furniture --bone-scale 0.08 --blur-samples 2 --tracker-box)
run() {  # NAME, then video-train flags
  local name=$1
  shift
  [ -f "runs/$name/done" ] && return 0
  local resume=()
  [ -f "runs/$name/checkpoint.safetensors" ] && resume=(--resume)
  "$erd" --threads 1 video-train "$@" "${R[@]}" --seed 1 --checkpoint-every 250 \
    --holdout-subject 9 --out "runs/$name" "${resume[@]}" >> "runs/$name.log" 2>&1
  touch "runs/$name/done"
}
mkdir -p runs
pf=runs/pf-v2/best.safetensors
# (Each run adds its own --encoder-lr-scale: a flag given twice is a usage error.)
erd_recipe=(--reduce 16 --hidden 512 --clips 4 --clip-steps 50
            --iterations 3000 --lr 1e-3 --lr-drops 2500:0.1 --holdout-clips 16 --validate-every 250)
labeller=(--task label --init "$pf" --freeze-encoder 1000 --encoder-lr-scale 0.1 "${erd_recipe[@]}")
small=(--pool 170 --pool-frames 50)

# 1. The PF, then the labeller and its control, then the forecasters, then the rest.
run pf-v2 --task pf --iterations 12000 --batch 16 --lr 1e-3 --lr-drops 9000:0.1 \
  --holdout-clips 32 --validate-every 500
run label-v2 "${labeller[@]}" &
run label-v2-noctx "${labeller[@]}" --no-context &
wait
forecaster=(--task forecast --freeze-encoder 0 --encoder-lr-scale 0.1 "${erd_recipe[@]}")
run forecast-v2 "${forecaster[@]}" --init runs/label-v2/best.safetensors &
run forecast-v2-noctx "${forecaster[@]}" --init runs/label-v2-noctx/best.safetensors --no-context &
wait
run pf-v2-small --task pf --init "$pf" "${small[@]}" --iterations 3000 --batch 16 --lr 1e-4 \
  --lr-drops "" --holdout-clips 32 --validate-every 500
run label-v2-small "${labeller[@]}" "${small[@]}" &
# Figure 3's control: the same labeller from a random encoder, trained from the start at the
# full learning rate (a random encoder frozen for 1000 steps, or learning at a tenth of the
# rate, would be a handicap, not the absence of pretraining).
run label-v2-random --task label --init random --freeze-encoder 0 "${erd_recipe[@]}" \
  --encoder-lr-scale 1 &
wait

# 2. What ships (video_recipe.md, "What ships"): the PF as the F32 copy of run 1 (F16 changes
# subject 9's tables: session 35), and the labeller in F16 only where F16 leaves its subject-9
# tables unchanged, else not at all (models/ has no room for its 53 MB of F32; F16 changes them,
# so it is scored from runs/).
pf_file=models/pf-v2.safetensors
[ -f "$pf_file" ] || cp "$pf" "$pf_file"
label_file=models/video-label-v2.safetensors
# (runs/label-v2/f16-differs records a failed check, so that a rerun does not repeat it.)
if [ ! -f "$label_file" ] && [ ! -f runs/label-v2/f16-differs ]; then
  "$erd" -q export --half --model runs/label-v2/best.safetensors --out "$label_file.tmp"
  a=$("$erd" --threads 2 -q video-eval --subject 9 "${R[@]}" --model "$pf" \
    --erd runs/label-v2/best.safetensors | grep '^|')
  b=$("$erd" --threads 2 -q video-eval --subject 9 "${R[@]}" --model "$pf" \
    --erd "$label_file.tmp" | grep '^|')
  if [ "$a" = "$b" ]; then
    mv "$label_file.tmp" "$label_file"
  else
    rm "$label_file.tmp"
    touch runs/label-v2/f16-differs
  fi
fi
[ -f "$label_file" ] || label_file=runs/label-v2/best.safetensors

# 3. Subject 5, once per task.
eval=(--subject 5 --viterbi-lambda 0.02 --results results "${R[@]}")
"$erd" --threads 2 video-eval --task label --model "$pf_file" "${eval[@]}" \
  --erd "$label_file",runs/label-v2-noctx/best.safetensors \
  --erd-names "ERD,ERD-no-context" --name video_label --confusions docs/images/video_confusions.png
"$erd" --threads 2 video-eval --task forecast --model "$pf_file" "${eval[@]}" \
  --erd runs/forecast-v2/best.safetensors,runs/forecast-v2-noctx/best.safetensors \
  --erd-names "ERD,ERD-no-context" --name video_forecast --forecasts docs/images/video_forecast_frames.png
"$erd" --threads 2 video-eval --task label --model runs/pf-v2-small/best.safetensors "${eval[@]}" \
  --erd runs/label-v2-small/best.safetensors --erd-names "ERD-170-videos" --name video_label_small

# 4. The figures.
for joints in all "lower limbs" head shoulders elbows wrists hips knees ankles; do
  tag=${joints// /_}
  "$erd" -q plot --pck results/video_label.csv --joints "$joints" \
    --methods PF,VITERBI,ERD,ERD-no-context,Oracle --title "Labelling (Figure 4), $joints" \
    --out "docs/images/video_label_pck_$tag.png"
  "$erd" -q plot --pck results/video_forecast.csv --joints "$joints" \
    --methods ERD,ERD-no-context,NM,OF,Oracle --title "Forecasting 400 ms (Figure 6), $joints" \
    --out "docs/images/video_forecast_$tag.png"
done
"$erd" -q plot --pck results/video_label_small.csv --methods PF,VITERBI,ERD-170-videos,Oracle \
  --title "Labelling after training on 170 videos (Figure 7)" --out docs/images/video_label_small_pck.png
for column in holdout_pck_0.2 holdout_loss; do
  "$erd" -q plot --log runs/label-v2/holdout.csv,runs/label-v2-random/holdout.csv --column "$column" \
    --names "encoder from the PF,random encoder" --title "Pretraining (Figure 3): subject 9, $column" \
    --out "docs/images/video_pretraining_$column.png"
done
"$erd" -q plot --log runs/label-v2/log.csv,runs/label-v2-random/log.csv \
  --names "encoder from the PF,random encoder" --title "Pretraining (Figure 3): training loss" \
  --out docs/images/video_pretraining_train.png
