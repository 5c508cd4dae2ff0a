#!/usr/bin/env python3
"""Writes the numpy files of tests/fixtures/npy/ that tests/io/npy_test.cpp reads: numpy's own
np.save, np.savez and np.savez_compressed output (so the reader is checked against the format
as numpy writes it, not as we think it does), and files numpy writes that io/npy.h refuses on
purpose (Fortran order, big-endian, integers). The values follow formulas the test recomputes:
  f32_2x3.npy      float32 [2, 3], v[i] = 0.5 * i - 1           (version 1.0, as np.save)
  f64_2x3x4.npy    float64 [2, 3, 4], v[i] = i / 7              (not representable in float32)
  f32_scalar.npy   float32 [], 2.5
  f32_0x3.npy      float32 [0, 3]
  f64_v2.npy       float64 [5], v[i] = i / 7, header version 2.0
  f32_v3.npy       float32 [4], v[i] = 0.5 * i - 1, header version 3.0
  fortran.npy      float32 [2, 3] in Fortran order          (refused)
  big_endian.npy   >f4 [3]                                  (refused)
  int32.npy        <i4 [3]                                  (refused)
  pair.npz         np.savez(a=f32 [2, 3] as above, b=f64 [5] as above)
  pair_deflate.npz the same with np.savez_compressed
The test never runs Python.

Usage: /usr/bin/python3 tools/reference/npy_fixtures.py tests/fixtures/npy
"""
import os
import sys

import numpy as np


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    f32 = (0.5 * np.arange(6) - 1).astype("<f4").reshape(2, 3)
    f64 = (np.arange(24) / 7.0).astype("<f8").reshape(2, 3, 4)
    f64_5 = (np.arange(5) / 7.0).astype("<f8")
    np.save(os.path.join(out, "f32_2x3.npy"), f32)
    np.save(os.path.join(out, "f64_2x3x4.npy"), f64)
    np.save(os.path.join(out, "f32_scalar.npy"), np.float32(2.5))
    np.save(os.path.join(out, "f32_0x3.npy"), np.zeros((0, 3), "<f4"))
    with open(os.path.join(out, "f64_v2.npy"), "wb") as f:
        np.lib.format.write_array(f, f64_5, version=(2, 0))
    with open(os.path.join(out, "f32_v3.npy"), "wb") as f:
        np.lib.format.write_array(f, (0.5 * np.arange(4) - 1).astype("<f4"), version=(3, 0))
    np.save(os.path.join(out, "fortran.npy"), np.asfortranarray(f32))
    np.save(os.path.join(out, "big_endian.npy"), np.arange(3).astype(">f4"))
    np.save(os.path.join(out, "int32.npy"), np.arange(3).astype("<i4"))
    np.savez(os.path.join(out, "pair.npz"), a=f32, b=f64_5)
    np.savez_compressed(os.path.join(out, "pair_deflate.npz"), a=f32, b=f64_5)


if __name__ == "__main__":
    main()
