# The example of docs/python.md: track -> capture -> design -> plot (matplotlib) or print.
# Run from the repo root after a build:  PYTHONPATH=build/release/python python3 python/examples/notebook.py
import pathlib
import sys

import numpy as np

import dqmotion as dq

video = "/usr/share/doc/opencv-doc/examples/data/vtest.avi"  # Debian's opencv-doc
recording = pathlib.Path("data/landmarks/arm_raise.jsonl")    # the repo's built-in recording
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "python-example")
out.mkdir(exist_ok=True)

# 1. Track a video to landmark arrays (the GIL is released while it runs).
def progress(done, total):
    if done % 20 == 0 or done == total:
        print(f"  tracked {done}/{total} frames")

lm = dq.track(video, max_frames=60, progress=progress)
found = ~np.isnan(lm["pose"][:, 0, 0])
print(f"track: {len(lm['t'])} frames, a body in {found.sum()}, pose array {lm['pose'].shape}")
walk = dq.capture(lm, "joints", parts="right-hip,right-ankle", frame="pixels")
for slug, tr in walk["tracks"].items():
    d = dq.dq_translation(tr["poses"])
    print(f"  {slug}: {len(d)} positions, moved {np.linalg.norm(d[-1] - d[0]):.1f} px")

# 2. Capture the right upper arm, with key positions (pauses), from the built-in recording.
cap = dq.capture(recording, "limbs", parts="right-upper-arm", key_positions=True)
arm = cap["tracks"]["right-upper-arm"]
print(f"capture: frame {cap['frame']} ({cap['unit']}), {len(arm['poses'])} poses, "
      f"{len(arm['key_poses'])} key positions at t = {np.round(arm['key_t'], 2)} s")

# 3. Design motions through the key positions: every kind.
keys = arm["key_poses"]
for method in ("screw", "bezier", "bspline", "interpolate", "fit"):
    m = dq.design(keys, method, degree=2, clamp_degree=True, radius=0.1, times=arm["key_t"])
    poses = m.sample(50, normalized=True)
    gap = dq.pose_distance(poses[:-1], poses[1:], radius=0.1).max()
    print(f"design {method:11s}: degree {m.degree}, key u = {np.round(m.key_parameters, 3)}, "
          f"largest step {gap:.4f}")
m = dq.design(keys, "interpolate", degree=2, clamp_degree=True, radius=0.1, times=arm["key_t"])
u = dq.sample_parameters(50)
poses = m.sample(50, normalized=True)
angle = np.degrees(dq.quat_to_axis_angle(dq.dq_rotation(poses))[1])
elbow = dq.dq_translation(poses)
written = dq.write(out / "arm.glb", dq.motion_tracks(m, 50, "right upper arm", frame="camera", keys=keys))
print("wrote", *written)

# 4. Plot (or print) the designed motion against the captured poses.
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots()
    ax.plot(m.t_of_u(u), angle, label="designed (interpolate)")
    ax.plot(arm["t"], np.degrees(dq.quat_to_axis_angle(dq.dq_rotation(arm["poses"]))[1]), ".", label="captured")
    ax.set_xlabel("t (s)")
    ax.set_ylabel("rotation angle (deg)")
    ax.legend()
    fig.savefig(out / "arm.png")
    print("plotted", out / "arm.png")
except ImportError:
    print("   t (s)   angle (deg)   x, y, z (m)")
    for k in range(0, 50, 7):
        print(f"  {m.t_of_u(u[k])[0]:6.2f}   {angle[k]:9.2f}   {np.round(elbow[k], 3)}")
