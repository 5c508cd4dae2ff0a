#!/usr/bin/env python3
"""Writes tests/fixtures/long_term_reference.txt: NPSS and PSKL of seeded random feature
sets, computed by numpy transcriptions of the two published evaluation scripts, for
tests/eval/long_term_test.cpp to compare src/erd/eval/long_term.cpp against.

NPSS: cr7anand/neural_temporal_models, metrics.py, compute_metrics (Gopalakrishnan et al.,
CVPR 2019). That script stores np.fft.fft into a float array (np.zeros), which keeps only
the real part, so its "power" is Re(X_k)^2; the LaFAN1 benchmark (ubisoft-laforge-
animation-dataset, lafan1/benchmarks.py, fast_npss) writes the same np.real explicitly.

PSKL: magnux/MotionGAN, test.py, compute_ent_metrics (Hernandez et al., ICCV 2019): |X_k|^2
summed over the set, + 1e-8, normalised over frequency per feature; entropy and the KL in
both directions per feature, averaged over the features.

Both are written out here as loops over features, the way the scripts read, rather than
copied. Run: python3 tools/long_term_reference.py tests/fixtures/long_term_reference.txt"""
import sys

import numpy as np


def npss(gt, pred):
    """gt, pred: [N, T, D]. Power-weighted mean over (sequence, feature) of the L1 distance
    between the cumulative normalised power spectra (the EMD of two 1-D histograms)."""
    n, _, d = gt.shape
    emd = np.zeros((n, d))
    weight = np.zeros((n, d))
    for s in range(n):
        for k in range(d):
            gt_power = np.real(np.fft.fft(gt[s, :, k])) ** 2
            pred_power = np.real(np.fft.fft(pred[s, :, k])) ** 2
            gt_total, pred_total = gt_power.sum(), pred_power.sum()
            weight[s, k] = gt_total
            # A feature without power keeps an all-zero spectrum, as in the script.
            gt_norm = gt_power / gt_total if gt_total != 0 else np.zeros_like(gt_power)
            pred_norm = pred_power / pred_total if pred_total != 0 else np.zeros_like(pred_power)
            emd[s, k] = np.abs(np.cumsum(pred_norm) - np.cumsum(gt_norm)).sum()
    return np.average(emd, weights=weight)


def set_spectrum(seqs):
    """seqs: [N, T, D] -> [T, D]: power summed over the set, + 1e-8, normalised over T."""
    power = (np.abs(np.fft.fft(seqs, axis=1)) ** 2).sum(axis=0) + 1e-8
    return power / power.sum(axis=0, keepdims=True)


def pskl(gt, pred):
    p, q = set_spectrum(gt), set_spectrum(pred)
    entropy_gt = -(p * np.log(p)).sum(axis=0).mean()
    entropy_pred = -(q * np.log(q)).sum(axis=0).mean()
    kl_pred_gt = (q * np.log(q / p)).sum(axis=0).mean()
    kl_gt_pred = (p * np.log(p / q)).sum(axis=0).mean()
    return entropy_gt, entropy_pred, kl_pred_gt, kl_gt_pred


def make_case(rng, n, t, d):
    """Smooth random motion (a few sinusoids with random frequency, phase and amplitude
    plus noise), so the spectra are not flat; the prediction is a perturbed copy. The
    last feature of the ground truth is 0 (no power: weight 0 in NPSS) and the one before
    it is 0 in the prediction (all-zero spectrum), which exercises both branches."""
    time = np.arange(t)[None, :, None]
    def motion():
        x = np.zeros((n, t, d))
        for _ in range(3):
            f = rng.uniform(0.2, 4.0, size=(n, 1, d))
            phase = rng.uniform(0, 2 * np.pi, size=(n, 1, d))
            x += rng.uniform(0.1, 1.0, size=(n, 1, d)) * np.cos(2 * np.pi * f * time / 25 + phase)
        return x + rng.uniform(-1, 1, size=(n, 1, d)) + 0.05 * rng.standard_normal((n, t, d))
    gt, pred = motion(), motion()
    gt[:, :, -1] = 0.0
    pred[:, :, -2] = 0.0
    return gt, pred


def write_array(out, name, a):
    out.write(name + " " + " ".join(repr(float(v)) for v in a.ravel()) + "\n")


def main():
    rng = np.random.RandomState(43)
    with open(sys.argv[1], "w") as out:
        out.write("# erd long-term reference v1: tools/long_term_reference.py, numpy %s\n"
                  % np.__version__)
        out.write("# case N T D, then gt and pred [N,T,D] row-major, npss, and pskl as\n"
                  "# entropy_gt entropy_pred kl_pred_gt kl_gt_pred\n")
        for n, t, d in [(3, 16, 4), (2, 25, 3), (4, 50, 5)]:
            gt, pred = make_case(rng, n, t, d)
            out.write("case %d %d %d\n" % (n, t, d))
            write_array(out, "gt", gt)
            write_array(out, "pred", pred)
            out.write("npss %r\n" % float(npss(gt, pred)))
            out.write("pskl " + " ".join(repr(float(v)) for v in pskl(gt, pred)) + "\n")


if __name__ == "__main__":
    main()
