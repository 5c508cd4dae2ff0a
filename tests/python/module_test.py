"""The Python module's data, metric and model bindings (python/module.cpp) on synthetic frames
and the shipped model files: every call once with real shapes, and wrong shapes and values
refused with the library's messages. The bindings on the real data set are in
module_real_test.py."""
import unittest

import numpy as np

import erd
from test_util import TempDirTest, synthetic_motion


class Constants(unittest.TestCase):
    def test_name_the_protocol(self):
        self.assertEqual(len(erd.ACTIONS), 15)
        self.assertEqual(erd.ACTIONS[0], "walking")
        self.assertEqual(erd.PAPER_ACTIONS, ("walking", "eating", "smoking"))
        self.assertEqual(erd.SUBJECTS, (1, 5, 6, 7, 8, 9, 11))
        self.assertEqual((erd.RAW_FPS, erd.FPS), (50.0, 25.0))
        self.assertEqual((erd.OBSERVED_FRAMES, erd.FUTURE_FRAMES), (50, 100))
        self.assertEqual(erd.HORIZONS_MS, (80, 160, 320, 400, 560, 1000))
        self.assertRegex(erd.__version__, r"^\d+\.\d+\.\d+$")

    def test_splits_and_actions(self):
        self.assertEqual(erd.standard_split()["test"], [5])
        self.assertEqual(erd.standard_split()["train"], [1, 6, 7, 8, 9, 11])
        self.assertEqual(erd.validation_split()["validation"], [11])
        self.assertEqual(erd.parse_actions("walking,eating"), ["walking", "eating"])
        self.assertEqual(len(erd.parse_actions()), 15)
        self.assertEqual(erd.horizon_frame(80), 1)


class Errors(TempDirTest):
    def test_carry_kind_message_and_source_line(self):
        e = self.assertRaisesErd("invalid argument", 'unknown action "walk"', erd.parse_actions,
                                 "walk")
        self.assertIsInstance(e, RuntimeError)
        self.assertRegex(e.where, r"h36m\.cpp:\d+$")
        self.assertRaisesErd("invalid argument", "horizon 90 ms: expected a multiple of 40 ms",
                             erd.horizon_frame, 90)
        self.assertRaisesErd("not found", "Human3.6M data directory not found", erd.Dataset,
                             self.tmp / "nowhere")


class Metrics(TempDirTest):
    def setUp(self):
        super().setUp()
        self.gt = synthetic_motion(100)
        self.pred = self.gt.copy()
        self.pred[:, 9] += 0.1  # joint 2's first angle

    def test_are_zero_on_the_truth_and_grow_with_the_difference(self):
        e = erd.euler_error(self.gt, self.gt)
        self.assertEqual((e.dtype, e.shape), (np.float64, (100,)))
        self.assertEqual(np.abs(e).max(), 0.0)
        self.assertGreater(erd.euler_error(self.gt, self.pred).min(), 0.0)
        self.assertEqual(np.abs(erd.mpjpe(self.gt, self.gt)).max(), 0.0)
        self.assertGreater(erd.mpjpe(self.gt, self.pred).min(), 0.0)
        euler = erd.to_protocol_euler(self.gt)
        self.assertEqual(euler.shape, (100, 99))
        self.assertEqual(np.abs(euler[:, :6]).max(), 0.0)
        self.assertAlmostEqual(erd.cumulative_error([3.0, 4.0, 12.0], 2), 5.0)

    def test_refuse_bad_shapes(self):
        self.assertRaisesErd("shape error", "Euler error: frames have 98 dims, expected 3 + 3 * "
                             "joints", erd.euler_error, self.gt[:, :98], self.gt[:, :98])
        self.assertRaisesErd("shape error", "Euler error: prediction is 99x99, ground truth "
                             "100x99", erd.euler_error, self.gt, self.gt[:99])
        self.assertRaisesErd("shape error", "euler_error: gt has shape (99,), expected "
                             "[frames, dims]", erd.euler_error, self.gt[0], self.gt[0])
        self.assertRaisesErd("shape error", "MPJPE: frames have 96 dims, expected 99", erd.mpjpe,
                             self.gt[:, :96], self.pred[:, :96])
        self.assertRaisesErd("invalid argument", "cumulative_error: horizon of 4 frames, have 3",
                             erd.cumulative_error, [1.0, 2.0, 3.0], 4)

    def test_subsample_keeps_every_other_frame(self):
        frames = np.arange(7 * 99, dtype=np.float32).reshape(7, 99)
        np.testing.assert_array_equal(erd.subsample(frames), frames[0::2])
        np.testing.assert_array_equal(erd.subsample(frames, 2, 1), frames[1::2])
        self.assertRaisesErd("invalid argument", "subsample: need step >= 1 and 0 <= phase < step",
                             erd.subsample, frames, 2, 2)


