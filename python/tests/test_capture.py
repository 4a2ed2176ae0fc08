# Landmarks as arrays and the capture engine, against the CLI's `dqmotion capture` on
# data/landmarks/arm_raise.jsonl.
import numpy as np
import pytest

import dqmotion as dq
from conftest import ARM_RAISE, same_poses


@pytest.fixture(scope="module")
def landmarks():
    return dq.read_landmarks(ARM_RAISE)


def test_landmark_arrays(landmarks, tmp_path):
    n = len(landmarks["t"])
    assert n == sum(1 for line in open(ARM_RAISE) if line.strip())
    assert landmarks["pose"].shape == (n, 33, 4)
    assert landmarks["right_hand"].shape == (n, 21, 3)
    assert landmarks["pose_world"].shape == (n, 33, 3)
    assert np.all(np.diff(landmarks["t"]) > 0)
    assert set(landmarks["width"]) == {640} and set(landmarks["height"]) == {480}
    # round trip through a file: the same numbers, absent parts still absent (NaN)
    out = tmp_path / "copy.jsonl"
    dq.write_landmarks(out, landmarks)
    back = dq.read_landmarks(out)
    for k in ("t", "frame", "pose", "left_hand", "right_hand", "pose_world", "left_hand_world", "right_hand_world"):
        np.testing.assert_array_equal(back[k], landmarks[k], err_msg=k)


@pytest.mark.parametrize("frame, smooth", [("camera", "off"), ("pixels", "off"), ("camera", "offline"),
                                           ("pixels", "live")])
def test_capture_matches_the_cli(cli, tmp_path, landmarks, frame, smooth):
    keys_csv, poses_csv = tmp_path / "keys.csv", tmp_path / "poses.csv"
    cli("capture", ARM_RAISE, "--mode", "limbs", "--parts", "right-upper-arm", "--key-positions",
        "--frame", frame, "--smooth", smooth, "--poses", poses_csv, "-o", keys_csv)
    cap = dq.capture(landmarks, "limbs", parts=["right-upper-arm"], key_positions=True, frame=frame,
                     smooth=smooth)
    assert cap["frame"] == ("C" if frame == "camera" else "W")
    tr = cap["tracks"]["right-upper-arm"]
    poses = dq.read(poses_csv)["tracks"][0]
    present = ~np.isnan(poses["poses"][:, 0])
    assert same_poses(poses["poses"][present], tr["poses"]) < 1e-12
    np.testing.assert_allclose(poses["t"][present], tr["t"], atol=1e-15)
    keys = dq.read(keys_csv)["tracks"][0]
    assert len(keys["poses"]) == len(tr["key_poses"])
    assert same_poses(keys["poses"], tr["key_poses"]) < 1e-12
    # the same from the path as from the arrays
    again = dq.capture(str(ARM_RAISE), "limbs", parts="right-upper-arm", key_positions=True, frame=frame,
                       smooth=smooth)
    np.testing.assert_array_equal(again["tracks"]["right-upper-arm"]["poses"], tr["poses"])


def test_capture_modes_and_detector_settings(landmarks):
    hand = dq.capture(landmarks, "hand-planar", hand="right")
    assert list(hand["tracks"]) == ["right-hand"] and hand["frame"] == "W"
    joints = dq.capture(landmarks, "joints", parts="right-elbow,right-wrist", frame="pixels")
    assert list(joints["tracks"]) == ["right-elbow", "right-wrist"]
    # a detector that needs a pause longer than the recording finds no key position
    t = landmarks["t"]
    none = dq.capture(landmarks, "limbs", parts="right-upper-arm", key_positions=True,
                      hold=float(t[-1] - t[0]) + 1.0)
    assert len(none["tracks"]["right-upper-arm"]["key_poses"]) == 0
    assert none["key_position_options"]["hold"] == pytest.approx(float(t[-1] - t[0]) + 1.0)
    # capture_tracks -> a track set write() takes
    s = dq.capture_tracks(joints)
    assert [x["name"] for x in s["tracks"]] == ["right elbow", "right wrist"]


def test_capture_errors(landmarks, tmp_path):
    with pytest.raises(dq.InputError, match="mode"):
        dq.capture(landmarks, "elbows")
    with pytest.raises(dq.InputError):
        dq.capture(landmarks, "limbs", parts="right-nose")
    with pytest.raises(dq.InputError, match="hold"):
        dq.capture(landmarks, "limbs", key_positions=True, hold=-1)
    bad = dict(landmarks, pose=landmarks["pose"][:, :30])
    with pytest.raises(dq.InputError, match="shape"):
        dq.capture(bad, "limbs")
    partly = dict(landmarks, pose=landmarks["pose"].copy())
    partly["pose"][3, 5, 0] = np.nan
    with pytest.raises(dq.InputError, match="partly NaN"):
        dq.capture(partly, "limbs")
    with pytest.raises(dq.FileError) as e:
        dq.capture(tmp_path / "missing.jsonl", "limbs")
    assert isinstance(e.value, OSError)
    broken = tmp_path / "broken.jsonl"
    broken.write_text(open(ARM_RAISE).readline() + '{"t": 1, "frame": 1, "pose": [[0.5, 0.5]]}\n')
    with pytest.raises(dq.ParseError) as e:
        dq.read_landmarks(broken)
    assert e.value.line == 2 and isinstance(e.value, ValueError)
