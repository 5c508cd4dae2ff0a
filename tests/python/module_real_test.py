"""The Python module on the real Human3.6M data set (CTest label "data"): the data set, the test
windows of every protocol, evaluate and score, each checked against the CLI's own output where
the erd binary is built, and bad predictions refused with erd score's messages. Skips with the
C++ tests' message where the data set is absent."""
import csv
import io
import unittest

import numpy as np

import erd
from test_util import TempDirTest, real_data_dir, require_data, run_erd


def zero_velocity(observed, n_future):
    return np.repeat(observed[-1:], n_future, axis=0)


@require_data
class RealDataset(TempDirTest):
    def test_loads_and_subsamples(self):
        data = erd.Dataset(real_data_dir())
        self.assertTrue(data.has(5, "walking", 1))
        self.assertTrue(data.file(5, "walking", 1).startswith(data.root))
        raw = data.load(5, "walking", 1)
        self.assertEqual((raw.dtype, raw.shape[1]), (np.float32, 99))
        test = erd.TestSet(data, actions="walking")
        np.testing.assert_array_equal(erd.subsample(raw), test.sequence("walking", 1))
        self.assertEqual(data.missing([5], ["walking"]), [])
        self.assertEqual(erd.data_dir(real_data_dir()), real_data_dir())
        self.assertRaisesErd("not found", "S5/directions_1", data.load, 5, "directions", 1)


@require_data
class RealTestSet(TempDirTest):
    @classmethod
    def setUpClass(cls):
        cls.data = erd.Dataset(real_data_dir())

    def test_has_the_windows_of_every_protocol(self):
        for protocol, count in (("srnn8", 8), ("w256", 256), ("all", None)):
            test = erd.TestSet(self.data, protocol=protocol, actions="walking,directions",
                               stride=50)
            self.assertEqual((test.protocol, test.stride), (protocol, 50))
            self.assertEqual(test.actions, ["walking", "directions"])
            self.assertEqual(test.testable, ["walking"])
            self.assertEqual(test.missing, {"directions": ["S5/directions_1"]})
            windows = test.windows()
            if count:
                self.assertEqual(len(windows), count)
            prefixes, futures = test.prefixes()["walking"], test.futures()["walking"]
            self.assertEqual(prefixes.shape, (len(windows), 50, 99))
            self.assertEqual(futures.shape, (len(windows), 100, 99))
            w = windows[-1]
            seq = test.sequence("walking", w["subaction"])
            np.testing.assert_array_equal(prefixes[-1], seq[w["first_observed"]:w["first_predicted"]])
            np.testing.assert_array_equal(futures[-1],
                                          seq[w["first_predicted"]:w["first_predicted"] + 100])
        self.assertIn("8 windows per action", erd.TestSet(self.data).describe())
        self.assertEqual(erd.TestSet(self.data, actions="walking").prefixes(observe=10)["walking"]
                         .shape, (8, 10, 99))

    def test_lists_the_windows_erd_windows_lists(self):
        test = erd.TestSet(self.data, protocol="w256", actions="walking,eating")
        code, out, err = run_erd("windows", "--data", real_data_dir(), "--protocol", "w256",
                                 "--actions", "walking,eating", "--format", "csv")
        self.assertEqual(code, 0, err)
        rows = list(csv.DictReader(io.StringIO(out)))
        self.assertEqual(len(rows), len(test.windows()))
        for row, w in zip(rows, test.windows()):
            self.assertEqual({k: str(v) for k, v in w.items()}, row)

    def test_refuses_unknown_protocols(self):
        self.assertRaisesErd("invalid argument", 'protocol "srnn9": expected srnn8', erd.TestSet,
                             self.data, protocol="srnn9")


