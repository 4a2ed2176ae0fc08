"""dqmotion: motion capture and rational motion design with dual quaternions, from Python.

The C++ library (geometry, motion, capture, io, vision) with NumPy arrays in and out::

    import dqmotion as dq
    lm = dq.track("take1.mp4", progress=lambda done, total: print(done, total))
    cap = dq.capture(lm, mode="hand-spatial", hand="right", key_positions=True)
    keys = cap["tracks"]["right-hand"]["key_poses"]          # (K, 8)
    motion = dq.design(keys, method="interpolate", param="centripetal")
    poses = motion.sample(100, normalized=True)                # (100, 8)
    dq.write("motion.glb", dq.motion_tracks(motion, 100))

Conventions (design §3; the C++ headers state them too):

* A quaternion is 4 numbers ``(x, y, z, w)``, the scalar LAST.
* A pose is a dual quaternion of 8 numbers ``(Q1, Q2, Q3, Q4, Q0_1, Q0_2, Q0_3, Q0_4)``: the real
  part Q (the rotation) then the dual part Q0, each scalar last; ``Q0 = 1/2 d Q`` for a translation
  d (math (2.7)). Poses are homogeneous: ``s * pose`` (s != 0, also -1) is the same pose. Arrays of
  poses are ``(N, 8)`` float64; where a function accepts gaps, a row of 8 NaN is "no pose".
* Matrices are NumPy's row-major ``R[i, j]`` and act on column vectors: ``p' = R p + d``; a 4x4 is
  ``[[R, d], [0, 0, 0, 1]]``.
* Euler angles ``(rx, ry, rz)`` in radians with ``R = Rz(rz) Ry(ry) Rx(rx)`` (about the fixed x,
  then y, then z axis).
* Frames: W is the source image in pixels (origin at the image centre, x right, y up, z toward the
  camera); C is the camera in metres (the same axes, origin at the optical centre).
* The geometry functions take one value or any leading dimensions: ``quat_to_matrix(q)`` with q of
  shape (4,) gives (3, 3), with (N, M, 4) gives (N, M, 3, 3); two inputs broadcast.

Errors carry the C++ message: :class:`InputError` (a ``ValueError``) for bad input (wrong shapes,
NaN or degenerate poses, unknown options), :class:`ParseError` (an ``InputError`` with ``file``,
``line`` and ``field``) for a malformed file, :class:`FileError` (an ``OSError``) for a file that
cannot be opened, read or written.
"""

import numpy as _np

from . import _dqmotion as _core
from ._dqmotion import FileError, InputError, ParseError

__all__ = [
    "InputError", "ParseError", "FileError", "HAVE_TRACKER",
    "SEED_DISTANCE_RADIUS", "BODY_DISTANCE_RADIUS",
    "quat_from_matrix", "quat_to_matrix", "quat_from_axis_angle", "quat_to_axis_angle",
    "euler_to_matrix", "matrix_to_euler", "dq_from_matrix", "dq_to_matrix",
    "dq_from_quat_translation", "dq_from_rotation_translation", "dq_from_euler_translation",
    "dq_translation", "dq_rotation", "dq_normalize", "dq_multiply", "align_signs", "pose_distance",
    "Motion", "design", "sample_parameters", "motion_tracks",
    "read_landmarks", "write_landmarks", "track", "capture", "capture_tracks",
    "read", "write", "convert", "left_out_by", "detect_format", "read_bvh",
]

InputError.__doc__ = "Bad input (a ValueError): wrong array shapes, NaN or degenerate poses, unknown options; the C++ message."
ParseError.__doc__ = ("A malformed file (an InputError): .file, .line (1-based; 0 = the whole file) and .field name "
                      "the place; the C++ reader's message.")
FileError.__doc__ = "A file that cannot be opened, read or written, or a missing input (an OSError); the C++ message."

#: True when the module was built with the vision library (:func:`track` exists).
HAVE_TRACKER = bool(_core.HAVE_TRACKER)
#: The seed's pose-distance radius R = 10000 (px): a rotation measure in practice (math §3.2).
SEED_DISTANCE_RADIUS = float(_core.SEED_DISTANCE_RADIUS)
#: The body-sized radius R = 100 (px in W; design §4.7), the default of :func:`pose_distance`.
BODY_DISTANCE_RADIUS = float(_core.BODY_DISTANCE_RADIUS)


