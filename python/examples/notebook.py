# The example of docs/python.md: track -> capture -> design -> plot (matplotlib) or print.
# Run from the repo root after a build:  PYTHONPATH=build/release/python python3 python/examples/notebook.py
import pathlib
import sys

import numpy as np

import dqmotion as dq

video = "/usr/share/doc/opencv-doc/examples/data/Megamind.avi"  # Debian's opencv-doc
recording = pathlib.Path("data/landmarks/arm_raise.jsonl")    # the repo's built-in recording
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "python-example")
out.mkdir(exist_ok=True)

# 1. Track a video to landmark arrays (the GIL is released while it runs).
def progress(done, total):
    if done % 30 == 0 or done == total:
        print(f"  tracked {done}/{total} frames")

lm = dq.track(video, max_frames=90, progress=progress)
found = ~np.isnan(lm["pose"][:, 0, 0])
print(f"track: {len(lm['t'])} frames ({lm['width'][0]}x{lm['height'][0]}), a body in {found.sum()}, "
      f"pose array {lm['pose'].shape}, right hand in {(~np.isnan(lm['right_hand'][:, 0, 0])).sum()}")
joints = dq.capture(lm, "joints", parts="head,right-wrist,left-wrist", frame="pixels")
for slug, tr in joints["tracks"].items():
    d = dq.dq_translation(tr["poses"])
    path = np.linalg.norm(np.diff(d, axis=0), axis=1).sum() if len(d) > 1 else 0.0
    print(f"  {slug}: {len(d)} positions in W, path length {path:.0f} px")
# a least-squares fit of 6 control poses through the tracked right upper arm, with its error
tracked = dq.capture(lm, "limbs", parts="right-upper-arm", frame="pixels")["tracks"]["right-upper-arm"]
fit = dq.design(tracked["poses"], "fit", degree=3, fit_controls=6, param="chord")
print(f"  right upper arm: fit of {len(tracked['poses'])} poses by {fit.info['controls']} control poses, "
      f"largest pose distance {fit.info['fit_max_error']:.4f}")

# 2. Capture the right upper arm, with key positions (pauses), from the built-in recording.
cap = dq.capture(recording, "limbs", parts="right-upper-arm", key_positions=True)
arm = cap["tracks"]["right-upper-arm"]
print(f"capture: frame {cap['frame']} ({cap['unit']}), {len(arm['poses'])} poses, "
      f"{len(arm['key_poses'])} key positions at t = {np.round(arm['key_t'], 2)} s")

# 3. Design motions: every kind through the key positions, and a fit to all the captured poses.
keys = arm["key_poses"]
for method in ("screw", "bezier", "bspline", "interpolate", "fit"):
    if method == "fit":
        m = dq.design(arm["poses"], "fit", degree=3, fit_controls=5, radius=0.1, times=arm["t"])
    else:
        m = dq.design(keys, method, degree=2, clamp_degree=True, radius=0.1, times=arm["key_t"])
    poses = m.sample(50, normalized=True)
    step = dq.pose_distance(poses[:-1], poses[1:], radius=0.1).max()
    print(f"design {method:11s}: degree {m.degree}, {m.info['controls']} control poses, "
          f"t(u=0.5) = {m.t_of_u(0.5)[0]:5.2f} s, largest step {step:.4f}")
m = dq.design(keys, "interpolate", degree=2, clamp_degree=True, radius=0.1, times=arm["key_t"])
u = dq.sample_parameters(50)
poses = m.sample(50, normalized=True)
angle = np.degrees(dq.quat_to_axis_angle(dq.dq_rotation(poses))[1])
origin = dq.dq_translation(poses)  # the limb frame's origin in C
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
    print("   t (s)   angle (deg)   origin x, y, z (m)")
    for k in range(0, 50, 7):
        print(f"  {m.t_of_u(u[k])[0]:6.2f}   {angle[k]:9.2f}   {np.round(origin[k], 3)}")
