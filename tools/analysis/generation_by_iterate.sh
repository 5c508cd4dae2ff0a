#!/usr/bin/env bash
# Does a training run's long synthesis freeze, and from which iterate on? (issue 3: the ERD
# shipped in session 27 slows down after about 4 s of 10 s walking synthesis.) Every kept
# snapshot of RUN (erd train --keep-every) continues the last 50 frames of each FILE for 10 s
# (erd generate --input); one CSV row per snapshot and file: iteration,file,speed,distance,
# the mean joint speed over the last 2 s (mm/s) and the mean per-joint distance of those
# frames to the nearest training pose (mm). The files should be held-out data (e.g. subject 9
# for a run trained with --holdout-subject 9), never the test subject, so that a rule may use
# the result. The data's own speeds per action are in results/generate.md.
#
#   bash tools/analysis/generation_by_iterate.sh runs/erd-j025-s9 \
#     ../shared/data/h3.6m/dataset/S9/walking_1.txt.zst ../shared/data/h3.6m/dataset/S9/eating_1.txt.zst
set -euo pipefail
run="${1:?usage: generation_by_iterate.sh RUN FILE...}"
shift
[ $# -gt 0 ] || { echo "generation_by_iterate.sh: no input files given" >&2; exit 2; }
erd="${ERD:-build/erd}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
echo "iteration,file,speed,distance"
for it in $(ls "$run" | sed -n 's/^snapshot-\([0-9]*\)\.safetensors$/\1/p' | sort -n); do
  snap="$run/snapshot-$it.safetensors"
  for file in "$@"; do
    "$erd" --threads 1 generate --model "$snap" --input "$file" --seconds 10 \
      --out "$tmp/motion.txt" 2> "$tmp/log" || { cat "$tmp/log" >&2; exit 1; }
    speed=$(sed -n 's/.*speed over the last 2.0 s: \([0-9.]*\) mm\/s.*/\1/p' "$tmp/log")
    dist=$(sed -n 's/.*nearest training pose over the last 2.0 s: \([0-9.]*\) mm.*/\1/p' "$tmp/log")
    if [ -z "$speed" ] || [ -z "$dist" ]; then
      echo "generation_by_iterate.sh: unexpected output of $erd generate:" >&2
      cat "$tmp/log" >&2
      exit 1
    fi
    echo "$it,${file##*/},$speed,$dist"
  done
done