# ----------------------------------------------------------------------------- array plumbing
def _asarray(x, what):
    try:
        return _np.asarray(x, dtype=_np.float64)
    except (TypeError, ValueError) as e:
        raise InputError(f"{what}: not an array of numbers ({e})") from None


def _call(fn, inputs):
    """fn over (N, *tail) rows; inputs = [(value, tail, what)]; leading dims broadcast."""
    arrays, leads = [], []
    for x, tail, what in inputs:
        a = _asarray(x, what)
        k = len(tail)
        if a.ndim < k or tuple(a.shape[a.ndim - k:]) != tuple(tail):
            want = ", ".join(["..."] + [str(t) for t in tail])
            raise InputError(f"{what}: expected an array of shape ({want}), got {a.shape}")
        arrays.append(a)
        leads.append(a.shape[:a.ndim - k])
    try:
        lead = _np.broadcast_shapes(*leads)
    except ValueError:
        raise InputError("the inputs' shapes do not broadcast: "
                         + ", ".join(str(a.shape) for a in arrays)) from None
    flat = [_np.ascontiguousarray(_np.broadcast_to(a, lead + tuple(t))).reshape((-1,) + tuple(t))
            for a, (_, t, _) in zip(arrays, inputs)]
    out = fn(*flat)
    if isinstance(out, tuple):
        return tuple(o.reshape(lead + o.shape[1:]) for o in out)
    return out.reshape(lead + out.shape[1:])


# ----------------------------------------------------------------------------------- geometry
def quat_from_matrix(R):
    """Unit quaternion(s) (x, y, z, w), w >= 0, of rotation matrices R (..., 3, 3) (Shepperd 1978).

    InputError when a matrix is not a rotation (orthonormal with det +1 to 1e-6) or not finite."""
    return _call(_core.quat_from_matrix, [(R, (3, 3), "rotation matrices")])


def quat_to_matrix(q):
    """Rotation matrices (..., 3, 3) of quaternions q (..., 4) = (x, y, z, w), any non-zero scale
    (math (2.13) divided by q q*). InputError for |q| ~ 0 or NaN."""
    return _call(_core.quat_to_matrix, [(q, (4,), "quaternions")])


def quat_from_axis_angle(axis, angle):
    """Quaternions (..., 4) of a rotation by angle (radians, (...)) about axis (..., 3), which is
    normalised here: (sin(angle/2) axis, cos(angle/2)) (math (4.6)). A zero axis is allowed only
    with angle 0."""
    return _call(_core.quat_from_axis_angle, [(axis, (3,), "axes"), (angle, (), "angles")])


def quat_to_axis_angle(q):
    """(axis (..., 3), angle (...)) of quaternions q (..., 4): a unit axis and an angle in
    [0, pi] radians; the identity gives axis (0, 0, 1) and angle 0."""
    return _call(_core.quat_to_axis_angle, [(q, (4,), "quaternions")])


def euler_to_matrix(e):
    """Rotation matrices (..., 3, 3) of Euler angles e (..., 3) = (rx, ry, rz) in radians:
    R = Rz(rz) Ry(ry) Rx(rx)."""
    return _call(_core.euler_to_matrix, [(e, (3,), "Euler angles")])


def matrix_to_euler(R):
    """Euler angles (..., 3) = (rx, ry, rz), radians, with R = Rz(rz) Ry(ry) Rx(rx) and ry in
    [-pi/2, pi/2] (rx = 0 at gimbal lock), of rotation matrices R (..., 3, 3)."""
    return _call(_core.matrix_to_euler, [(R, (3, 3), "rotation matrices")])


def dq_from_matrix(M):
    """Poses (..., 8) of rigid 4x4 matrices M (..., 4, 4) = [[R, d], [0, 0, 0, 1]]:
    Q from R, Q0 = 1/2 d Q (math (2.7)). InputError when M is not rigid."""
    return _call(_core.dq_from_matrix, [(M, (4, 4), "4x4 matrices")])


def dq_to_matrix(poses):
    """4x4 matrices (..., 4, 4) [[R, d], [0, 0, 0, 1]] of poses (..., 8), homogeneous or not
    (math (2.13) and (2.8): R from Q / QQ*, d = (Q0 Q* - Q Q0*) / QQ*)."""
    return _call(_core.dq_to_matrix, [(poses, (8,), "poses")])


def dq_from_quat_translation(q, d):
    """Poses (..., 8) of a rotation quaternion q (..., 4) (x, y, z, w; any non-zero scale: the
    pose keeps it) and a translation d (..., 3): (q, 1/2 d q) (math (2.7))."""
    return _call(_core.dq_from_quat_translation, [(q, (4,), "quaternions"), (d, (3,), "translations")])


