# shellcheck shell=bash
# What the long-synthesis selection tools share (select_long_synthesis.sh,
# select_feedback_noise.sh), sourced by both.

# alive_of REPORT.csv: "ALIVE TOTAL", the alive continuations of an erd generate --report
# and how many there are, the real motion's rows left out.
alive_of() {
  grep -v '^#' "$1" | awk -F, 'NR > 1 && $1 !~ /^real motion/ { n++; a += $4 }
    END { print a + 0, n + 0 }'
}

# within SCORE BASE: 1 when SCORE is at most 1.05 x BASE (the rules' forecast ceiling), else 0.
within() { awk -v s="$1" -v b="$2" 'BEGIN { print (s <= 1.05 * b) ? 1 : 0 }'; }

# beats ALIVE KEY BEST_ALIVE BEST_KEY: 1 when a candidate has more alive continuations than the
# best so far, or as many and a lower tie-breaking KEY; an empty BEST_KEY is no best yet.
beats() {
  awk -v a="$1" -v k="$2" -v ba="$3" -v bk="${4:-1e9}" \
    'BEGIN { print (a > ba || (a == ba && k < bk)) ? 1 : 0 }'
}
