#!/usr/bin/env bash
# Long synthesis of every shipped motion model (issue 43): each continues each of subject 5's
# 8 test windows of every action it was trained on for 10 s and for 60 s
# (erd generate --report; docs/spec/long_synthesis.md), judged in 2 s windows against the
# real motion of the action, with NPSS and PSKL; the real motion itself judged the same way.
# Writes results/generate.md (both tables, the commands), results/generate_{10,60}s.{md,csv,
# speed.csv} and the speed-against-time plots docs/images/generate_speed_ACTION.png.
# The GMM model runs twice: its most probable means and sampled (temperature 1, seed 1).
# The 10 s reports take about 25 minutes on one thread, the 60 s ones several times that (the
# GPDM alone 5 minutes a model). ERD_SKIP_GENERATE=1 only reassembles generate.md from the
# reports already in results/ (a section whose report is missing says so).
# writes: results/generate_{10,60}s{,_sampled,_gmm_t05_v0}.{md,csv,speed.csv}
# writes: results/generate_60s_networks.{md,csv,speed.csv} results/generate.md
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
erd="${ERD:-build/erd}"
models=()
for m in erd lstm3lr erd-gmm crbm gpdm gpdm-balanced mlp mlp-ensemble; do
  [ -f "models/$m.safetensors" ] && models+=("models/$m.safetensors")
done
list=$(IFS=,; echo "${models[*]},zero-velocity")
# The 11 testable actions: the ERD family and the CRBM are judged on their three, the GPDMs on
# walking, the MLPs on all (erd generate --report keeps the actions a model was trained on).
actions=all
for seconds in 10 60; do
  [ "${ERD_SKIP_GENERATE:-0}" = 1 ] && break
  "$erd" --threads 1 generate --report "generate_${seconds}s" --results results --model "$list" \
    --actions "$actions" --seconds "$seconds" > /dev/null
  "$erd" --threads 1 generate --report "generate_${seconds}s_sampled" --results results \
    --model models/erd-gmm.safetensors --sample --temperature 1 --seed 1 --actions "$actions" \
    --seconds "$seconds" > /dev/null
done
# The networks alone at 60 s (about 3 minutes; the full 60 s report above waits on the GPDMs),
# and the ERD-GMM at the temperature docs/experiments/erd_gmm_temperature.md chose on subject 9.
if [ "${ERD_SKIP_GENERATE:-0}" != 1 ]; then
  "$erd" --threads 1 generate -q --report generate_60s_networks --results results --model \
    models/erd.safetensors,models/lstm3lr.safetensors,models/erd-gmm.safetensors,models/mlp.safetensors,models/mlp-ensemble.safetensors \
    --actions walking,eating,smoking --seconds 60 > /dev/null
  for seconds in 10 60; do
    "$erd" --threads 1 generate -q --report "generate_${seconds}s_gmm_t05_v0" --results results \
      --model models/erd-gmm.safetensors --sample --temperature 0.5 --variance-temperature 0 \
      --seed 1 --actions walking,eating,smoking --seconds "$seconds" > /dev/null
  done
fi
# Speed against time: every model of the full 60 s report, else the networks' one.
speed=results/generate_60s.speed.csv
[ -f "$speed" ] || speed=results/generate_60s_networks.speed.csv
for action in walking eating smoking; do
  [ -f "$speed" ] || break
  "$erd" -q plot --speed "$speed" --action "$action" --width 1000 \
    --out "docs/images/generate_speed_$action.png"
done
body() {
  if [ -f "$1" ]; then sed -n '/^Long synthesis/,$p' "$1"; else echo "Not run yet: $1 is missing (bash scripts/generate_checks.sh makes it)."; fi
}
sampled() {
  if [ -f "$1" ]; then sed -n '/^| model/,$p' "$1" | grep -v '^| real motion'; else echo "Not run yet: $1 is missing."; fi
}
{
  echo "<!-- command: bash scripts/generate_checks.sh -->"
  echo "<!-- commit: $(git rev-parse --short=12 HEAD) -->"
  echo
  echo "# Long synthesis of the shipped models"
  echo
  echo "Every model continues each of subject 5's 8 test windows of the actions it was trained"
  echo "on. The bounds, NPSS and PSKL are defined in [docs/spec/long_synthesis.md](../docs/spec/long_synthesis.md);"
  echo "one row per continuation, with its named segments and their times, is in the CSV files"
  echo "beside this one (generate_10s.csv, generate_60s.csv). The real-motion rows judge subject 5's"
  echo "own motion, cut to the synthesis length, with the same bounds: where they are not alive"
  echo "either, the bounds flag the data itself (eating pauses and reaches), and a model's count"
  echo "of alive continuations is to be read against that row, not against all of them."
  echo
  echo "## 60 s"
  echo
  body results/generate_60s.md
  echo
  echo "Sampled ERD-GMM (temperature 1):"
  echo
  sampled results/generate_60s_sampled.md
  echo
  if [ -f results/generate_60s.speed.csv ]; then
    for action in walking eating smoking; do
      echo "![speed, $action](../docs/images/generate_speed_$action.png)"
    done
  fi
  echo
  echo "## 10 s"
  echo
  body results/generate_10s.md
  echo
  echo "Sampled ERD-GMM (temperature 1):"
  echo
  sampled results/generate_10s_sampled.md
} > results/generate.md.tmp
mv results/generate.md.tmp results/generate.md  # atomic: a killed run leaves the previous table
echo "wrote results/generate.md"