def dq_from_rotation_translation(R, d):
    """Poses (..., 8) of rotation matrices R (..., 3, 3) and translations d (..., 3)."""
    return dq_from_quat_translation(quat_from_matrix(R), d)


def dq_from_euler_translation(e, d):
    """Poses (..., 8) of Euler angles e (..., 3) (radians, R = Rz Ry Rx) and translations d (..., 3)."""
    return dq_from_rotation_translation(euler_to_matrix(e), d)


def dq_translation(poses):
    """Translations d (..., 3) of poses (..., 8): d = (Q0 Q* - Q Q0*) / (QQ*) (math (2.8))."""
    return _call(_core.dq_translation, [(poses, (8,), "poses")])


def dq_rotation(poses):
    """Unit rotation quaternions (..., 4) (x, y, z, w) of poses (..., 8): Q / |Q|."""
    return _call(_core.dq_rotation, [(poses, (8,), "poses")])


def dq_normalize(poses):
    """Unit dual quaternions (..., 8) of the same poses: |Q| = 1 and Q . Q0 = 0 (the Plücker
    condition). InputError for |Q| ~ 0 (a degenerate pose) or NaN."""
    return _call(_core.dq_normalize, [(poses, (8,), "poses")])


def dq_multiply(a, b):
    """Products a * b (..., 8) of poses, broadcast: the pose "first b, then a"
    ((A + eps A0)(B + eps B0) = AB + eps (A B0 + A0 B))."""
    return _call(_core.dq_multiply, [(a, (8,), "first poses"), (b, (8,), "second poses")])


def align_signs(poses):
    """A copy of poses (N, 8) with signs flipped (real and dual parts together) so that
    Q_i . Q_(i-1) >= 0 along the sequence (design §3), as design() does before blending."""
    a = _asarray(poses, "poses")
    if a.ndim != 2 or a.shape[1] != 8:
        raise InputError(f"poses: expected an array of shape (N, 8), got {a.shape}")
    return _core.align_signs(a)


def pose_distance(a, b, radius=BODY_DISTANCE_RADIUS):
    """The biquaternion pose distance (math (3.4)-(3.7), design §3) between poses a and b
    (..., 8), broadcast; sign-invariant. radius R is a length in the poses' units (100 px for W,
    the default; 0.1 m for C; the seed used 10000 px = SEED_DISTANCE_RADIUS)."""
    return _call(lambda x, y: _core.pose_distance(x, y, float(radius)),
                 [(a, (8,), "first poses"), (b, (8,), "second poses")])


# ------------------------------------------------------------------------------------- motion
class Motion:
    """A rational motion designed by :func:`design`, parametrised on u in [0, 1].

    Attributes: ``method``, ``degree``, ``info`` (a dict: method, degree, parametrization, keys,
    controls, degree_clamped, uniform_knots_fallback, growth, fit_max_error, notes),
    ``key_parameters`` (one u per key: where the motion passes it, or for Bézier / B-spline
    approximation its Greville abscissa), ``control_points`` (M, 8), ``knots`` (B-spline
    motions; else empty), ``has_times``."""

    def __init__(self, core):
        self._m = core

    @property
    def degree(self):
        return self._m.degree

    @property
    def info(self):
        return self._m.info

    @property
    def method(self):
        return self._m.info["method"]

    @property
    def key_parameters(self):
        return self._m.key_parameters

    @property
    def control_points(self):
        return self._m.control_points

    @property
    def knots(self):
        return self._m.knots

    @property
    def has_times(self):
        return self._m.has_times

    def sample(self, n=100, normalized=False):
        """n poses (n, 8) at u = k/(n-1), both ends included (:func:`sample_parameters`).
        normalized=False gives Q^(u) as evaluated (homogeneous: its scale is the rational weight);
        True gives the unit dual quaternions of the same poses."""
        return self._m.sample(int(n), bool(normalized))

    def evaluate(self, u, normalized=False):
        """Poses at parameters u (a number: (8,); an array (M,): (M, 8)), each in [0, 1]."""
        scalar = _np.ndim(u) == 0
        out = self._m.evaluate(_np.atleast_1d(_asarray(u, "u")), bool(normalized))
        return out[0] if scalar else out

    def matrices(self, u):
        """4x4 rigid matrices (M, 4, 4) (or (4, 4) for a number) at parameters u."""
        scalar = _np.ndim(u) == 0
        out = self._m.matrices(_np.atleast_1d(_asarray(u, "u")))
        return out[0] if scalar else out

    def t_of_u(self, u):
        """Seconds at parameters u: the piecewise-linear map through (key_parameters, times)
        given to design(times=...). InputError for a motion without times."""
        return self._m.t_of_u(_np.atleast_1d(_asarray(u, "u")))

    def u_of_t(self, t):
        """Parameters at times t (seconds), the inverse of :meth:`t_of_u`."""
        return self._m.u_of_t(_np.atleast_1d(_asarray(t, "t")))

    def __repr__(self):
        i = self.info
        return f"<dqmotion.Motion {i['method']} degree {i['degree']}, {i['keys']} keys, {i['controls']} controls>"


