#!/usr/bin/env python3
"""The PyTorch side of bench_pose_cnn: erd's two-scale per-frame detector (models/pose_cnn.h)
as nn.Conv2d layers, float32: conv1 5x5/2 -> ReLU -> max pool -> conv2 5x5 -> ReLU -> max pool ->
conv3-5 3x3 -> ReLU -> conv6 'valid' (5x5 on the 128 crop, 3x3 on the 64 crop), the coarse maps
upsampled (nearest) and added; a training step (forward, summed squared error / B, backward,
Adam) and an inference pass at batch B. Prints "train_step_s=<median>" and "infer_s=<median>".
PRECISION bf16 runs both under torch.autocast("cpu", dtype=torch.bfloat16): BF16 convolutions,
F32 weights.

Usage: torch_pose_cnn.py BATCH STEPS THREADS [f32|bf16]
"""
import statistics
import sys
import time

import torch
from torch import nn
import torch.nn.functional as F

B, steps, threads = (int(a) for a in sys.argv[1:4])
precision = sys.argv[4] if len(sys.argv) > 4 else "f32"
assert precision in ("f32", "bf16"), precision


def autocast():
    return torch.autocast("cpu", dtype=torch.bfloat16, enabled=precision == "bf16")
torch.set_num_threads(threads)
torch.manual_seed(1)


class Scale(nn.Module):
    def __init__(self, head):
        super().__init__()
        c = [32, 64, 96, 96, 64]
        self.c1 = nn.Conv2d(3, c[0], 5, 2, 2)
        self.c2 = nn.Conv2d(c[0], c[1], 5, 1, 2)
        self.c3 = nn.Conv2d(c[1], c[2], 3, 1, 1)
        self.c4 = nn.Conv2d(c[2], c[3], 3, 1, 1)
        self.c5 = nn.Conv2d(c[3], c[4], 3, 1, 1)
        self.c6 = nn.Conv2d(c[4], 14, head)

    def forward(self, x):
        x = F.max_pool2d(torch.relu(self.c1(x)), 2)
        x = F.max_pool2d(torch.relu(self.c2(x)), 2)
        x = torch.relu(self.c5(torch.relu(self.c4(torch.relu(self.c3(x))))))
        return self.c6(x)


class TwoScale(nn.Module):
    def __init__(self):
        super().__init__()
        self.fine, self.coarse = Scale(5), Scale(3)

    def forward(self, f, c):
        return self.fine(f) + F.interpolate(self.coarse(c), scale_factor=2, mode="nearest")


net = TwoScale()
opt = torch.optim.Adam(net.parameters(), lr=1e-3)
fine = torch.rand(B, 3, 128, 128) - 0.5
coarse = torch.rand(B, 3, 64, 64) - 0.5
target = torch.rand(B, 14, 12, 12)


def step():
    opt.zero_grad()
    with autocast():
        maps = net(fine, coarse)
    loss = ((maps.float() - target) ** 2).sum() / B
    loss.backward()
    opt.step()


for _ in range(2):
    step()
train, infer = [], []
for _ in range(steps):
    t0 = time.perf_counter()
    step()
    train.append(time.perf_counter() - t0)
    with torch.no_grad(), autocast():
        t0 = time.perf_counter()
        net(fine, coarse)
        infer.append(time.perf_counter() - t0)
print("torch=" + torch.__version__)
print("train_step_s=%.6f" % statistics.median(train))
print("infer_s=%.6f" % statistics.median(infer))
