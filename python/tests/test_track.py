# The tracker on Debian's OpenCV sample video (a few frames), against `dqmotion track`.
import os
import pathlib

import numpy as np
import pytest

import dqmotion as dq
from conftest import VTEST

MODELS = pathlib.Path(os.environ.get("DQM_MODEL_DIR") or pathlib.Path.home() / ".cache" / "dqmotion" / "models")
needs_tracker = pytest.mark.skipif(
    not (dq.HAVE_TRACKER and VTEST.exists() and (MODELS / "pose_landmark_full.tflite").exists()),
    reason="needs the vision library, the models (scripts/fetch-models) and opencv-doc's vtest.avi")


@needs_tracker
def test_track_video_with_progress(cli, tmp_path):
    calls = []
    lm = dq.track(VTEST, max_frames=4, progress=lambda done, total: calls.append((done, total)))
    assert calls == [(1, 4), (2, 4), (3, 4), (4, 4)]
    assert lm["pose"].shape == (4, 33, 4) and lm["left_hand"].shape == (4, 21, 3)
    assert lm["source"] == "video"
    np.testing.assert_array_equal(lm["frame"], [0, 1, 2, 3])
    out = tmp_path / "v.jsonl"
    cli("track", VTEST, "--frames", 4, "-o", out)
    theirs = dq.read_landmarks(out)
    for k in ("t", "pose", "left_hand", "right_hand", "pose_world"):
        # the same tracker on the same frames; the file holds shortest round-trip decimals
        np.testing.assert_array_equal(lm[k], theirs[k], err_msg=k)


@needs_tracker
def test_progress_exception_stops_tracking():
    def stop(done, total):
        if done == 2:
            raise KeyboardInterrupt("enough")
    with pytest.raises(KeyboardInterrupt):
        dq.track(VTEST, max_frames=50, progress=stop)


@pytest.mark.skipif(not dq.HAVE_TRACKER, reason="built without the vision library")
def test_track_errors(tmp_path):
    with pytest.raises(dq.FileError):
        dq.track(tmp_path / "missing.mp4")
    junk = tmp_path / "junk.mp4"
    junk.write_bytes(b"not a video at all")
    with pytest.raises(dq.InputError):
        dq.track(junk)
    with pytest.raises(dq.InputError):
        dq.track("0")
    with pytest.raises(dq.InputError):
        dq.track(junk, complexity=5)


@needs_tracker
def test_track_image_and_folder(tmp_path):
    photo = VTEST.parent / "messi5.jpg"
    one = dq.track(photo)
    assert one["source"] == "image" and len(one["t"]) == 1
    assert not np.isnan(one["pose"][0]).any()  # a person fills the photo
    folder = tmp_path / "frames"
    folder.mkdir()
    for k in range(3):
        (folder / f"{k:03d}.jpg").write_bytes(photo.read_bytes())
    (folder / "004.jpg").write_bytes(b"broken")  # an image that cannot be decoded is a missing frame
    calls = []
    many = dq.track(folder, fps=10, progress=lambda d, t: calls.append((d, t)))
    assert many["source"] == "image folder"
    np.testing.assert_allclose(many["t"], [0, 0.1, 0.2], atol=1e-12)
    assert calls[-1][0] == 3 and len(many["missing"]) == 1