def design(keys, method="bspline", degree=3, param="uniform", *, fit_controls=0, fit_tolerance=0.0,
           fit_smoothing=0.0, radius=BODY_DISTANCE_RADIUS, align_signs=True, clamp_degree=False,
           times=None):
    """Design a rational motion through / near key poses (design §4.1-4.6) and return a :class:`Motion`.

    keys: (N, 8) poses (homogeneous: a key's scale is its weight in the rational motion).
    method: "screw" (piecewise, math (2.14)), "bezier" (degree N-1, (2.15)), "bspline"
    (approximation of degree ``degree`` with clamped uniform knots, eqns 2.16-2.17),
    "interpolate" (global interpolation, eqns 2.18-2.20 / NURBS Book §9.2.1) or "fit"
    (least-squares, NURBS Book §9.4.1; ``fit_controls`` control poses, else the fewest meeting
    ``fit_tolerance``; ``fit_smoothing`` is a second-difference penalty, Eilers & Marx 1996).
    param: "uniform", "chord" or "centripetal" (interpolate and fit), from pose distances of
    radius ``radius``. ``clamp_degree`` lowers a degree the keys cannot carry instead of failing.
    times: optional (N,) seconds, one per key, increasing: gives the motion its map u <-> t.
    InputError for no keys, NaN, a degenerate key, too few keys for the degree, an unknown method."""
    k = _asarray(keys, "key poses")
    t = None if times is None else _asarray(times, "times")
    return Motion(_core.design(k, method, int(degree), param, int(fit_controls), float(fit_tolerance),
                               float(fit_smoothing), float(radius), bool(align_signs), bool(clamp_degree), t))


def sample_parameters(n):
    """The parameters u = k/(n-1), k = 0..n-1, of Motion.sample(n) (u = [0] for n = 1)."""
    n = int(n)
    if n < 1:
        raise InputError("samples must be at least 1")
    return _np.zeros(1) if n == 1 else _np.arange(n) / (n - 1)


def motion_tracks(motion, n=101, name="motion", *, frame="pixels", width=640, height=480, keys=None):
    """A track set (for :func:`write`) holding ``motion`` sampled at n parameters, unit poses,
    with its u (and t when the motion has times); ``keys`` (K, 8) adds them as a key-position
    track. frame: "pixels" (W) or "camera" (C): the frame the poses are in."""
    u = sample_parameters(n)
    tr = {"name": name, "what": f"motion: {motion.method} degree {motion.degree}", "motion": True,
          "u": u, "poses": motion.sample(n, normalized=True), "kind": "hand", "space": "spatial"}
    if motion.has_times:
        tr["t"] = motion.t_of_u(u)
    tracks = [tr]
    if keys is not None:
        k = _asarray(keys, "keys")
        tracks.insert(0, {"name": f"{name} keys", "what": "key positions", "key_positions": True,
                          "poses": k, "kind": "hand", "space": "spatial"})
    return {"tracks": tracks, "frame": frame, "width": int(width), "height": int(height),
            "source": "dqmotion Python"}


# ---------------------------------------------------------------------------- landmarks, capture
def read_landmarks(path):
    """Read a landmark JSON Lines file (design §7) into a dict of arrays, N frames:
    ``t`` (N,) seconds, ``frame`` (N,) int64, ``width`` / ``height`` (N,) pixels, ``pose``
    (N, 33, 4) = x, y, z, visibility (MediaPipe's normalised image coordinates), ``left_hand`` /
    ``right_hand`` (N, 21, 3), ``pose_world`` (N, 33, 3) and ``left_hand_world`` /
    ``right_hand_world`` (N, 21, 3) metric world landmarks (metres, MediaPipe's axes). A part
    absent from a frame is all NaN there."""
    return _core.read_landmarks(str(path))


