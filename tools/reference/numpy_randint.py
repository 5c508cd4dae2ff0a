#!/usr/bin/env python3
"""Writes tests/fixtures/numpy_randint.txt: numpy's legacy RandomState(1234567890).randint
on one stream, with 32-bit and 64-bit ranges, range 0 and the edges of the masked rejection.
The C++ port (core/numpy_random.h) must reproduce every line.  Run: python3 this_file OUT."""
import sys

import numpy as np

rng = np.random.RandomState(1234567890)
gen = np.random.RandomState(7)
cases = [(16, 1350), (16, 1111), (5, 6), (0, 2**31), (0, 2**32 - 1), (0, 2**32), (0, 2**32 + 1),
         (-2**62, 2**62), (0, 2**63 - 1), (-2**63, 2**63 - 1), (-5, 3), (0, 1000000007)]
for _ in range(200):
    lo = int(gen.randint(-10**6, 10**6))
    cases.append((lo, lo + 1 + int(gen.randint(0, 10**5))))
with open(sys.argv[1], "w") as out:
    out.write("# low high value: numpy %s RandomState(1234567890).randint(low, high), one stream\n"
              % np.__version__)
    for lo, hi in cases:
        out.write("%d %d %d\n" % (lo, hi, int(rng.randint(lo, hi))))
