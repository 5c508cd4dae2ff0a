#!/usr/bin/env python3
"""Writes tests/fixtures/erd_torch_reference.safetensors: tiny ERD, ERD-GMM and LSTM-3LR
networks built from PyTorch ops with autograd, with their parameters, an input batch,
targets, the network outputs, the loss and the gradient of every parameter. The C++
models (src/erd/models/erd.h) must reproduce them (tests/models/erd_torch_test.cpp); the
test never runs Python.

The LSTM cell is written out (PyTorch's nn.LSTM has no peepholes), in the layout erd uses:
gate blocks i, f, g, o; weight_ih [4H, in], weight_hh [4H, H], one bias [4H], peepholes
[3H] = (v_i, v_f, v_o), the output peephole seeing the new cell (docs/spec/protocol.md 7.3).
Computed in float64 from float32-representable parameters.

Usage: /usr/bin/python3 tools/reference/erd_torch.py tests/fixtures/erd_torch_reference.safetensors
"""
import json
import math
import struct
import sys

import torch

torch.manual_seed(1234)
DT = torch.float64


def param(shape, scale=0.5):
    # float32-representable values, so C++ float parameters are exactly these numbers
    return ((torch.rand(shape, dtype=torch.float32) * 2 - 1) * scale).to(DT).requires_grad_()


class Net:
    def __init__(self, D, encoder, lstm, decoder, skip_in, skip_out, peep, gmm_k=0, gmm_pad=0.0):
        self.D, self.gmm_k, self.gmm_pad = D, gmm_k, gmm_pad
        self.skip_in, self.skip_out, self.peep = skip_in, skip_out, peep
        self.params = {}
        self.encoder, self.lstm, self.decoder = [], [], []
        d_in = D
        for k, (size, relu) in enumerate(encoder):
            self.encoder.append((self.add(f"encoder.{k}.weight", (size, d_in)), self.add(f"encoder.{k}.bias", (size,)), relu))
            d_in = size
        self.stack_in = d_in
        prev = 0
        for k, H in enumerate(lstm):
            layer_in = self.stack_in if k == 0 else prev + (self.stack_in if skip_in else 0)
            self.lstm.append(dict(
                H=H,
                w_ih=self.add(f"lstm.weight_ih_l{k}", (4 * H, layer_in)),
                w_hh=self.add(f"lstm.weight_hh_l{k}", (4 * H, H)),
                b=self.add(f"lstm.bias_ih_l{k}", (4 * H,)),
                peep=self.add(f"lstm.peephole_l{k}", (3 * H,)) if peep else None))
            prev = H
        d_in = sum(lstm) if skip_out else lstm[-1]
        for k, (size, relu) in enumerate(decoder):
            self.decoder.append((self.add(f"decoder.{k}.weight", (size, d_in)), self.add(f"decoder.{k}.bias", (size,)), relu))
            d_in = size
        out = gmm_k * (1 + 2 * D) if gmm_k else D
        self.out = (self.add("output.weight", (out, d_in)), self.add("output.bias", (out,)))

    def add(self, name, shape):
        self.params[name] = param(shape)
        return self.params[name]

    def lstm_layer(self, x, layer):  # x [T, B, in]
        H = layer["H"]
        T, B, _ = x.shape
        h = torch.zeros(B, H, dtype=DT)
        c = torch.zeros(B, H, dtype=DT)
        outs = []
        p = layer["peep"]
        for t in range(T):
            g = x[t] @ layer["w_ih"].T + h @ layer["w_hh"].T + layer["b"]
            gi, gf, gg, go = g[:, :H], g[:, H:2 * H], g[:, 2 * H:3 * H], g[:, 3 * H:]
            if p is not None:
                gi = gi + p[:H] * c
                gf = gf + p[H:2 * H] * c
            i, f, gc = torch.sigmoid(gi), torch.sigmoid(gf), torch.tanh(gg)
            c = f * c + i * gc
            if p is not None:
                go = go + p[2 * H:] * c
            h = torch.sigmoid(go) * torch.tanh(c)
            outs.append(h)
        return torch.stack(outs)

    def forward(self, x):
        for w, b, relu in self.encoder:
            x = x @ w.T + b
            x = torch.relu(x) if relu else x
        stack_in, hs, inp = x, [], x
        for k, layer in enumerate(self.lstm):
            if k > 0:
                inp = torch.cat([hs[-1], stack_in], dim=2) if self.skip_in else hs[-1]
            hs.append(self.lstm_layer(inp, layer))
        y = torch.cat(hs, dim=2) if self.skip_out else hs[-1]
        for w, b, relu in self.decoder:
            y = y @ w.T + b
            y = torch.relu(y) if relu else y
        return y @ self.out[0].T + self.out[1]

    def loss(self, y, target):
        B = y.shape[1]
        if not self.gmm_k:
            return ((y - target) ** 2).sum() / B
        K, D = self.gmm_k, self.D
        logits, mu, s = y[..., :K], y[..., K:K + K * D], y[..., K + K * D:]
        mu = mu.reshape(*mu.shape[:-1], K, D)
        var = torch.exp(s.reshape(*s.shape[:-1], K, D)) + self.gmm_pad
        e = target.unsqueeze(-2) - mu
        log_n = -0.5 * (torch.log(var) + e * e / var).sum(-1) - 0.5 * D * math.log(2 * math.pi)
        log_lik = torch.logsumexp(torch.log_softmax(logits, -1) + log_n, -1)
        return -log_lik.sum() / B


