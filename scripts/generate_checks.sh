#!/usr/bin/env bash
# Long synthesis checks (issue 3): each shipped motion model continues subject 5's test
# window 0 of walking, eating and smoking (the GPDMs: walking) for 10 s (erd generate); the
# table reports whether the motion froze (mean joint speed over the last 2 s against that
# action's training data) or drifted off the pose manifold (mean per-joint distance to the
# nearest training pose of that action).
# Writes results/generate.md. The GMM model runs twice: its most probable means and sampled.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
out=results/generate.md
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
{
  echo "<!-- command: bash scripts/generate_checks.sh -->"
  echo "<!-- commit: $(git rev-parse --short=12 HEAD) -->"
  echo
  echo "## 10 s of synthesis after subject 5's test window 0 (50 observed frames, 25 fps)"
  echo
  echo "Speed: mean joint speed over the last 2 s (mm/s); a frozen model is near 0. Acceleration:"
  echo "mean joint acceleration over the same frames (mm/s^2); motion that hops back and forth"
  echo "between frames is far above the data's. Both beside the values of the same action's"
  echo "training data. Distance: mean per-joint distance of those frames to the nearest training"
  echo "pose of that action (mm); a model that drifts into poses no person takes grows it."
  echo
  echo "| model | action | speed, last 2 s | data's speed | acceleration, last 2 s | data's acceleration | distance to nearest training pose |"
  echo "|---|---|---:|---:|---:|---:|---:|"
  for spec in erd lstm3lr erd-gmm "erd-gmm --sample" crbm gpdm gpdm-balanced mlp; do
    model="models/${spec%% *}.safetensors"
    [ -f "$model" ] || continue
    extra=()
    [ "$spec" != "${spec%% *}" ] && read -r -a extra <<< "${spec#* }"
    actions=(walking eating smoking)
    [[ $spec == gpdm* ]] && actions=(walking)  # the GPDM models walking only
    for action in "${actions[@]}"; do
      build/erd --threads 1 generate --model "$model" "${extra[@]}" --action "$action" --seconds 10 \
        --out "$tmp/motion.txt" 2> "$tmp/log" || { cat "$tmp/log" >&2; exit 1; }
      speed=$(sed -n 's/.*last 2.0 s: \([0-9.]*\) mm\/s (training data.*: \([0-9.]*\) mm\/s).*/\1 \2/p' "$tmp/log")
      accel=$(sed -n 's/.*acceleration over the last 2.0 s: \([0-9.]*\) mm\/s^2 (training data: \([0-9.]*\) mm\/s^2).*/\1 \2/p' "$tmp/log")
      dist=$(sed -n 's/.*nearest training pose over the last 2.0 s: \([0-9.]*\) mm.*/\1/p' "$tmp/log")
      if [ -z "$speed" ] || [ -z "$accel" ] || [ -z "$dist" ]; then echo "generate_checks.sh: unexpected output:" >&2; cat "$tmp/log" >&2; exit 1; fi
      read -r s d <<< "$speed"
      read -r a da <<< "$accel"
      echo "| ${spec/ --sample/ (sampled, seed 1)} | $action | $s | $d | $a | $da | $dist |"
    done
  done
} > "$out.tmp"
mv "$out.tmp" "$out"  # atomic: a killed run leaves the previous table
echo "wrote $out"
