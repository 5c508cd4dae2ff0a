"""Helpers shared by the Python module's tests (tests/CMakeLists.txt runs each file with
Debian's python3 from the repository root, the package of the build tree on PYTHONPATH):
finding the real data set the way tests/test_util.h does, the erd binary, temporary folders."""
import os
import pathlib
import subprocess
import tempfile
import unittest

REPO = pathlib.Path(__file__).resolve().parents[2]
NO_DATA = "Human3.6M not found: set ERD_DATA to the exp-map folder"


def real_data_dir():
    """$ERD_DATA, else ../shared/data/h3.6m/dataset beside the repository; None if absent."""
    env = os.environ.get("ERD_DATA")
    if env:
        return env if os.path.isdir(env) else None
    default = REPO.parent / "shared" / "data" / "h3.6m" / "dataset"
    return str(default) if default.is_dir() else None


def require_data(test):
    """Skips `test` (a TestCase class or method) with the C++ tests' message without the data."""
    return unittest.skipUnless(real_data_dir(), NO_DATA)(test)


def run_erd(*args):
    """(exit code, stdout, stderr) of the built erd ($ERD_BINARY); skips the calling test when it
    is not built (a build of the module alone)."""
    binary = os.environ.get("ERD_BINARY", "")
    if not os.path.isfile(binary):
        raise unittest.SkipTest(f"the erd binary is not built ({binary or 'ERD_BINARY unset'})")
    r = subprocess.run([binary, "--threads", "1", *args], capture_output=True, text=True,
                       cwd=REPO, check=False)
    return r.returncode, r.stdout, r.stderr


class TempDirTest(unittest.TestCase):
    """self.tmp: a fresh folder, removed after each test."""

    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory(prefix="erd-py-test-")
        self.tmp = pathlib.Path(self._tmp.name)

    def tearDown(self):
        self._tmp.cleanup()

    def assertRaisesErd(self, kind, part, fn, *args, **kwargs):
        """fn(*args, **kwargs) raises erd.Error of `kind` whose message contains `part`."""
        import erd
        with self.assertRaises(erd.Error) as caught:
            fn(*args, **kwargs)
        self.assertEqual(caught.exception.kind, kind, str(caught.exception))
        self.assertIn(part, str(caught.exception))
        return caught.exception


def synthetic_motion(frames, phase=0.0):
    """float32 [frames, 99] in the Human3.6M layout, as tests/test_util.h's synthetic_h36m_text:
    a smooth periodic motion in every third dim from 6 on, exactly 0 elsewhere."""
    import numpy as np
    t = np.arange(frames, dtype=np.float64)[:, None]
    d = np.arange(99, dtype=np.float64)[None, :]
    values = 0.3 * np.sin(0.05 * t * (1.0 + 0.01 * d) + phase + d)
    values[:, (np.arange(99) < 6) | (np.arange(99) % 3 != 0)] = 0.0
    return values.astype(np.float32)
