"""erd from Python: the Human3.6M motion-prediction protocol, erd's models, kinematics, BVH and
rendering, numpy arrays in and out (docs/python.md).

    import erd
    test = erd.TestSet(erd.Dataset(), protocol="srnn8")       # subject 5, 25 fps
    scores = erd.evaluate(test, erd.load_model("models/mlp.safetensors"), metrics="euler,mpjpe")
    print(scores.report("md", compare="zero-velocity"))

The extension erd._erd binds the C++ library; erd.safetensors reads erd's model files (and any
other safetensors file) with numpy alone.
"""
from erd._erd import *  # noqa: F401,F403 (the module's surface is the extension's)
from erd._erd import __version__  # noqa: F401
from erd import safetensors  # noqa: F401
