#!/usr/bin/env python3
"""Writes tests/fixtures/conv_torch_reference.safetensors: a tiny two-scale trunk of the video
networks (src/erd/nn/conv.h, docs/spec/video.md 4.6) built from PyTorch ops with autograd: conv 5x5
stride 2 pad 2 -> ReLU -> 2x2 max pool -> conv 3x3 pad 1 -> nearest 2x upsampling, and a
loss sum(y * R). It stores the input, the weights and biases, R, the output and the gradients
of the input and of every weight; tests/nn/conv_torch_test.cpp must reproduce them with erd's
ops. Computed in float64 from float32-representable values; the test never runs Python.

Usage: /usr/bin/python3 tools/reference/conv_torch.py tests/fixtures/conv_torch_reference.safetensors
"""
import json
import os
import sys

import torch
import torch.nn.functional as F

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from erd_torch import param, write_safetensors  # noqa: E402

torch.manual_seed(2468)
DT = torch.float64


def main():
    N, C, H, W, O1, O2 = 2, 3, 12, 16, 4, 5
    x = param((N, C, H, W), 1.0)
    w1, b1 = param((O1, C, 5, 5)), param((O1,))
    w2, b2 = param((O2, O1, 3, 3)), param((O2,))
    h = F.max_pool2d(torch.relu(F.conv2d(x, w1, b1, stride=2, padding=2)), 2)
    y = F.interpolate(F.conv2d(h, w2, b2, padding=1), scale_factor=2, mode="nearest")
    R = (torch.rand(y.shape, dtype=torch.float32) * 2 - 1).to(DT)
    (y * R).sum().backward()
    out = {"x": x, "w1": w1, "b1": b1, "w2": w2, "b2": b2, "R": R, "y": y,
           "grad/x": x.grad, "grad/w1": w1.grad, "grad/b1": b1.grad, "grad/w2": w2.grad,
           "grad/b2": b2.grad}
    write_safetensors(sys.argv[1], out, {
        "format": "pt", "erd.fixture": "conv_torch_reference", "erd.fixture_version": "1",
        "generator": "tools/reference/conv_torch.py, torch " + torch.__version__,
        "shapes": json.dumps({"N": N, "C": C, "H": H, "W": W, "O1": O1, "O2": O2})})


if __name__ == "__main__":
    main()