@require_data
class RealScoring(TempDirTest):
    @classmethod
    def setUpClass(cls):
        cls.test = erd.TestSet(erd.Dataset(real_data_dir()), actions="walking,eating,directions")

    def test_every_way_of_predicting_gives_the_same_numbers(self):
        model = erd.evaluate(self.test, erd.load_model("zero-velocity"), metrics="euler,mpjpe")
        self.assertEqual(model.label, "zero-velocity")
        self.assertEqual(model.metrics, ["euler", "mpjpe"])
        one = erd.evaluate(self.test, zero_velocity, metrics="euler,mpjpe")
        many = erd.evaluate(self.test, lambda o, n: np.repeat(o[:, -1:], n, axis=1), batch=True,
                            metrics=["euler", "mpjpe"], label="batched")
        given = erd.score(self.test, {a: np.repeat(p[:, -1:], 100, axis=1)
                                      for a, p in self.test.prefixes().items()},
                          metrics="euler,mpjpe")
        for metric in ("euler", "mpjpe"):
            want = model.errors(metric)
            self.assertEqual(sorted(want), ["eating", "walking"])
            for scores in (one, many, given):
                for action, e in want.items():
                    np.testing.assert_array_equal(scores.errors(metric)[action], e)
        self.assertEqual(one.label, "zero_velocity")
        self.assertEqual(model.window_errors()["walking"].shape, (8, 100))
        # The published zero-velocity walking row (Martinez et al. 2017) at 80 ms.
        self.assertAlmostEqual(model.errors()["walking"][1], 0.3936, places=4)
        report = erd.report([model, many], "md", horizons="80,400", compare="hisrepitself")
        self.assertIn("| batched |", report)
        self.assertIn("hisrepitself", report)

    def test_score_reports_as_erd_score_does(self):
        predictions = {a: np.repeat(p[:, -1:], 25, axis=1) for a, p in self.test.prefixes().items()}
        path = self.tmp / "zv.npz"
        np.savez(path, **predictions)
        scores = erd.score(self.test, predictions, metrics="euler,mpjpe", label="zv")
        self.assertIsInstance(scores, erd.Scores)
        self.assertEqual(scores.frames, 25)
        more = dict(predictions, smoking=predictions["walking"])
        self.assertEqual(erd.score(self.test, more, label="zv").notes,
                         ["zv also holds smoking, not scored (not asked for, or not testable)"])
        self.assertEqual(scores.errors()["walking"].shape, (25,))
        code, out, err = run_erd("score", "--data", real_data_dir(), "--predictions", str(path),
                                 "--actions", "walking,eating,directions", "--metric",
                                 "euler,mpjpe", "--format", "csv", "-q")
        self.assertEqual(code, 0, err)
        self.assertEqual(scores.report("csv"), out)
        self.assertRaisesErd("invalid argument", "report: zv holds 25 predicted frames, too few "
                             "for the horizon of 1040 ms", scores.report, horizons="80,1040")

    def test_evaluate_reports_as_erd_eval_does(self):
        scores = erd.evaluate(self.test, erd.load_model("models/mlp.safetensors"))
        code, out, err = run_erd("eval", "--data", real_data_dir(), "--model",
                                 "models/mlp.safetensors", "--actions", "walking,eating,directions",
                                 "--format", "csv", "-q")
        self.assertEqual(code, 0, err)
        self.assertEqual(scores.report("csv"), out)

    def test_erd_score_of_our_mlps_predictions_file_gives_erd_evals_numbers(self):
        # Issue 38: another program's predictions, here our MLP's written to a file as any
        # program would write them, are scored with erd eval's numbers, to the last digit.
        model = erd.load_model("models/mlp.safetensors")
        predictions = {a: model.predict_batch(p, 100) for a, p in self.test.prefixes().items()}
        path = self.tmp / "mlp.npz"
        np.savez(path, **predictions)
        label = "mlp (models/mlp.safetensors)"
        code, scored, err = run_erd("score", "--data", real_data_dir(), "--predictions", str(path),
                                    "--label", label, "--actions", "walking,eating,directions",
                                    "--metric", "euler,mpjpe", "--format", "csv", "-q")
        self.assertEqual(code, 0, err)
        code, evaluated, err = run_erd("eval", "--data", real_data_dir(), "--model",
                                       "models/mlp.safetensors", "--actions",
                                       "walking,eating,directions", "--metric", "euler,mpjpe",
                                       "--format", "csv", "-q")
        self.assertEqual(code, 0, err)
        rows = lambda text: [r for r in csv.reader(io.StringIO(text)) if r and not r[0].startswith("#")]
        self.assertEqual(rows(scored), rows(evaluated))
        self.assertGreater(len(rows(scored)), 4)

    def test_bad_predictions_are_refused_with_erd_scores_messages(self):
        prefixes = self.test.prefixes()
        good = {a: np.repeat(p[:, -1:], 100, axis=1) for a, p in prefixes.items()}
        self.assertRaisesErd("not found", "eating", erd.score, self.test, {"walking": good["walking"]})
        short = dict(good, walking=good["walking"][:7])
        self.assertRaisesErd("shape error", "walking", erd.score, self.test, short)
        flat = dict(good, walking=good["walking"][:, :, :98])
        self.assertRaisesErd("shape error", "99", erd.score, self.test, flat)
        nan = {a: p.copy() for a, p in good.items()}
        nan["eating"][3, 10, 20] = np.nan
        self.assertRaisesErd("numeric error", "eating", erd.score, self.test, nan)
        self.assertRaisesErd("shape error", "walking: the predictor returned 100x98 frames, "
                             "expected 100x99", erd.evaluate, self.test,
                             lambda o, n: np.zeros((n, 98), np.float32))
        self.assertRaisesErd("shape error", "predictor: the returned array has shape (100, 99), "
                             "expected [windows, frames, dims]", erd.evaluate, self.test,
                             lambda o, n: np.zeros((n, 99), np.float32), batch=True)
        self.assertRaisesErd("shape error", "walking: the predictor returned 100 predictions for "
                             "8 windows", erd.evaluate, self.test, zero_velocity, batch=True)
        self.assertRaisesErd("invalid argument", "evaluate: predictor is a int", erd.evaluate,
                             self.test, 3)

        def failing(observed, n_future):
            raise ValueError("my model broke")
        with self.assertRaisesRegex(ValueError, "my model broke"):
            erd.evaluate(self.test, failing)

    def test_errors_carry_the_clis_messages(self):
        missing = "models/no-such-model.safetensors"
        code, _, err = run_erd("predict", "--data", real_data_dir(), "--model", missing,
                               "--action", "walking", "--out", "/dev/null")
        self.assertEqual(code, 1)
        e = self.assertRaisesErd("not found", missing, erd.load_model, missing)
        self.assertEqual(err.strip(), "erd: error: " + str(e))


if __name__ == "__main__":
    unittest.main(verbosity=2)
