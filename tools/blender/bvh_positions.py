# Imports a BVH file with Blender's own BVH add-on (default settings: Forward -Z, Up Y, scale
# 1, rotation NATIVE) and writes the world position of every bone head at the given frames
# as JSON: {"frames": [k, ...], "bones": {name: [[x, y, z] per frame]}}. Frame k of the file
# is Blender frame 1 + k. Used by tests/io/blender_test.cpp:
#   blender -b --factory-startup --python tools/blender/bvh_positions.py -- in.bvh out.json 0 5
import builtins
import json
import sys

import bpy

# Debian bookworm's Blender 3.4.1 add-on opens the file with mode 'rU', which Python 3.11
# refuses (docs/spec/formats.md 2.4); current upstream uses 'r'. Strip the 'U'.
_open = builtins.open


def _open_without_u(file, mode="r", *args, **kwargs):
    return _open(file, mode.replace("U", ""), *args, **kwargs)


builtins.open = _open_without_u

argv = sys.argv[sys.argv.index("--") + 1:]
path, out, frames = argv[0], argv[1], [int(k) for k in argv[2:]]
bpy.ops.import_anim.bvh(filepath=path)
armature = next(o for o in bpy.context.scene.objects if o.type == "ARMATURE")
positions = {b.name: [] for b in armature.pose.bones}
for k in frames:
    bpy.context.scene.frame_set(1 + k)
    for b in armature.pose.bones:
        p = armature.matrix_world @ b.head
        positions[b.name].append([p.x, p.y, p.z])
with _open(out, "w") as f:
    json.dump({"frames": frames, "bones": positions}, f)
