#!/usr/bin/env bash
# A minute of synthesis per action, beside subject 5's real motion (issue 43, "Show it"): the
# model (default the shipped ERD, the paper's) continues subject 5's first test window of
# walking, eating and smoking for 61.6 s, and subject 5's first take of the action is its
# real motion. Both rows start 1.6 s in: each take opens with its calibration pose (arms
# out), which the synthesis is not asked to make. No number is computed here; the frozen or
# drifting spans are counted by scripts/generate_checks.sh (results/generate.md).
# Writes, per action: docs/videos/synthesis_60s_ACTION.mp4 (60 s, H.264), the first 10 s as
# docs/images/synthesis_10s_ACTION.gif and a filmstrip every 5 s,
# docs/images/synthesis_60s_ACTION.png.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
erd="${ERD:-build/erd}"
model="${MODEL:-models/erd.safetensors}"
# The folder erd itself reads ($ERD_DATA, else its default), as erd info names it.
data=$("$erd" -q info | sed -n 's/^data: //p' | head -n 1)
name=$(basename "$model" .safetensors)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p docs/videos docs/images
for action in walking eating smoking; do
  real="$data/S5/${action}_1.txt"
  # The take at 25 fps (every other frame of 50), as the synthesis; the row labels are the
  # file names.
  if [ -f "$real" ]; then cat "$real"; else zstdcat "$real.zst"; fi |
    awk 'NR % 2 == 1' > "$work/real, S5 ${action}_1.txt"
  "$erd" -q generate --data "$data" --model "$model" --action "$action" --window 0 \
    --seconds 61.6 --out "$work/$name, S5 window 0.txt"
  both=(--motion "$work/real, S5 ${action}_1.txt" --motion "$work/$name, S5 window 0.txt"
        --fps 25 --start 40)
  "$erd" -q render "${both[@]}" --every 1 --count 1500 --size 160 \
    --out "docs/videos/synthesis_60s_$action.mp4"
  "$erd" -q render "${both[@]}" --every 2 --count 125 --size 120 \
    --out "docs/images/synthesis_10s_$action.gif"
  "$erd" -q render "${both[@]}" --every 125 --count 12 --size 100 \
    --out "docs/images/synthesis_60s_$action.png"
done