def write_landmarks(path, landmarks):
    """Write a landmarks dict (as :func:`read_landmarks` / :func:`track` give) as JSON Lines,
    through a temporary renamed over ``path``. ``frame`` may be left out (0..N-1); parts may be
    left out or None."""
    _core.write_landmarks(str(path), dict(landmarks))


def track(input, *, complexity=1, hands=True, models="", fps=30.0, max_frames=0, progress=None):
    """Track body and hand landmarks in a video file, an image or a folder of images (sorted by
    name, timestamped at ``fps``) with the native MediaPipe Holistic tracker, as ``dqmotion track``.

    Returns the landmarks dict of :func:`read_landmarks`, plus ``missing`` (images that could not
    be decoded) and ``source`` ("video", "image", "image folder"). complexity: pose model 0 lite,
    1 full, 2 heavy; hands=False tracks the body only; models: the model folder (default
    $DQM_MODEL_DIR, else ~/.cache/dqmotion/models, filled by scripts/fetch-models);
    max_frames > 0 stops after that many. progress(done, total) is called after every frame
    (total 0 when unknown); an exception it raises (or Ctrl-C) stops the tracking and propagates.
    The GIL is released while frames are decoded and tracked."""
    if not HAVE_TRACKER:
        raise RuntimeError("this dqmotion was built without the vision library: no tracker")
    return _core.track(str(input), complexity=int(complexity), hands=bool(hands), models=str(models),
                       fps=float(fps), max_frames=int(max_frames), progress=progress)


def capture(landmarks, mode="hand-spatial", *, hand="right", parts=None, key_positions=False, frame=None,
            calibration=None, fov=None, segment="longest", smooth="off", seed_preset=False, gesture=False,
            threshold=None, hold=None, radius=None, point_threshold=None, angle=None, distance=None,
            hysteresis=None, window=None, min_visibility=None, smooth_mincutoff=None, smooth_beta=None):
    """Poses of a hand, limbs or joints from landmark frames, and their key positions, as
    ``dqmotion capture`` computes them (design §1.2-1.3, §4.7-4.9).

    landmarks: a landmarks dict (:func:`read_landmarks`, :func:`track`) or a JSONL path.
    mode: "hand-planar", "hand-spatial", "joints", "limbs" (spatial) or "joints-planar",
    "limbs-planar". hand: "right" / "left" (hand modes). parts: joints or limbs, a list or a
    comma-separated string of slugs ("right-knee", "spine", "all-joints"); default all of the
    mode's kind. frame: None (spatial capture in the camera frame C, metres, when the landmarks
    carry world landmarks, else W pixels), "camera" or "pixels"; calibration (a file from
    ``dqmotion calibrate``) or fov (degrees) give the camera. segment: which person's segment where
    the tracker switched people: "longest", "first", "all" or a number. smooth: "off", "live",
    "offline" (One Euro filter; smooth_mincutoff, smooth_beta). gesture=True records only between
    the start and stop gestures.

    Key positions (key_positions=True; pauses held ``hold`` seconds, design §4.7): the detector's
    settings ``threshold`` (pose distance), ``radius`` (its R), ``angle`` (degrees), ``distance``,
    ``point_threshold`` (joints), ``hysteresis``, ``window`` (s), ``hold`` (s); None = the defaults of
    the frame (pixels or metres; ``seed_preset=True``: the seed's R 10000, threshold 0.3).
    ``min_visibility``: body landmarks below it mark a frame.

    Returns a dict: ``frame`` ("W" or "C"), ``unit`` ("px" or "m"), ``width``, ``height``,
    ``frames`` (recorded), ``frames_read``, ``camera`` (its description or None), ``note``,
    ``splits``, ``segment``, ``quality`` (lines), ``key_position_options`` (the settings used) and
    ``space``, ``mode`` (its description), ``tracks``: {slug: {"name", "kind", "t" (N,), "frame" (N,), "poses" (N, 8) unit poses,
    "key_t" (K,), "key_frame" (K,), "key_poses" (K, 8), "marked_t", "marked_frame",
    "marked_status" (frames without a pose and why)}}."""
    if isinstance(parts, (list, tuple)):
        parts = ",".join(parts)
    if not isinstance(landmarks, dict):
        landmarks = str(landmarks)
    return _core.capture(landmarks, mode, hand, parts or "", bool(key_positions), frame or "",
                         calibration or "", None if fov is None else float(fov), str(segment), smooth,
                         bool(seed_preset), bool(gesture), threshold, hold, radius, point_threshold, angle,
                         distance, hysteresis, window, min_visibility, smooth_mincutoff, smooth_beta)


