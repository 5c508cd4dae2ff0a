#!/usr/bin/env bash
# The all-MLP model's ablation (issue 9): what each design choice buys.
#   bash scripts/mlp_ablation.sh        every variant with the same shortened budget (5000
#       iterations, lr x1/30 after 4000, batch 256, seed 1), scored on the 256 windows, into
#       results/mlp_ablation.{md,csv,json} and one line per variant into
#       results/mlp_ablation_summary.md. One thread per run, two runs at a time (a pair took
#       18-26 minutes on the two cores, so the eight take about 1.5 hours).
#   bash scripts/mlp_ablation.sh full   the variants that helped at 5000 iterations, again with
#       the shipped model's whole schedule (20,000 iterations, x1/30 after 15,000, seed 1; the
#       base is models/mlp.safetensors itself), scored on the 8 and the 256 windows, into
#       results/mlp_ablation_full.* and results/mlp_ablation_full_summary.md (two runs side by
#       side: about 45 minutes on two free cores).
# Each run checkpoints and resumes, so the script can be run again after a kill.
# writes: results/mlp_ablation{,_full}.{md,csv,json} results/mlp_ablation{,_full}_summary.md
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
# One line per variant: name | what it changes on the erd train command line | what that
# means (the summary's words).
variant_table='
base||the shipped recipe (DCT, layer norm, residual output, time reversal, velocity loss, 50 observed frames, all 15 actions)
no-dct|--mlp-no-dct|no DCT: the blocks mix raw frames
no-residual|--mlp-no-residual|no residual output: the network predicts the poses, not their change from the last observed frame
no-norm|--mlp-no-norm|no layer norm in the blocks
no-reverse|--mlp-no-reverse|no time-reversed training windows
no-velocity-loss|--mlp-velocity-weight 0|pose loss only (no velocity term)
observe-25|--mlp-observed 25|25 observed frames instead of 50
three-actions|--actions walking,eating,smoking|trained on walking, eating and smoking only
'
schedule=${1:-short}
case "$schedule" in
  short) iterations=5000 drop=4000 runs=runs/mlp-ablation result=mlp_ablation protocols=w256
         keep='' train=(--model mlp --iterations "$iterations" --lr-drops "$drop:0.0333333333333"
                        --checkpoint-every 500 --validate-every 0) ;;
  full) source scripts/mlp_recipe.sh
        iterations=20000 drop=15000 runs=runs/mlp-ablation-full result=mlp_ablation_full
        protocols=srnn8,w256 keep=' base no-reverse no-velocity-loss ' train=("${mlp_recipe[@]}") ;;
  *) echo "usage: $0 [short|full]" >&2; exit 2 ;;
esac
order=()
declare -A variants what
while IFS='|' read -r name flags meaning; do
  [ -n "$name" ] || continue
  [ -z "$keep" ] || [[ "$keep" == *" $name "* ]] || continue
  order+=("$name")
  variants[$name]=$flags
  what[$name]=$meaning
done <<< "$variant_table"
# The file each variant is scored from; with the whole schedule the base is the shipped model
# (scripts/train_mlp.sh runs exactly that command), so it is not trained again.
model_of() {
  if [ "$schedule" = full ] && [ "$1" = base ]; then echo models/mlp.safetensors
  else echo "$runs/$1/checkpoint.safetensors"; fi
}
run() {
  local name=$1 out="$runs/$1" resume=()
  [ "$(model_of "$name")" = "$out/checkpoint.safetensors" ] || return 0
  [ -f "$out/done" ] && return 0
  [ -f "$out/checkpoint.safetensors" ] && resume=(--resume)
  # shellcheck disable=SC2086
  build/erd --threads 1 -q train "${train[@]}" ${variants[$name]} --out "$out" "${resume[@]}" \
    && touch "$out/done"
}
for ((i = 0; i < ${#order[@]}; i += 2)); do
  run "${order[i]}" &
  [ $((i + 1)) -lt ${#order[@]} ] && run "${order[i + 1]}" &
  wait
done
models=""
for name in "${order[@]}"; do models+="${models:+,}$(model_of "$name")"; done
build/erd --threads 1 eval --model "$models" --actions all --protocol "$protocols" \
  --compare hisrepitself \
  --note "mlp ablation: every variant $iterations iterations (lr 3e-4, x1/30 after $drop), seed 1; the row names say what was changed from the shipped recipe" \
  --results results --name "$result"
# One line per variant and protocol: the mean over the 11 testable actions (as in each section
# of results/$result.md) and its difference from the base recipe.
csv=results/$result.csv
{
  echo "<!-- command: bash scripts/mlp_ablation.sh $schedule (from $csv) -->"
  echo "<!-- commit: $(sed -n 's/^# commit: //p' "$csv") -->"
  for protocol in ${protocols//,/ }; do
    echo
    echo "## The all-MLP model's ablation: mean Euler error over the 11 testable actions, $protocol"
    echo
    echo "Every variant: $iterations iterations (lr 3e-4, x1/30 after $drop), batch 256, seed 1, one run each;"
    if [ "$schedule" = full ]; then budget="the shipped model's own schedule."
    else budget="the shipped model trains 20,000."; fi
    echo "$budget Differences of 0.01 are within what another seed could give."
    echo "Each line is the mean of that variant's 11 per-action rows in results/$result.md."
    echo
    echo "| variant | what changed | 80 | 160 | 320 | 400 | 560 | 1000 | 400 ms vs base | 1000 ms vs base |"
    echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|"
    for name in "${order[@]}"; do
      # The CSV has protocol and metric columns only when it holds several protocols.
      awk -F, -v m="mlp ($(model_of "$name"))" -v base="mlp ($(model_of base))" -v name="$name" \
          -v what="${what[$name]}" -v protocol="$protocol" '
        /^#/ { next }
        !header { for (i = 1; i <= NF; i++) col[$i] = i; header = 1; next }
        ("protocol" in col) && ($col["protocol"] != protocol || $col["metric"] != "euler") { next }
        $col["status"] != "ok" { next }
        { first = col["80"] }
        $col["model"] == m { n++; for (i = 0; i < 6; i++) s[i] += $(first + i) }
        $col["model"] == base { nb++; b400 += $(first + 3); b1000 += $(first + 5) }
        END {
          printf "| %s | %s |", name, what
          for (i = 0; i < 6; i++) printf " %.3f |", s[i] / n
          printf " %+.3f | %+.3f |\n", s[3] / n - b400 / nb, s[5] / n - b1000 / nb
        }' "$csv"
    done
  done
} > "results/${result}_summary.md.tmp"
mv "results/${result}_summary.md.tmp" "results/${result}_summary.md"
echo "wrote results/${result}_summary.md"
