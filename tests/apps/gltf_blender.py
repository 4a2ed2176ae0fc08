# Imports a .glb written by dqmotion with Blender's own glTF importer (Debian's blender 3.4, as
# shipped) and checks it against dqmotion's session JSON of the same export (issue 14 item 4):
#   - the import finishes; one Blender object per glTF node; one action per animated node (the
#     importer makes one per node and glTF animation, and dqmotion writes one animation);
#   - the key positions' extras became custom properties (t);
#   - the motion's object, at the frame of a sample's time (the importer puts glTF time t at frame
#     t * scene fps), sits where dqmotion's pose puts it: d = (Q0 Q* - Q Q0*) / (Q Q*) (math
#     (2.8)) in Blender's axes (x, -z, y) (the importer's +Y up -> +Z up), and halfway between two
#     samples at their lerp (glTF LINEAR translation).
# Run: blender -b --factory-startup --python-exit-code 1 --python gltf_blender.py -- \
#        --glb X.glb --session X.json --motion NAME [--tolerance 1e-5]
import json
import math
import re
import struct
import sys

import bpy

argv = sys.argv[sys.argv.index("--") + 1:] if "--" in sys.argv else []
args = dict(zip([a.lstrip("-") for a in argv[0::2]], argv[1::2]))
tol = float(args.get("tolerance", "1e-5"))
failures = []


def fail(msg):
    failures.append(msg)
    print("blender check: " + msg, file=sys.stderr)


# the file's own structure (glTF 2.0 §4.4: 12-byte header, then the JSON chunk)
with open(args["glb"], "rb") as f:
    blob = f.read()
magic, version, _ = struct.unpack_from("<4sII", blob, 0)
length, kind = struct.unpack_from("<I4s", blob, 12)
doc = json.loads(blob[20:20 + length])
nodes = len(doc["nodes"])
animated = {(a, c["target"]["node"]) for a, anim in enumerate(doc.get("animations", [])) for c in anim["channels"]}

# dqmotion's values: the motion's samples in the session (Q1..Q4, Q0_1..Q0_4, scalar last)
with open(args["session"]) as f:
    session = json.load(f)
cap = next(c for c in session["captures"] if c["name"] == args["motion"])
samples = [s for s in cap["samples"] if s.get("pose")]


def mul(a, b):  # Hamilton product, (x, y, z, w)
    return [a[3] * b[0] + a[0] * b[3] + a[1] * b[2] - a[2] * b[1],
            a[3] * b[1] - a[0] * b[2] + a[1] * b[3] + a[2] * b[0],
            a[3] * b[2] + a[0] * b[1] - a[1] * b[0] + a[2] * b[3],
            a[3] * b[3] - a[0] * b[0] - a[1] * b[1] - a[2] * b[2]]


def conj(q):
    return [-q[0], -q[1], -q[2], q[3]]


def translation(p):  # math (2.8)
    Q, Q0 = p[:4], p[4:]
    a, b = mul(Q0, conj(Q)), mul(Q, conj(Q0))
    n = sum(x * x for x in Q)
    return [(a[i] - b[i]) / n for i in range(3)]


k = len(samples) // 2
d0, d1 = translation(samples[k]["pose"]), translation(samples[k + 1]["pose"])
expected = [(samples[k]["t"], d0),
            (0.5 * (samples[k]["t"] + samples[k + 1]["t"]), [0.5 * (a + b) for a, b in zip(d0, d1)])]

bpy.ops.wm.read_factory_settings(use_empty=True)
# Shading "Flat": Debian 12's Blender 3.4.1 importer fails under its default "Normals" shading on
# Debian's numpy 1.24 for any glTF with meshes (gltf2_blender_mesh.py set_poly_smoothing uses
# np.bool, which numpy 1.24 removed); dqmotion's meshes are flat-shaded anyway
result = bpy.ops.import_scene.gltf(filepath=args["glb"], import_shading="FLAT")
if result != {"FINISHED"}:
    fail("import returned %s" % result)
objects = list(bpy.data.objects)
actions = list(bpy.data.actions)
if magic != b"glTF" or version != 2 or kind != b"JSON":
    fail("not a glTF 2.0 binary")
if len(objects) != nodes:
    fail("%d objects for %d glTF nodes" % (len(objects), nodes))
if len(actions) != len(animated):
    fail("%d actions for %d animated nodes" % (len(actions), len(animated)))
keys = [o for o in objects if re.search(r"(^|_)key_[0-9]+$", o.name)]
if not keys or any(not isinstance(o.get("t"), float) for o in keys):
    fail("key positions without their time t (%d key objects)" % len(keys))
obj = next((o for o in objects if o.get("track") == args["motion"] and o.parent and o.parent.name == "motions"), None)
if obj is None:
    fail("no object for motion '%s'" % args["motion"])
scene = bpy.context.scene
fps = scene.render.fps / scene.render.fps_base
gaps = []
if obj is not None:
    if not (obj.animation_data and obj.animation_data.action):
        fail("the motion's object has no active action")
    for t, d in expected:
        frame = t * fps
        scene.frame_set(int(math.floor(frame)), subframe=frame - math.floor(frame))
        p = obj.matrix_world.translation
        want = (d[0], -d[2], d[1])  # glTF (x, y, z) -> Blender (x, -z, y)
        gap = max(abs(p[i] - want[i]) for i in range(3))
        gaps.append(gap)
        if not gap <= tol:
            fail("at t = %r s (frame %r) Blender puts the object at %s, dqmotion at %s (gap %g m > %g)"
                 % (t, frame, tuple(p), want, gap, tol))
print(json.dumps({"objects": len(objects), "nodes": nodes, "actions": len(actions), "animated_nodes": len(animated),
                  "keys": len(keys), "fps": fps, "motion_object": obj.name if obj else None, "gaps": gaps,
                  "failures": failures}))
sys.exit(1 if failures else 0)
