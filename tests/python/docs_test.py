"""The example of docs/python.md, run as written (CTest label "data"): its PyTorch part where
python3-torch is installed, else a numpy zero-velocity predictor of the same signature in its
place (said in a message), then its scoring and rendering part. Untrained, the example's model
is the zero-velocity baseline, so either way the scores must be zero-velocity's, exactly."""
import contextlib
import io
import os
import re
import unittest

import numpy as np

import erd
from test_util import REPO, TempDirTest, real_data_dir, require_data

try:
    import torch  # noqa: F401 (only whether it is there)
except ImportError:
    torch = None


def example_part(marker):
    """The ```python block that follows `<!-- example: marker -->` in docs/python.md."""
    text = (REPO / "docs" / "python.md").read_text()
    m = re.search(r"<!-- example: " + re.escape(marker) + r" -->\n```python\n(.*?)```", text,
                  re.S)
    if m is None:
        raise AssertionError(f"docs/python.md has no example part '{marker}'")
    return m.group(1)


def numpy_predict(observed, n_future):
    """The untrained example model's predictions, without PyTorch: the last frame held."""
    return np.repeat(observed[:, -1:], n_future, axis=1)


@require_data
class DocsExample(TempDirTest):
    def test_runs_and_scores_the_untrained_model_as_zero_velocity(self):
        names = {}
        if torch is None:
            print("\nnote: python3-torch is not installed: the example's PyTorch model is "
                  "skipped, its scoring and rendering run with a numpy zero-velocity predictor")
            names.update(np=np, erd=erd, predict=numpy_predict)
        else:
            exec(compile(example_part("the model (PyTorch)"), "docs/python.md", "exec"), names)
        cwd = os.getcwd()
        os.environ.setdefault("ERD_DATA", real_data_dir())
        os.chdir(self.tmp)  # the example writes walking.gif and walking.png where it runs
        try:
            out = io.StringIO()
            with contextlib.redirect_stdout(out):
                exec(compile(example_part("scoring and rendering (erd)"), "docs/python.md",
                             "exec"), names)
        finally:
            os.chdir(cwd)
        self.assertIn("| next-frame |", out.getvalue())
        scores, test = names["scores"], names["test"]
        self.assertEqual(scores.metrics, ["euler", "mpjpe"])
        zero = erd.evaluate(test, erd.load_model("zero-velocity"), metrics="euler,mpjpe")
        for metric in ("euler", "mpjpe"):
            for action, e in zero.errors(metric).items():
                np.testing.assert_array_equal(scores.errors(metric)[action], e)
        film = names["film"]
        self.assertEqual(film.shape, (25, 300, 480, 3))
        # The truth on the left, the prediction on the right.
        for motion, columns in ((names["truth"], slice(0, 240)), (names["guess"], slice(240, 480))):
            np.testing.assert_array_equal(film[:, :, columns], erd.render(
                erd.joint_positions(motion[::4]), width=240, height=300))
        self.assertEqual((self.tmp / "walking.gif").read_bytes()[:6], b"GIF89a")


if __name__ == "__main__":
    unittest.main(verbosity=2)
