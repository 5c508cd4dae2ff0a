#!/usr/bin/env python3
"""The PyTorch side of bench_erd: the same ERD / LSTM-3LR shapes (docs/spec/protocol.md 7.1-7.2,
with the skip connections), a training step (forward, summed squared error over time and dims
averaged over the batch, backward, global-norm clip at 25, SGD momentum 0.99) and a batch-1
generation step. PyTorch's fused nn.LSTM has no peepholes, so erd (with peepholes) does
slightly more work than this side. Prints "train_step_s=<median>" and "gen_step_ms=<median>".
With PRECISION bf16 the forward passes (and so their backward) run under PyTorch's own mixed
precision, torch.autocast("cpu", dtype=torch.bfloat16): BF16 matrix products, F32 weights.

Usage: torch_erd.py erd|lstm3lr BATCH SEQ STEPS THREADS [f32|bf16]
"""
import contextlib
import statistics
import sys
import time

import torch
from torch import nn

model_name, B, T, steps, threads = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4]), int(sys.argv[5])
precision = sys.argv[6] if len(sys.argv) > 6 else "f32"
assert precision in ("f32", "bf16"), precision


def autocast():
    if precision == "bf16":
        return torch.autocast("cpu", dtype=torch.bfloat16)
    return contextlib.nullcontext()

torch.set_num_threads(threads)
torch.manual_seed(1)
D = 54


class Net(nn.Module):
    def __init__(self, encoder, lstm, decoder):
        super().__init__()
        layers, d = [], D
        for size, relu in encoder:
            layers += [nn.Linear(d, size)] + ([nn.ReLU()] if relu else [])
            d = size
        self.encoder = nn.Sequential(*layers)
        self.stack_in = d
        self.lstms = nn.ModuleList()
        prev = 0
        for k, h in enumerate(lstm):
            self.lstms.append(nn.LSTM(d if k == 0 else prev + d, h))
            prev = h
        layers, d = [], sum(lstm)
        for size, relu in decoder:
            layers += [nn.Linear(d, size)] + ([nn.ReLU()] if relu else [])
            d = size
        self.decoder = nn.Sequential(*layers)
        self.out = nn.Linear(d, D)

    def forward(self, x, state=None):
        s = self.encoder(x)
        hs, new_state, inp = [], [], s
        for k, lstm in enumerate(self.lstms):
            if k > 0:
                inp = torch.cat([hs[-1], s], dim=2)
            h, st = lstm(inp, None if state is None else state[k])
            hs.append(h)
            new_state.append(st)
        return self.out(self.decoder(torch.cat(hs, dim=2))), new_state


if model_name == "erd":
    net = Net([(500, True), (500, False)], [1000, 1000], [(500, True), (100, True)])
else:
    net = Net([], [1000, 1000, 1000], [])
opt = torch.optim.SGD(net.parameters(), lr=1e-4, momentum=0.99)
x = torch.randn(T, B, D)
y = torch.randn(T, B, D)
times = []
for s in range(steps + 1):
    t0 = time.perf_counter()
    with autocast():
        out, _ = net(x)
    loss = ((out.float() - y) ** 2).sum() / B
    opt.zero_grad()
    loss.backward()
    torch.nn.utils.clip_grad_norm_(net.parameters(), 25.0)
    opt.step()
    if s > 0:
        times.append(time.perf_counter() - t0)
gen = []
with torch.no_grad(), autocast():
    frame = torch.randn(1, 1, D)
    _, state = net(frame)
    for s in range(21):
        t0 = time.perf_counter()
        frame, state = net(frame.float(), state)
        if s > 0:
            gen.append(time.perf_counter() - t0)
print("torch=%s threads=%d precision=%s" % (torch.__version__, torch.get_num_threads(), precision))
print("train_step_s=%.6f" % statistics.median(times))
print("gen_step_ms=%.6f" % (1e3 * statistics.median(gen)))
