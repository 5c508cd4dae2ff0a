# How far a model's first predicted frame moves the torso and head from the last observed pose
# towards the training subjects' mean pose (issue 3: the ERD's first-frame jump on subject 5).
# For joint j with exp-map triple a (last observed frame), m (mean over the training subjects'
# frames of the action, 25 fps, both phases) and q (the model's first prediction), the pull is
# lambda = (q - a).(m - a) / |m - a|^2: 0 keeps the observed pose, 1 jumps to the mean. Printed
# per model and joint: the median over windows, and how far the observed pose is from the mean
# in units of the training std (the mean over windows of |(a - m) / std|, dims with std > 1e-4).
# Windows: 50 observed frames starting every 60 frames (25 fps) from frame 100 of each sub-action
# of subject 5, and, for contrast, one starting 150 frames before the end of every training file
# (erd train --holdout 150's tails: frames the shipped models never trained on).
#
#   /usr/bin/python3 tools/analysis/posture_pull.py --action walking \
#     models/erd.safetensors models/lstm3lr.safetensors
import argparse
import io
import os
import subprocess
import sys
import tempfile

import numpy as np

JOINTS = {"RightToeBase": 4, "Spine1": 12, "Neck": 13, "Head": 14}  # joint -> index j (dims 3j+3)
TRAIN = (1, 6, 7, 8, 9, 11)


def load(path):
    text = subprocess.run(["zstd", "-dc", path], capture_output=True, check=True).stdout.decode()
    frames = np.loadtxt(io.StringIO(text), delimiter=",")
    return frames[::2], frames[1::2]  # the even and odd 25 fps streams


def first_prediction(erd, model, prefix, tmp):
    src, dst = os.path.join(tmp, "prefix.txt"), os.path.join(tmp, "pred.txt")
    np.savetxt(src, prefix, delimiter=",", fmt="%.9g")
    subprocess.run([erd, "-q", "--threads", "1", "predict", "--model", model, "--input", src,
                    "--input-fps", "25", "--frames", "1", "--out", dst], check=True)
    return np.loadtxt(dst, delimiter=",").reshape(-1, 99)[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("models", nargs="+")
    ap.add_argument("--action", default="walking")
    ap.add_argument("--data", default=os.environ.get("ERD_DATA", "../shared/data/h3.6m/dataset"))
    ap.add_argument("--erd", default="build/erd")
    args = ap.parse_args()
    files = {s: [load(f"{args.data}/S{s}/{args.action}_{k}.txt.zst") for k in (1, 2)
                 if os.path.exists(f"{args.data}/S{s}/{args.action}_{k}.txt.zst")]
             for s in TRAIN + (5,)}
    train = np.concatenate([x for s in TRAIN for pair in files[s] for x in pair])
    mean, std = train.mean(0), train.std(0)
    windows = {"subject 5": [], "training tails": []}
    for even, _ in files[5]:
        windows["subject 5"] += [even[s:s + 50] for s in range(100, len(even) - 51, 60)]
    for s in TRAIN:
        for even, _ in files[s]:
            windows["training tails"].append(even[len(even) - 150:len(even) - 100])
    print(f"{args.action}: the pull of the first predicted frame towards the training mean pose")
    print("(median lambda over windows; |obs - mean| / std in brackets)\n")
    print("| model | windows | n | " + " | ".join(JOINTS) + " |")
    print("|---|---|---:|" + "---:|" * len(JOINTS))
    with tempfile.TemporaryDirectory() as tmp:
        for model in args.models:
            for name, prefixes in windows.items():
                pulls = {j: [] for j in JOINTS}
                dist = {j: [] for j in JOINTS}
                for prefix in prefixes:
                    q = first_prediction(args.erd, model, prefix, tmp)
                    for joint, j in JOINTS.items():
                        d = slice(3 * j + 3, 3 * j + 6)
                        a, m = prefix[-1][d], mean[d]
                        v = m - a
                        pulls[joint].append(np.dot(q[d] - a, v) / np.dot(v, v))
                        keep = std[d] > 1e-4
                        dist[joint].append(np.linalg.norm((a - m)[keep] / std[d][keep]))
                cells = [f"{np.median(pulls[j]):+.2f} ({np.mean(dist[j]):.1f})" for j in JOINTS]
                print(f"| {model} | {name} | {len(prefixes)} | " + " | ".join(cells) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
