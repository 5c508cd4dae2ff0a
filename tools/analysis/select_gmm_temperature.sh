#!/usr/bin/env bash
# The ERD-GMM's sampling temperature by the rule of docs/experiments/erd_gmm_temperature.md,
# for any ERD-GMM file: the five (mixture, variance) candidates sample 10 s after subject 9's
# prefixes (ending at frames 100, 350, 600) of walking and eating, seed 1; the lowest mean
# share of 2 s windows out of bounds over the two actions wins, a tie (within 0.1 point) going
# to the lower maximum acceleration ratio. Held-out data only: subject 5 is never read.
#
#   ERD=build/erd bash tools/analysis/select_gmm_temperature.sh MODEL OUT_DIR > selection.csv
#
# Writes OUT_DIR/gmm_t_M_V.{md,csv,speed.csv} (skipping a candidate whose report exists) and
# prints one CSV row per candidate, then "chosen,M,V".
set -euo pipefail
[ $# -eq 2 ] || { echo "usage: $0 MODEL OUT_DIR" >&2; exit 2; }
model=$1
out=$2
erd="${ERD:-build/erd}"
mkdir -p "$out"
# column_of REPORT.md ACTION FIELD: a field of the model's row of that action in the report's
# table (the real motion's rows left out), split on " | ": 8 is the share of 2 s windows out
# of bounds ("3.7 %", printed without the %), 12 the maximum acceleration ratio.
column_of() {
  awk -F' \\| ' -v a="$2" -v c="$3" '$1 !~ /real motion/ && $2 == a && $1 ~ /^\| / {
      v = $c; sub(/ %$/, "", v); print v; exit }' "$1"
}
echo "mixture,variance,walking_out_pct,eating_out_pct,mean_out_pct,acceleration_max"
best=""
best_mean=""
best_accel=""
for candidate in 1:1 1:0.1 1:0.01 1:0 0.5:0; do
  m=${candidate%:*}
  v=${candidate#*:}
  report="$out/gmm_t_${m}_${v}"
  if [ ! -f "$report.md" ]; then
    "$erd" --threads 1 -q generate --report "$(basename "$report")" --results "$out" \
      --model "$model" --sample --temperature "$m" --variance-temperature "$v" --seed 1 \
      --actions walking,eating --seconds 10 --prefixes subject:9 --starts 100,350,600 > /dev/null
  fi
  w=$(column_of "$report.md" walking 8)
  e=$(column_of "$report.md" eating 8)
  aw=$(column_of "$report.md" walking 12)
  ae=$(column_of "$report.md" eating 12)
  mean=$(awk -v a="$w" -v b="$e" 'BEGIN { printf "%.2f", (a + b) / 2 }')
  accel=$(awk -v a="$aw" -v b="$ae" 'BEGIN { print (a > b) ? a : b }')
  echo "$m,$v,$w,$e,$mean,$accel"
  if [ -z "$best" ] || awk -v s="$mean" -v b="$best_mean" -v x="$accel" -v bx="$best_accel" \
    'BEGIN { exit !(s < b - 0.1 || (s <= b + 0.1 && x < bx)) }'; then
    best=$candidate
    best_mean=$mean
    best_accel=$accel
  fi
done
echo "chosen,${best%:*},${best#*:}"
