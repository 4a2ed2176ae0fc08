# File formats: read / write / convert every format io supports, against `dqmotion export`.
import json

import numpy as np
import pytest

import dqmotion as dq
from conftest import ARM_RAISE, TABLES, same_poses


@pytest.fixture(scope="module")
def table():
    return dq.read(TABLES / "table_3_2_spatial.csv")


def test_paper_table_reads_as_key_positions(table):
    (tr,) = table["tracks"]
    assert tr["poses"].shape[1] == 8 and tr["key_positions"]
    assert dq.detect_format(TABLES / "table_3_2_spatial.csv") == "paper table"


@pytest.mark.parametrize("ext", [".csv", ".json", ".txt"])
def test_round_trip_keeps_the_poses(table, tmp_path, ext):
    out = tmp_path / ("keys" + ext)
    written = dq.write(out, table)
    assert written == [str(out)]
    back = dq.read(out)
    assert same_poses(back["tracks"][0]["poses"], table["tracks"][0]["poses"]) < 1e-9


def test_designed_motion_to_files(table, tmp_path):
    keys = table["tracks"][0]["poses"]
    m = dq.design(keys, "interpolate", param="centripetal")
    s = dq.motion_tracks(m, 31, keys=keys)
    csv = dq.write(tmp_path / "m.csv", s)
    assert len(csv) == 2  # one file per track
    back = dq.read(tmp_path / "m-motion.csv")["tracks"][0]
    assert same_poses(back["poses"], m.sample(31, normalized=True)) < 1e-12
    np.testing.assert_allclose(back["u"], dq.sample_parameters(31), atol=1e-15)
    glb = tmp_path / "m.glb"
    dq.write(glb, s)
    assert glb.read_bytes()[:4] == b"glTF"


def test_landmarks_to_every_output(tmp_path, cli):
    s = dq.read(ARM_RAISE)
    assert s["body_landmarks"]["points"].shape[1:] == (33, 3)
    assert s["frame"] == "camera" and s["unit"] == "m"
    (tmp_path / "ours").mkdir()
    (tmp_path / "cli").mkdir()
    for ext in (".trc", ".mot", ".bvh", ".glb", ".json"):
        ours = tmp_path / "ours" / ("body" + ext)  # one name: a TRC's header names its file
        assert dq.convert(ARM_RAISE, ours) == [str(ours)]
        theirs = tmp_path / "cli" / ("body" + ext)
        cli("export", ARM_RAISE, "-o", theirs)
        if ext in (".trc", ".mot", ".bvh"):  # text: the same file, byte for byte
            assert ours.read_text() == theirs.read_text(), ext
    b = dq.read_bvh(tmp_path / "ours" / "body.bvh")
    assert b["frames"].shape[1] == sum(len(j["channels"]) for j in b["joints"])
    session = json.loads((tmp_path / "ours" / "body.json").read_text())
    assert session["schema"] == "dqmotion-session"


def test_export_matches_the_cli_for_tables(tmp_path, cli):
    for name in ("table_3_1_planar.csv", "table_4_2_spine.csv"):
        cli("export", TABLES / name, "-o", tmp_path / "cli.txt")
        dq.convert(TABLES / name, tmp_path / "ours.txt")
        assert (tmp_path / "ours.txt").read_text() == (tmp_path / "cli.txt").read_text()


def test_track_set_from_arrays(tmp_path):
    poses = dq.dq_from_quat_translation([0, 0, 0, 1], [[1.0, 2, 3], [4, 5, 6], [7, 8, 9]])
    poses[1] = np.nan  # a gap
    s = {"tracks": [{"name": "right knee", "part": "right-knee", "kind": "joint", "poses": poses,
                     "t": [0, 0.1, 0.2]}], "frame": "pixels"}
    dq.write(tmp_path / "j.csv", s)
    back = dq.read(tmp_path / "j.csv")["tracks"][0]
    assert np.isnan(back["poses"][1]).all()
    np.testing.assert_allclose(back["poses"][[0, 2]], poses[[0, 2]], atol=1e-12)
    assert dq.left_out_by(tmp_path / "j.trc", s) == []
    two = dict(s, tracks=s["tracks"] + [{"name": "right upper arm", "kind": "limb", "poses": poses}])
    assert any("right upper arm" in w for w in dq.left_out_by(tmp_path / "j.trc", two))  # no limbs in a TRC
    dq.write(tmp_path / "j.trc", s)
    assert dq.detect_format(tmp_path / "j.trc") == "OpenSim TRC"


def test_io_errors(tmp_path, table):
    with pytest.raises(dq.FileError) as e:
        dq.read(tmp_path / "missing.csv")
    assert isinstance(e.value, OSError) and "missing.csv" in str(e.value)
    bad = tmp_path / "bad.csv"
    bad.write_text("q1,q2,q3,q4,q0_1,q0_2,q0_3,q0_4\n0,0,0,1,0,0,0,0\n0,0,zero,1,0,0,0,0\n")
    with pytest.raises(dq.ParseError) as e:
        dq.read(bad)
    assert e.value.line == 3 and "bad.csv" in e.value.file
    with pytest.raises(dq.InputError):
        dq.write(tmp_path / "x.csv", {"tracks": [{"poses": np.ones((2, 7))}]})
    with pytest.raises(dq.InputError):
        dq.write(tmp_path / "x.csv", {"tracks": [{"poses": [[np.nan, 0, 0, 1, 0, 0, 0, 0]]}]})
    with pytest.raises(dq.InputError):
        dq.write(tmp_path / "x.unknown", table)
    with pytest.raises(dq.InputError):
        dq.read(TABLES / "table_3_2_spatial.csv", columns="polar")
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(dq.FileError):
        dq.write(blocker / "x.csv", table)
    with pytest.raises(dq.InputError):
        dq.convert(bad, bad)


def test_track_parts_are_body_parts(tmp_path):
    poses = dq.dq_from_quat_translation([0, 0, 0, 1], [[1.0, 2, 3], [4, 5, 6]])
    ok = {"tracks": [{"name": "knee", "part": "Left Knee", "kind": "joint", "poses": poses}]}
    dq.write(tmp_path / "k.csv", ok)
    back = dq.read(tmp_path / "k.csv")["tracks"][0]
    assert back["part"] == "left-knee" and back["kind"] == "joint" and back["space"] == "spatial"
    for part, kind in (("left tail", "joint"), ("right-hand", "joint"), ("spine", "hand")):
        bad = {"tracks": [{"name": "x", "part": part, "kind": kind, "poses": poses}]}
        with pytest.raises(dq.InputError) as e:
            dq.write(tmp_path / "x.csv", bad)
        assert part in str(e.value)
    with pytest.raises(dq.InputError):
        dq.write(tmp_path / "x.csv", ok, space="flat")
