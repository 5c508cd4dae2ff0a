#!/usr/bin/env python3
"""Issue 40's accuracy guard: a model trained with its products in BF16 against its F32 twin.

Reads the CSV of one `erd eval` of both models (scripts/bf16_guard.sh) and prints a Markdown
page: every srnn8 cell (action x horizon, the mean over the 8 windows) of both models, their
difference, and whether it is within the bound (0.01 rad, issue 40). The guard passes when
every cell is within it; otherwise the page says so, with the largest difference.

    python3 tools/analysis/precision_gap.py results/bf16_guard_mlp.csv F32LABEL BF16LABEL \
        [CONTROL_CSV BASE OTHER...]

The optional control puts the bound beside what F32 alone does: the same count between F32
models of the same recipe that differ only in their seed (BASE against each OTHER, read from
CONTROL_CSV, e.g. results/mlp_ensemble.csv).
"""
import csv
import sys

HORIZONS = ["80", "160", "320", "400", "560", "1000"]
BOUND = 0.01


def cells(path):
    """The srnn8 Euler rows of an erd eval CSV: {(model, action): [6 values]}, and its header."""
    with open(path, newline="") as f:
        header = [line.rstrip("\n")[2:] for line in f if line.startswith("# ")]
    with open(path, newline="") as f:
        rows = [r for r in csv.DictReader(line for line in f if not line.startswith("#"))
                if r.get("protocol", "srnn8") == "srnn8" and r.get("metric", "euler") == "euler"
                and r["status"] == "ok"]
    return {(r["model"], r["action"]): [float(r[h]) for h in HORIZONS] for r in rows}, header


def count_over(by, a_model, b_model, actions):
    diffs = [abs(q - p) for act in actions for p, q in zip(by[(a_model, act)], by[(b_model, act)])]
    return sum(d > BOUND for d in diffs), len(diffs), max(diffs)


def main(path, f32_label, bf16_label, control=None):
    by, header = cells(path)
    models = {m for m, _ in by}
    f32 = next(m for m in models if f32_label in m)
    bf16 = next(m for m in models if bf16_label in m)
    actions = [a for (m, a) in by if m == f32 and (bf16, a) in by]
    print("# BF16 against F32: the accuracy guard of issue 40\n")
    print("Regenerate: `bash scripts/bf16_guard.sh` (trains the BF16 model, about 45 minutes on one")
    print("thread, then evaluates both). The evaluation it reads:\n")
    for line in header:
        print(f"    {line}")
    print(f"\nF32: `{f32}`. BF16: `{bf16}`. Euler error (radians), srnn8 (subject 5, 8 windows per")
    print(f"action); a cell passes when |BF16 - F32| <= {BOUND}.\n")
    print("| action | model | " + " | ".join(HORIZONS) + " |")
    print("|---|---|" + "---:|" * len(HORIZONS))
    worst, failed = 0.0, []
    for a in actions:
        x, y = by[(f32, a)], by[(bf16, a)]
        d = [q - p for p, q in zip(x, y)]
        print(f"| {a} | F32 | " + " | ".join(f"{v:.3f}" for v in x) + " |")
        print(f"| | BF16 | " + " | ".join(f"{v:.3f}" for v in y) + " |")
        print(f"| | difference | " + " | ".join(
            f"{v:+.3f}" + ("" if abs(v) <= BOUND else " **over**") for v in d) + " |")
        for h, v in zip(HORIZONS, d):
            worst = max(worst, abs(v))
            if abs(v) > BOUND:
                failed.append(f"{a} {h} ms ({v:+.3f})")
    n = len(actions) * len(HORIZONS)
    print()
    if failed:
        print(f"**The guard fails**: {len(failed)} of {n} cells differ by more than {BOUND}: "
              + ", ".join(failed) + f". The largest difference is {worst:.3f}.")
    else:
        print(f"**The guard passes**: all {n} cells within {BOUND}; the largest difference is "
              f"{worst:.3f}.")
    if control:
        cpath, base, others = control[0], control[1], control[2:]
        cby, cheader = cells(cpath)
        cmodels = {m for m, _ in cby}
        base_model = next(m for m in cmodels if m.endswith("(" + base + ")"))
        print(f"\nThe bound beside F32's own spread: the same count between F32 models of the same "
              f"recipe that differ only in their seed (read from `{cpath}`, made by the script its "
              f"header names).\n")
        print("| F32 model | against | cells over the bound | largest difference |")
        print("|---|---|---:|---:|")
        over, cn, cworst = count_over(by, f32, bf16, actions)
        print(f"| `{f32}` | BF16, the same seed | {over} of {cn} | {cworst:.3f} |")
        for other in others:
            other_model = next(m for m in cmodels if m.endswith("(" + other + ")"))
            common = [a for a in actions if (base_model, a) in cby and (other_model, a) in cby]
            over, cn, cworst = count_over(cby, base_model, other_model, common)
            print(f"| `{base_model}` | `{other_model}` (another seed, F32) | {over} of {cn} | "
                  f"{cworst:.3f} |")


if __name__ == "__main__":
    main(sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4:] or None)
