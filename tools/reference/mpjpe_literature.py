#!/usr/bin/env python3
"""Writes tests/fixtures/mpjpe_literature.txt: the literature's 3-D MPJPE of seeded random
exp-map frames, for tests/eval/mpjpe_test.cpp to compare src/erd/eval/mpjpe.cpp against to
1e-4 mm (so the tests never need Python).

The form is the one the motion-prediction papers since 2019 print (HisRepItself
main_h36m_3d_eval.py with utils/h36motion3d.py, siMLPe test.py, LTD main_3d.py; restated in
docs/spec/mpjpe.md), written out here from that statement in numpy, float64:
  1. dims 0-5 (the global translation and rotation) set to zero;
  2. forward kinematics in the data's row-vector convention with the H3.6M bone offsets in
     mm: R_j = Rodrigues(r_j), G_0 = R_0, p_0 = o_0, and for a joint with parent q,
     p_j = o_j G_q + p_q and G_j = R_j G_q;
  3. of the prediction, joints 0, 1, 6 and 11 replaced by the ground truth's, then joints
     16, 20, 23, 24, 28, 31 by the prediction's own 13, 19, 22, 13, 27, 30;
  4. the Euclidean distance of each of the 32 joints, averaged over the 32.
The papers' Rodrigues adds float32 epsilon to the angle's norm; that moves a position by less
than 1e-4 mm at these angles, and is left out here as in our FK.

Run: python3 tools/reference/mpjpe_literature.py tests/fixtures/mpjpe_literature.txt"""
import sys

import numpy as np

# The H3.6M skeleton (the release's bone offsets, mm, and parents), as in
# src/erd/kinematics/skeleton.cpp; kept here so that the check does not read our code.
PARENTS = [-1, 0, 1, 2, 3, 4, 0, 6, 7, 8, 9, 0, 11, 12, 13, 14, 12, 16, 17, 18, 19, 20, 19, 22,
           12, 24, 25, 26, 27, 28, 27, 30]
OFFSETS = np.array([
    [0, 0, 0], [-132.948591, 0, 0], [0, -442.894612, 0], [0, -454.206447, 0],
    [0, 0, 162.767078], [0, 0, 74.999437], [132.948826, 0, 0], [0, -442.894413, 0],
    [0, -454.206590, 0], [0, 0, 162.767426], [0, 0, 74.999948], [0, 0.1, 0],
    [0, 233.383263, 0], [0, 257.077681, 0], [0, 121.134938, 0], [0, 115.002227, 0],
    [0, 257.077681, 0], [0, 151.034226, 0], [0, 278.882773, 0], [0, 251.733451, 0],
    [0, 0, 0], [0, 0, 99.999627], [0, 100.000188, 0], [0, 0, 0], [0, 257.077681, 0],
    [0, 151.031437, 0], [0, 278.892924, 0], [0, 251.728680, 0], [0, 0, 0], [0, 0, 99.999888],
    [0, 137.499922, 0], [0, 0, 0]], dtype=np.float64)
FIXED = [0, 1, 6, 11]
DUPLICATES = [16, 20, 23, 24, 28, 31]
TWINS = [13, 19, 22, 13, 27, 30]


def rodrigues(r):
    theta = np.linalg.norm(r)
    if theta == 0.0:
        return np.eye(3)
    k = r / theta
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    # The usual matrix; the data apply it to row vectors (p R), which is the convention.
    return np.eye(3) + np.sin(theta) * kx + (1.0 - np.cos(theta)) * kx @ kx


def positions(frame):
    f = np.array(frame, dtype=np.float64)
    f[0:6] = 0.0
    g = [None] * 32
    p = np.zeros((32, 3))
    for j in range(32):
        rot = rodrigues(f[3 * j + 3:3 * j + 6])
        q = PARENTS[j]
        if q < 0:
            g[j] = rot
            p[j] = OFFSETS[j]
        else:
            p[j] = OFFSETS[j] @ g[q] + p[q]
            g[j] = rot @ g[q]
    return p


def mpjpe(gt_frame, pred_frame):
    gt, pred = positions(gt_frame), positions(pred_frame)
    for j in FIXED:
        pred[j] = gt[j]
    for d, t in zip(DUPLICATES, TWINS):
        pred[d] = pred[t]
    return float(np.mean(np.linalg.norm(gt - pred, axis=1)))


def main(path):
    rng = np.random.RandomState(41)
    lines = ["# tools/reference/mpjpe_literature.py: pairs of 99-dim exp-map frames (float32",
             "# values) and the literature's MPJPE in mm; per pair: gt, pred, error"]
    for scale in (0.05, 0.3, 1.0, 2.5):
        for _ in range(3):
            gt = rng.uniform(-scale, scale, 99).astype(np.float32)
            pred = (gt + rng.normal(0.0, scale / 2, 99)).astype(np.float32)
            lines.append(" ".join(f"{v:.9g}" for v in gt))
            lines.append(" ".join(f"{v:.9g}" for v in pred))
            lines.append(f"{mpjpe(gt, pred):.12g}")
    with open(path, "w") as out:
        out.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main(sys.argv[1])