class Models(TempDirTest):
    def setUp(self):
        super().setUp()
        self.observed = synthetic_motion(50)

    def test_mlp_predicts_alone_and_in_batches(self):
        m = erd.load_model("models/mlp.safetensors")
        self.assertIsInstance(m, erd.Model)
        self.assertEqual((m.name, m.label), ("models/mlp.safetensors",
                                             "mlp (models/mlp.safetensors)"))
        self.assertEqual(m.notes, [])
        self.assertFalse(m.stochastic)
        p = m.predict(self.observed, 30)
        self.assertEqual((p.dtype, p.shape), (np.float32, (30, 99)))
        self.assertTrue(np.isfinite(p).all())
        batch = m.predict_batch(np.stack([self.observed, synthetic_motion(50, 1.0)]), 30)
        self.assertEqual(batch.shape, (2, 30, 99))
        np.testing.assert_array_equal(batch[0], p)
        # A deterministic model continues alike whichever call asks.
        np.testing.assert_array_equal(m.generate(self.observed, 30), p)

    def test_an_ensemble_says_what_it_is(self):
        m = erd.load_model("models/mlp-ensemble.safetensors")
        self.assertIn("an ensemble of 7 models", m.notes[0])
        self.assertEqual(m.predict(self.observed, 10).shape, (10, 99))

    def test_a_gmm_network_samples_only_in_generate(self):
        m = erd.load_model("models/erd-gmm.safetensors")
        self.assertEqual(m.trained_on, ["walking", "eating", "smoking"])
        p = m.predict(self.observed, 10)
        np.testing.assert_array_equal(m.generate(self.observed, 10, temperature=0.0), p)
        a = m.generate(self.observed, 10, temperature=1.0, seed=7)
        np.testing.assert_array_equal(m.generate(self.observed, 10, temperature=1.0, seed=7), a)
        self.assertGreater(np.abs(a - p).max(), 0.0)
        batch = m.predict_batch(self.observed[None], 10)
        np.testing.assert_allclose(batch[0], p, atol=1e-5)  # a batched GEMM: float rounding

    def test_feedback_noise_perturbs_only_the_frames_fed_back(self):
        # docs/spec/long_synthesis.md 5: the noise goes on the inputs fed back, never on the
        # frames returned, so the first frame, made from the prefix alone, does not change.
        m = erd.load_model("models/erd.safetensors")
        prefix = self.observed.copy()
        p = m.predict(self.observed, 10)
        np.testing.assert_array_equal(m.predict(self.observed, 10, feedback_noise=0.0), p)
        g = m.generate(self.observed, 10, seed=3)
        np.testing.assert_array_equal(m.generate(self.observed, 10, seed=3, feedback_noise=0.0), g)
        a = m.generate(self.observed, 10, seed=3, feedback_noise=0.5)
        np.testing.assert_array_equal(self.observed, prefix)
        np.testing.assert_array_equal(a[0], g[0])
        self.assertGreater(np.abs(a[1:] - g[1:]).max(), 0.0)
        # Drawn from the seed: the same again for it, another for another.
        np.testing.assert_array_equal(m.generate(self.observed, 10, seed=3, feedback_noise=0.5), a)
        b = m.generate(self.observed, 10, seed=4, feedback_noise=0.5)
        self.assertGreater(np.abs(b - a).max(), 0.0)
        # predict draws from the model's seed (load_model's), one stream per window.
        q = m.predict(self.observed, 10, feedback_noise=0.5)
        np.testing.assert_array_equal(q[0], p[0])
        self.assertGreater(np.abs(q[1:] - p[1:]).max(), 0.0)
        np.testing.assert_array_equal(m.generate(self.observed, 10, seed=1, feedback_noise=0.5), q)
        batch = m.predict_batch(self.observed[None], 10, feedback_noise=0.5)
        np.testing.assert_array_equal(batch[0], q)
        np.testing.assert_array_equal(m.predict(self.observed, 10), p)  # the model's own again

    def test_feedback_noise_is_refused_as_the_cli_refuses_it(self):
        mlp = erd.load_model("models/mlp.safetensors")
        self.assertRaisesErd("invalid argument", "feedback_noise: only the ERD family feeds its "
                             "own frames back, not models/mlp.safetensors", mlp.generate,
                             self.observed, 10, feedback_noise=0.5)
        np.testing.assert_array_equal(mlp.predict(self.observed, 10, feedback_noise=0.0),
                                      mlp.predict(self.observed, 10))
        m = erd.load_model("models/erd.safetensors")
        self.assertRaisesErd("invalid argument", "feedback_noise -1: expected a std in [0, 10]",
                             m.predict, self.observed, 10, feedback_noise=-1.0)

    def test_the_crbm_draws_from_its_seed(self):
        m = erd.load_model("models/crbm.safetensors", seed=3)
        self.assertTrue(m.stochastic)
        a = m.generate(self.observed, 10, seed=1)
        np.testing.assert_array_equal(m.generate(self.observed, 10, seed=1), a)
        self.assertGreater(np.abs(m.generate(self.observed, 10, seed=2) - a).max(), 0.0)

    def test_baselines_by_name(self):
        zv = erd.load_model("zero-velocity")
        self.assertEqual(zv.published_as, "zero-velocity")
        np.testing.assert_array_equal(zv.predict(self.observed, 5),
                                      np.repeat(self.observed[-1:], 5, axis=0))
        cv = erd.load_model("constant-velocity")
        np.testing.assert_allclose(cv.predict(self.observed, 1)[0],
                                   2 * self.observed[-1] - self.observed[-2], atol=1e-6)

    def test_refuse_what_the_cli_refuses(self):
        self.assertRaisesErd("invalid argument", 'unknown model "nonexistent"', erd.load_model,
                             "nonexistent")
        self.assertRaisesErd("not found", "missing.safetensors", erd.load_model,
                             self.tmp / "missing.safetensors")
        mlp = erd.load_model("models/mlp.safetensors")
        self.assertRaisesErd("shape error", "mlp_predict: frames have 98 dims, the statistics 99",
                             mlp.predict, self.observed[:, :98], 10)
        self.assertRaisesErd("shape error", "motion MLP: observed frames are 10x48, expected at "
                             "least 50x48", mlp.predict, self.observed[:10], 10)
        self.assertRaisesErd("shape error", "predict: observed has shape (50, 99, 1), expected "
                             "[frames, dims]", mlp.predict, self.observed[:, :, None], 10)
        self.assertRaisesErd("shape error", "predict_batch: observed has shape (50, 99), expected "
                             "[windows, frames, dims]", mlp.predict_batch, self.observed, 10)
        crbm = erd.load_model("models/crbm.safetensors")
        self.assertRaisesErd("shape error", "normalize: frames have 100 dims, the statistics 99",
                             crbm.predict, np.zeros((50, 100), np.float32), 10)

    def test_threads(self):
        erd.set_threads(1)
        self.assertEqual(erd.threads(), 1)


if __name__ == "__main__":
    unittest.main(verbosity=2)
