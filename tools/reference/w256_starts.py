#!/usr/bin/env python3
"""Writes tests/fixtures/w256_starts.txt: the 256 test-window starts of the HisRepItself
protocol (wei-mao-2019/HisRepItself, utils/data_utils.py, find_indices_256) for the 25 fps
lengths of subject 5's two sub-actions of the 11 actions our data can test
(docs/spec/protocol.md 3).
The procedure: one numpy RandomState(1234567890) per action, 128 rounds of
randint(16, T1 - 150) then randint(16, T2 - 150); a start s observes s .. s+49.
data/test_windows.h must reproduce every line.  Run: /usr/bin/python3 this_file OUT."""
import sys

import numpy as np

LENGTHS = [("walking", 1500, 1261), ("eating", 1638, 1166), ("smoking", 1601, 1711),
           ("greeting", 737, 1600), ("phoning", 1639, 1043), ("posing", 1123, 943),
           ("purchases", 1240, 1562), ("sitting", 1969, 1939), ("takingphoto", 1663, 1391),
           ("walkingdog", 969, 1068), ("walkingtogether", 1508, 1492)]

with open(sys.argv[1], "w") as out:
    out.write("# action t1 t2 then 256 starts (sub-action 1, 2, 1, 2, ...): numpy %s\n"
              % np.__version__)
    for action, t1, t2 in LENGTHS:
        rng = np.random.RandomState(1234567890)
        starts = []
        for _ in range(128):
            starts.append(int(rng.randint(16, t1 - 150)))
            starts.append(int(rng.randint(16, t2 - 150)))
        out.write("%s %d %d %s\n" % (action, t1, t2, " ".join(str(s) for s in starts)))