def capture_tracks(cap, key_positions=True):
    """A track set (for :func:`write`) of a :func:`capture` result: one track per part (its poses,
    t and frame) and, with key_positions, one per part that has key positions."""
    tracks = []
    kind_of = {"hand": "hand", "joint": "joint", "limb": "limb"}
    for slug, tr in cap["tracks"].items():
        common = {"part": slug, "kind": kind_of[tr["kind"]], "space": cap["space"]}
        tracks.append(dict(common, name=tr["name"], what="captured", t=tr["t"], frame=tr["frame"], poses=tr["poses"]))
        if key_positions and len(tr["key_poses"]):
            tracks.append(dict(common, name=tr["name"] + " key positions", what="key positions", key_positions=True,
                               t=tr["key_t"], frame=tr["key_frame"], poses=tr["key_poses"]))
    return {"tracks": tracks, "frame": "camera" if cap["frame"] == "C" else "pixels", "width": cap["width"],
            "height": cap["height"], "source": "dqmotion Python capture"}


# --------------------------------------------------------------------------------- file formats
_IO_DOC = """
    Options (keywords, as ``dqmotion export``): format ("auto", "csv", "paper-table", "jsonl",
    "json", "txt", "trc": the input's format, default from the content), width / height (the image
    size for seed .txt and paper tables), space ("spatial" / "planar") and parts (a list of slugs)
    for landmark input, frame / calibration / fov / segment (landmark input, as :func:`capture`),
    columns ("dq", "quat", "euler", "matrix": pose CSV output), units ("m", "mm", "px"), px_per_m
    and axes ("opensim", "W") for TRC, seed_mode ("auto", "planar", "spatial") and angles (the
    .mot/.sto columns; default all)."""


def _io_kwargs(kw):
    if "parts" in kw and isinstance(kw["parts"], str):
        kw["parts"] = [p for p in kw["parts"].split(",") if p]
    return kw


def read(path, **options):
    """Read any input io reads (pose CSV, paper table, seed .txt, OpenSim TRC, session JSON,
    landmark JSONL: captured as ``dqmotion export`` does) into a track set dict::

        {"tracks": [{"name", "part", "kind", "space", "what", "key_positions", "motion",
                     "t" (N,), "u" (N,), "frame" (N,), "poses" (N, 8) NaN rows = gaps,
                     "fps", "source"}, ...],
         "width", "height", "source", "notes", "frame" ("pixels" | "camera"), "unit",
         "camera" (intrinsics dict or None), "body_landmarks" ({"t", "frame", "points" (N, 33, 3)} or None)}
    """
    return _core.read(str(path), **_io_kwargs(options))


def write(path, tracks, **options):
    """Write a track set dict (as :func:`read`, :func:`motion_tracks`, :func:`capture_tracks` give;
    a track needs only "poses") in the format of path's extension: .csv (one file per track:
    OUT-<part>.csv for several), .trc, .mot / .sto (joint angles), .bvh (the body skeleton, from
    body landmarks), .glb / .gltf, .txt (the seed's format), .json (a session). Every file goes
    through a temporary renamed into place. Returns the paths written."""
    return _core.write(str(path), dict(tracks), **_io_kwargs(options))


def convert(input, output, **options):
    """Read ``input`` and write ``output`` (``dqmotion export INPUT -o OUTPUT``); returns the paths
    written. The output may not be the input."""
    return _core.convert(str(input), str(output), **_io_kwargs(options))


read.__doc__ += _IO_DOC
write.__doc__ += _IO_DOC
convert.__doc__ += _IO_DOC


def left_out_by(path, tracks):
    """What :func:`write` (path, tracks) would leave out, one "'name' (why)" per track."""
    return _core.left_out_by(str(path), dict(tracks))


def detect_format(path):
    """The format of a file from its content: "pose CSV", "paper table", "landmark JSONL",
    "session JSON", "seed .txt", "OpenSim TRC", "video", "image", "unknown", ..."""
    return _core.detect_format(str(path))


def read_bvh(path):
    """Read a Biovision .bvh: {"joints": [{"name", "parent", "offset", "channels", "end_site"}],
    "frame_time" (s), "frames" (F, channels)}."""
    return _core.read_bvh(str(path))
