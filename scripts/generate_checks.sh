#!/usr/bin/env bash
# Long synthesis checks (issue 3): each shipped motion model continues each of subject 5's 8
# test windows of walking, eating and smoking (the GPDMs: walking) for 10 s (erd generate);
# the tables report whether the motion froze (mean joint speed over the last 2 s against that
# action's training data) or drifted off the pose manifold (mean per-joint distance to the
# nearest training pose of that action). The first table is window 0 alone, the second all 8:
# one prefix is a noisy verdict (a model that walks on from one window may freeze on the
# next; results/erd_generation_by_iterate.md).
# Writes results/generate.md. The GMM model runs twice: its most probable means and sampled.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
[ "${ERD_SKIP_BUILD:-0}" = 1 ] || { bash scripts/setup.sh; bash scripts/build.sh; }
out=results/generate.md
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
# One row per model, action and window: name action window speed data_speed accel data_accel distance
rows="$tmp/rows.tsv"
: > "$rows"
for spec in erd lstm3lr erd-gmm "erd-gmm --sample" crbm gpdm gpdm-balanced mlp; do
  model="models/${spec%% *}.safetensors"
  [ -f "$model" ] || continue
  extra=()
  [ "$spec" != "${spec%% *}" ] && read -r -a extra <<< "${spec#* }"
  actions=(walking eating smoking)
  [[ $spec == gpdm* ]] && actions=(walking)  # the GPDM models walking only
  for action in "${actions[@]}"; do
    for window in 0 1 2 3 4 5 6 7; do
      build/erd --threads 1 generate --model "$model" "${extra[@]}" --action "$action" \
        --window "$window" --seconds 10 --out "$tmp/motion.txt" 2> "$tmp/log" || { cat "$tmp/log" >&2; exit 1; }
      speed=$(sed -n 's/.*last 2.0 s: \([0-9.]*\) mm\/s (training data.*: \([0-9.]*\) mm\/s).*/\1 \2/p' "$tmp/log")
      accel=$(sed -n 's/.*acceleration over the last 2.0 s: \([0-9.]*\) mm\/s^2 (training data: \([0-9.]*\) mm\/s^2).*/\1 \2/p' "$tmp/log")
      dist=$(sed -n 's/.*nearest training pose over the last 2.0 s: \([0-9.]*\) mm.*/\1/p' "$tmp/log")
      if [ -z "$speed" ] || [ -z "$accel" ] || [ -z "$dist" ]; then echo "generate_checks.sh: unexpected output:" >&2; cat "$tmp/log" >&2; exit 1; fi
      printf '%s\t%s\t%s\t%s\t%s\t%s\n' "${spec/ --sample/ (sampled, seed 1)}" "$action" "$window" \
        "${speed/ /$'\t'}" "${accel/ /$'\t'}" "$dist" >> "$rows"
    done
  done
done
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
  awk -F'\t' '$3 == 0 { printf "| %s | %s | %s | %s | %s | %s | %s |\n", $1, $2, $4, $5, $6, $7, $8 }' "$rows"
  echo
  echo "## The same over all 8 test windows of subject 5"
  echo
  echo "Speed and distance as above, for each of the 8 windows: their median and range. Frozen:"
  echo "the windows whose speed over the last 2 s is below a quarter of the data's."
  echo
  echo "| model | action | speed, last 2 s: median (min-max) | data's speed | frozen windows | distance: median (min-max) |"
  echo "|---|---|---:|---:|---:|---:|"
  # Rows of one model and action are consecutive; the median of 8 is the mean of the middle two.
  awk -F'\t' '
    function median(a, n,   i, j, t) {
      for (i = 2; i <= n; ++i) for (j = i; j > 1 && a[j - 1] > a[j]; --j) { t = a[j]; a[j] = a[j - 1]; a[j - 1] = t }
      return n % 2 ? a[(n + 1) / 2] : (a[n / 2] + a[n / 2 + 1]) / 2
    }
    function flush(   ms, md) {
      if (n == 0) return
      ms = median(sp, n); lo = sp[1]; hi = sp[n]
      md = median(di, n)
      printf "| %s | %s | %.1f (%.1f-%.1f) | %s | %d of %d | %.1f (%.1f-%.1f) |\n", name, action, ms, lo, hi, data, frozen, n, md, di[1], di[n]
      n = 0; frozen = 0
    }
    $1 != name || $2 != action { flush(); name = $1; action = $2; data = $5 }
    { ++n; sp[n] = $4; di[n] = $8; if ($4 < 0.25 * $5) ++frozen }
    END { flush() }' "$rows"
} > "$out.tmp"
mv "$out.tmp" "$out"  # atomic: a killed run leaves the previous table
echo "wrote $out"
