#!/usr/bin/env python3
"""How far each model's score on the standard 8 windows sits from its score on every window.

Reads the CSVs of `erd eval --protocol srnn8,w256,all` (scripts/all_windows.sh) and prints a
Markdown page: for every model and action, its Euler error beside zero-velocity's on the same
windows, and the ratio of the two. A window set that is harder for everyone raises both; the
ratio cancels that, so a ratio that grows from the 8 windows to all of them is a score the 8
windows flatter. The gap is (ratio on all windows) / (ratio on srnn8) - 1; at 10 % or more it
is marked large.

    python3 tools/analysis/window_gap.py results/all_windows_*.csv > results/all_windows.md
"""
import csv
import sys
from collections import defaultdict

HORIZONS = ["80", "160", "320", "400", "560", "1000"]
LARGE = 0.10


def read(path):
    header, rows = [], []
    with open(path, newline="") as f:
        lines = [line for line in f if not line.startswith("#")]
    with open(path, newline="") as f:
        header = [line.rstrip("\n")[2:] for line in f if line.startswith("# ")]
    for r in csv.DictReader(lines):
        if r["metric"] == "euler" and r["status"] == "ok":
            rows.append(r)
    return header, rows


def mean6(r):
    return sum(float(r[h]) for h in HORIZONS) / len(HORIZONS)


def main(paths):
    print("# The shipped models on every window, against zero-velocity\n")
    print("Regenerate: `bash scripts/all_windows.sh` (the evaluations, about 10 minutes on one thread),")
    print("or `ERD_SKIP_EVAL=1 bash scripts/all_windows.sh` (this page from the CSVs beside it).\n")
    print("Subject 5, Euler-angle error (radians). `srnn8`: the standard 8 windows an action, which")
    print("every published number and every past choice of ours looked at; `w256`: HisRepItself's 256;")
    print("`all`: every start 5 frames apart. \"error\" is the mean over 80, 160, 320, 400, 560 and")
    print("1000 ms; \"ratio\" divides it by zero-velocity's on the same windows, which cancels how much")
    print("harder a window set is for everyone. gap = ratio(all) / ratio(srnn8) - 1: a positive gap is")
    print(f"a score the 8 windows flatter; at {LARGE:.0%} or more it is marked **large**. No model was")
    print("chosen on any of these windows here.\n")
    for path in paths:
        header, rows = read(path)
        print(f"## `{path}`\n")
        for line in header:
            if line.startswith("command:") or line.startswith("commit:"):
                print(f"- {line}")
        print()
        by = defaultdict(dict)  # (model, action) -> protocol -> row
        models, actions = [], []
        for r in rows:
            by[(r["model"], r["action"])][r["protocol"]] = r
            if r["model"] not in models:
                models.append(r["model"])
            if r["action"] not in actions:
                actions.append(r["action"])
        zv = "zero-velocity"
        for m in models:
            if m == zv:
                continue
            print(f"### {m}\n")
            lines, gaps = [], []
            for a in actions:
                own, base = by.get((m, a), {}), by.get((zv, a), {})
                if not all(p in own and p in base for p in ("srnn8", "w256", "all")):
                    continue
                ratio = {p: mean6(own[p]) / mean6(base[p]) for p in ("srnn8", "w256", "all")}
                r80 = {p: float(own[p]["80"]) / float(base[p]["80"]) for p in ("srnn8", "all")}
                gap = ratio["all"] / ratio["srnn8"] - 1
                gaps.append((gap, a))
                mark = " **large**" if gap >= LARGE else ""
                lines.append(f"| {a} | {mean6(own['srnn8']):.3f} | {mean6(base['srnn8']):.3f} | {ratio['srnn8']:.3f} "
                             f"| {ratio['w256']:.3f} | {mean6(own['all']):.3f} | {mean6(base['all']):.3f} "
                             f"| {ratio['all']:.3f} | {r80['srnn8']:.3f} / {r80['all']:.3f} | {gap:+.1%}{mark} |")
            large = [f"{a} ({g:+.1%})" for g, a in sorted(gaps, reverse=True) if g >= LARGE]
            worst = max(gaps)
            print(f"Largest gap: {worst[1]}, {worst[0]:+.1%}. " +
                  (f"Large: {', '.join(large)}: there the 8 windows flatter this model, and its "
                   "8-window claim is read with that." if large else
                   f"No action's gap reaches {LARGE:.0%}."))
            print()
            print("| action | srnn8 error | ZV | ratio | w256 ratio | all error | ZV | ratio | 80 ms ratio srnn8 / all | gap |")
            print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|")
            print("\n".join(lines))
            print()


if __name__ == "__main__":
    if len(sys.argv) < 2:
        sys.exit("usage: window_gap.py RESULTS.csv [...]")
    main(sys.argv[1:])
