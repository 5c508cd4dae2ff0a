"""erd.safetensors (python/erd/safetensors.py): the shipped model files read with numpy alone,
every tensor found by name with the shape its erd.config implies, and, where PyTorch is
installed, the MLP's weights loaded into the PyTorch form of the model
(tools/reference/mlp_torch.py) predicting what erd predicts."""
import json
import pathlib
import sys
import unittest

import numpy as np

import erd
from test_util import REPO, TempDirTest, synthetic_motion

try:
    import torch
except ImportError:
    torch = None
NO_TORCH = "python3-torch is not installed: the PyTorch part is skipped"


def network_shapes(config):
    """name -> shape of an ERD / LSTM-3LR file's parameters (models/erd.h, train/checkpoint.h):
    the PyTorch state_dict names, one LSTM bias pair and a peephole vector per layer."""
    shapes = {}
    width = config["input_dims"]
    for k, layer in enumerate(config["encoder"]):
        shapes[f"encoder.{k}.weight"], shapes[f"encoder.{k}.bias"] = (layer["size"], width), (
            layer["size"],)
        width = layer["size"]
    stack_in, below = width, 0
    for k, h in enumerate(config["lstm"]):
        inputs = stack_in if k == 0 else below + (stack_in if config["skip_input"] else 0)
        shapes[f"lstm.weight_ih_l{k}"], shapes[f"lstm.weight_hh_l{k}"] = (4 * h, inputs), (4 * h, h)
        shapes[f"lstm.bias_ih_l{k}"] = shapes[f"lstm.bias_hh_l{k}"] = (4 * h,)
        if config["peepholes"]:
            shapes[f"lstm.peephole_l{k}"] = (3 * h,)
        below = h
    width = sum(config["lstm"]) if config["skip_output"] else config["lstm"][-1]
    for k, layer in enumerate(config["decoder"]):
        shapes[f"decoder.{k}.weight"], shapes[f"decoder.{k}.bias"] = (layer["size"], width), (
            layer["size"],)
        width = layer["size"]
    outputs = config["input_dims"]
    if config["output"] == "gmm":
        outputs = config["gmm_components"] * (1 + 2 * config["input_dims"])
    shapes["output.weight"], shapes["output.bias"] = (outputs, width), (outputs,)
    return shapes


def mlp_shapes(config):
    """name -> shape of an MLP file's parameters (models/motion_mlp.h; siMLPe's names)."""
    d, t = config["dims"], config["observed"]
    shapes = {"motion_fc_in.weight": (d, d), "motion_fc_in.bias": (d,),
              "motion_fc_out.weight": (d, d), "motion_fc_out.bias": (d,)}
    for k in range(config["blocks"]):
        p = f"motion_mlp.mlps.{k}."
        shapes[p + "fc0.fc.weight"], shapes[p + "fc0.fc.bias"] = (t, t), (t,)
        shapes[p + "norm0.alpha"] = shapes[p + "norm0.beta"] = (d,)
    return shapes


class ShippedModels(TempDirTest):
    def check(self, path, expected_model, shapes_of):
        tensors, meta = erd.safetensors.load(REPO / path)
        self.assertEqual(meta["erd.model"], expected_model)
        config = json.loads(meta["erd.config"])
        want = shapes_of(config)
        params = {k: v for k, v in tensors.items() if not k.startswith("norm.")}
        self.assertEqual({k: v.shape for k, v in params.items()}, want)
        self.assertTrue(all(v.dtype == np.float16 for v in params.values()))  # shipped as F16
        self.assertEqual(tensors["norm.mean"].shape, (99,))
        self.assertEqual(tensors["norm.std"].dtype, np.float64)
        used = tensors["norm.dims_to_use"]
        self.assertEqual(used.dtype, np.int64)
        return tensors, config, used

    def test_networks_hold_their_configurations_tensors(self):
        for path, model in (("models/erd.safetensors", "erd"),
                            ("models/lstm3lr.safetensors", "lstm3lr"),
                            ("models/erd-gmm.safetensors", "erd-gmm")):
            with self.subTest(path):
                _, config, used = self.check(path, model, network_shapes)
                self.assertEqual(used.shape, (config["input_dims"],))

    def test_the_mlp_holds_its_configurations_tensors(self):
        _, config, used = self.check("models/mlp.safetensors", "mlp", mlp_shapes)
        self.assertEqual(used.shape, (config["dims"],))

    def test_reads_what_pytorch_wrote(self):
        tensors, meta = erd.safetensors.load(REPO / "tests/fixtures/mlp_torch_reference.safetensors")
        self.assertEqual(meta["erd.fixture"], "mlp_torch_reference")
        self.assertEqual(tensors["full/x"].shape, (6, 2, 3))

    def test_refuses_a_cut_file(self):
        cut = self.tmp / "cut.safetensors"
        cut.write_bytes((REPO / "models/mlp.safetensors").read_bytes()[:1000])
        with self.assertRaisesRegex(ValueError, "cut.safetensors: "):
            erd.safetensors.load(cut)

    @unittest.skipIf(torch is None, NO_TORCH)
    def test_the_mlp_in_pytorch_predicts_what_erd_predicts(self):
        sys.path.insert(0, str(REPO / "tools" / "reference"))
        from mlp_torch import Mlp  # the PyTorch form the C++ model is tested against
        tensors, meta = erd.safetensors.load(REPO / "models/mlp.safetensors")
        c = json.loads(meta["erd.config"])
        net = Mlp(c["dims"], c["observed"], c["predicted"], c["blocks"], c["dct"], c["layer_norm"],
                  c["residual_output"], c["velocity_weight"])
        with torch.no_grad():
            for name, p in net.params.items():
                self.assertEqual(tuple(p.shape), tensors[name].shape, name)
                p.copy_(torch.from_numpy(tensors[name].astype(np.float64)))
        dims = tensors["norm.dims_to_use"]
        observed = synthetic_motion(c["observed"])
        x = torch.from_numpy(observed[:, dims].astype(np.float64))[:, None]  # [T, B=1, D]
        with torch.no_grad():
            want = net.forward(x)[:, 0].numpy()
        got = erd.load_model("models/mlp.safetensors").predict(observed, c["predicted"])[:, dims]
        # erd computes in float32, PyTorch here in float64 (a numpy port of the same forward pass
        # lies 2.3e-7 from erd on this window).
        np.testing.assert_allclose(got, want, atol=1e-5)


if __name__ == "__main__":
    unittest.main(verbosity=2)
