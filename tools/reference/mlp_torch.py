#!/usr/bin/env python3
"""Writes tests/fixtures/mlp_torch_reference.safetensors: tiny all-MLP models
(src/erd/models/motion_mlp.h) built from PyTorch ops with autograd, with their parameters, an
input batch, targets, the prediction, the loss and the gradient of every parameter, for the
full model (DCT, layer norm, residual output) and for the variant without them. The C++ model
must reproduce them (tests/models/motion_mlp_torch_test.cpp); the test never runs Python.

Layout as in erd: time-major [T, B, D]; temporal FC weights [T, T] with a bias per output step;
torch.nn.functional.layer_norm over the D dims (population variance, eps 1e-5); the
orthonormal DCT-II C, its inverse C^T; the loss is the mean over (step, window) of the L2 norm
of the pose error plus velocity_weight times the mean L2 norm of the error of consecutive
differences. Computed in float64 from float32-representable parameters.

Usage: /usr/bin/python3 tools/reference/mlp_torch.py tests/fixtures/mlp_torch_reference.safetensors
"""
import json
import math
import os
import sys

import torch

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from erd_torch import param, write_safetensors  # noqa: E402

torch.manual_seed(4321)
DT = torch.float64


def dct_matrix(n):
    c = torch.zeros(n, n, dtype=DT)
    for k in range(n):
        w = math.sqrt((1.0 if k == 0 else 2.0) / n)
        for i in range(n):
            c[k, i] = w * math.cos(math.pi * (i + 0.5) * k / n)
    return c


class Mlp:
    def __init__(self, D, T, P, blocks, dct, norm, residual, velocity_weight):
        self.D, self.T, self.P = D, T, P
        self.dct, self.norm, self.residual, self.vw = dct, norm, residual, velocity_weight
        self.params = {}
        self.w_in = self.add("motion_fc_in.weight", (D, D))
        self.b_in = self.add("motion_fc_in.bias", (D,))
        self.blocks = []
        for l in range(blocks):
            p = f"motion_mlp.mlps.{l}."
            self.blocks.append((self.add(p + "fc0.fc.weight", (T, T)), self.add(p + "fc0.fc.bias", (T,)),
                                self.add(p + "norm0.alpha", (D,)), self.add(p + "norm0.beta", (D,))))
        self.w_out = self.add("motion_fc_out.weight", (D, D))
        self.b_out = self.add("motion_fc_out.bias", (D,))
        self.C = dct_matrix(T)

    def add(self, name, shape):
        self.params[name] = param(shape)
        return self.params[name]

    def forward(self, x):  # x [T, B, D]
        xc = torch.einsum("ts,sbd->tbd", self.C, x) if self.dct else x
        h0 = xc @ self.w_in.T + self.b_in
        h = h0
        for w, b, g, beta in self.blocks:
            a = torch.einsum("ts,sbd->tbd", w, h) + b[:, None, None]
            if self.norm:
                a = torch.nn.functional.layer_norm(a, (self.D,), g, beta, eps=1e-5)
            h = h + a
        y1 = (h0 + h) @ self.w_out.T + self.b_out
        pred = torch.einsum("pt,tbd->pbd", self.C.T[: self.P], y1) if self.dct else y1[: self.P]
        if self.residual:
            pred = pred + x[self.T - 1]
        return pred

    def loss(self, pred, target):
        e = pred - target
        pose = e.norm(dim=2).mean()
        if self.vw > 0 and self.P > 1:
            return pose + self.vw * (e[1:] - e[:-1]).norm(dim=2).mean()
        return pose


def main():
    D, T, P, B = 3, 6, 3, 2
    nets = {
        "full": Mlp(D, T, P, 2, True, True, True, 1.0),
        "plain": Mlp(D, T, P, 2, False, False, False, 0.5),
    }
    out = {}
    for name, net in nets.items():
        x = (torch.rand(T, B, D, dtype=torch.float32) * 2 - 1).to(DT)
        target = (torch.rand(P, B, D, dtype=torch.float32) * 2 - 1).to(DT)
        pred = net.forward(x)
        loss = net.loss(pred, target)
        loss.backward()
        out[f"{name}/x"] = x
        out[f"{name}/target"] = target
        out[f"{name}/output"] = pred
        out[f"{name}/loss"] = loss.reshape(1)
        for pname, p in net.params.items():
            out[f"{name}/param/{pname}"] = p
            # Unused parameters (the layer-norm gains without layer norm) have no gradient.
            out[f"{name}/grad/{pname}"] = p.grad if p.grad is not None else torch.zeros_like(p)
    write_safetensors(sys.argv[1], out, {
        "format": "pt", "erd.fixture": "mlp_torch_reference", "erd.fixture_version": "1",
        "generator": "tools/reference/mlp_torch.py, torch " + torch.__version__,
        "shapes": json.dumps({"T": T, "P": P, "B": B, "D": D})})


if __name__ == "__main__":
    main()
