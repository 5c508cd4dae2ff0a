#!/usr/bin/env bash
# Snapshot averaging for an ERD-family run (issue 3): every run of consecutive snapshots
# (erd train --keep-every) of RUN from iteration FROM on, of at least MIN snapshots, is averaged
# (erd export --average)
# and scored on the held-out tails the run selected its best.safetensors on (erd eval
# --holdout), never on the test subject. Prints one CSV row per candidate (single snapshots
# too, for reference): first,last,snapshots,score, where score is erd train's held-out score
# (the mean over the actions of the mean over the six standard horizons). The lowest-scoring
# average of MIN or more snapshots is kept as RUN/average-best.safetensors (F32; its
# provenance lists the snapshots) and named on stderr. HOLDOUT is the run's --holdout frame
# count, or subject:S for a run trained with --holdout-subject S.
#
#   bash scripts/average_snapshots.sh runs/erd-b100-ho-s2 150 walking,eating,smoking 2 3200 > swa.csv
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "$root"
run="${1:?usage: average_snapshots.sh RUN HOLDOUT ACTIONS [MIN [FROM]]}"
holdout="${2:?held-out frames or subject:S, as the run was trained with}"
case "$holdout" in
  subject:*) held=(--holdout-subject "${holdout#subject:}") ;;
  *) held=(--holdout "$holdout") ;;
esac
actions="${3:?actions, as the run was trained with}"
min="${4:-2}"
from="${5:-0}"
erd="${ERD:-build/erd}"
threads="${ERD_THREADS:-2}"
iteration() { local f="${1##*/snapshot-}"; echo "${f%.safetensors}"; }
snaps=()
while read -r f; do
  [ "$(iteration "$f")" -ge "$from" ] && snaps+=("$f")
done < <(ls "$run"/snapshot-*.safetensors 2>/dev/null | sort -V)
[ "${#snaps[@]}" -ge "$min" ] || { echo "$run: fewer than $min snapshots" >&2; exit 1; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# erd train's held-out score of one model file, from the stable CSV form of erd eval.
score() {
  "$erd" --threads "$threads" eval -q "${held[@]}" --actions "$actions" --model "$1" \
    --format csv | awk -F, 'NR > 1 && $3 == "ok" {
      s = 0; for (i = 4; i <= NF; ++i) s += $i; total += s / (NF - 3); n++ }
      END { if (n == 0) exit 1; printf "%.6f\n", total / n }'
}

echo "first,last,snapshots,score"
best_score="" best_file=""
for ((i = 0; i < ${#snaps[@]}; ++i)); do
  for ((j = i; j < ${#snaps[@]}; ++j)); do
    count=$((j - i + 1))
    if [ "$count" -eq 1 ]; then
      model="${snaps[i]}"
    else
      [ "$count" -ge "$min" ] || continue
      model="$tmp/average.safetensors"
      list="$(IFS=,; echo "${snaps[*]:i:count}")"
      "$erd" export -q --average --model "$list" --out "$model"
    fi
    s="$(score "$model")"
    echo "$(iteration "${snaps[i]}"),$(iteration "${snaps[j]}"),$count,$s"
    if [ "$count" -ge "$min" ] && [ "$count" -gt 1 ] &&
       { [ -z "$best_score" ] || awk -v a="$s" -v b="$best_score" 'BEGIN { exit !(a < b) }'; }; then
      best_score="$s"
      best_file="$(iteration "${snaps[i]}")-$(iteration "${snaps[j]}")"
      mv "$model" "$tmp/best.safetensors"
    fi
  done
done
[ -n "$best_file" ] || { echo "no average of $min or more snapshots" >&2; exit 1; }
mv "$tmp/best.safetensors" "$run/average-best.safetensors"
echo "lowest held-out score of an average: $best_score (snapshots $best_file) -> $run/average-best.safetensors" >&2