def write_safetensors(path, tensors, metadata):
    # erd's writer rules (docs/spec/formats.md 1.3): F32 only here, sorted by name, 8-byte padding.
    header, blobs, offset = {"__metadata__": metadata}, [], 0
    for name in sorted(tensors):
        t = tensors[name].detach().to(torch.float32).contiguous()
        data = struct.pack("<%df" % t.numel(), *t.flatten().tolist())
        header[name] = {"dtype": "F32", "shape": list(t.shape), "data_offsets": [offset, offset + len(data)]}
        blobs.append(data)
        offset += len(data)
    text = json.dumps(header, separators=(",", ":")).encode()
    text += b" " * ((8 - len(text) % 8) % 8)
    with open(path, "wb") as f:
        f.write(struct.pack("<Q", len(text)))
        f.write(text)
        for b in blobs:
            f.write(b)


def main():
    D, T, B = 4, 3, 2
    nets = {
        "erd": Net(D, [(6, True), (5, False)], [4, 3], [(5, True), (4, True)], True, True, True),
        "erd_gmm": Net(D, [(6, True), (5, False)], [4, 3], [(5, True), (4, True)], True, True, True, gmm_k=2, gmm_pad=1e-2),
        "lstm3lr": Net(D, [], [4, 3, 5], [], True, True, True),
    }
    out = {}
    for name, net in nets.items():
        x = (torch.rand(T, B, D, dtype=torch.float32) * 2 - 1).to(DT)
        target = (torch.rand(T, B, D, dtype=torch.float32) * 2 - 1).to(DT)
        y = net.forward(x)
        loss = net.loss(y, target)
        loss.backward()
        out[f"{name}/x"] = x
        out[f"{name}/target"] = target
        out[f"{name}/output"] = y
        out[f"{name}/loss"] = loss.reshape(1)
        for pname, p in net.params.items():
            out[f"{name}/param/{pname}"] = p
            out[f"{name}/grad/{pname}"] = p.grad
    write_safetensors(sys.argv[1], out, {
        "format": "pt", "erd.fixture": "erd_torch_reference", "erd.fixture_version": "1",
        "generator": "tools/reference/erd_torch.py, torch " + torch.__version__,
        "shapes": json.dumps({"T": T, "B": B, "D": D})})


if __name__ == "__main__":
    main()
