#!/usr/bin/env python3
"""The numpy side of bench_expmap_reader: reads every file named in LIST (one path a line)
with numpy.loadtxt(delimiter=',', dtype=float32), RUNS times, and prints per file
"path rows cols sum" (sum in float64 of the float32 values, for the correctness check) and
one line "seconds S1 S2 ..." with the total loadtxt time of each run."""
import sys
import time

import numpy as np

paths = [p.strip() for p in open(sys.argv[1]) if p.strip()]
runs = int(sys.argv[2])
times = []
for r in range(runs):
    t = 0.0
    for p in paths:
        t0 = time.perf_counter()
        a = np.loadtxt(p, delimiter=",", dtype=np.float32)
        t += time.perf_counter() - t0
        if r == 0:
            print("%s %d %d %.17g" % (p, a.shape[0], a.shape[1], a.sum(dtype=np.float64)))
    times.append(t)
print("seconds " + " ".join("%.6f" % t for t in times))
print("numpy " + np.__version__)
