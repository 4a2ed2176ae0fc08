# Motion design bindings: every method against known values and the CLI's `dqmotion design`.
import numpy as np
import pytest

import dqmotion as dq
from conftest import TABLES, same_poses

METHODS = ["screw", "bezier", "bspline", "interpolate", "fit"]


def keys_of(table):
    s = dq.read(TABLES / table)
    assert len(s["tracks"]) == 1
    return s["tracks"][0]["poses"]


@pytest.fixture(scope="module")
def spatial():
    return keys_of("table_3_2_spatial.csv")


def test_screw_passes_keys_and_blends_linearly(spatial):
    m = dq.design(spatial, "screw")
    n = len(spatial)
    u = np.arange(n) / (n - 1)
    np.testing.assert_allclose(m.key_parameters, u, atol=1e-15)
    k = dq.align_signs(spatial)
    np.testing.assert_allclose(m.evaluate(u), k, atol=1e-12)
    # math (2.14): halfway between keys 0 and 1 is their mean
    np.testing.assert_allclose(m.evaluate(0.5 / (n - 1)), 0.5 * (k[0] + k[1]), atol=1e-12)
    assert m.degree == 1


def test_bezier_and_bspline_end_at_the_keys(spatial):
    k = dq.align_signs(spatial)
    for method in ("bezier", "bspline"):
        m = dq.design(spatial, method)
        s = m.sample(11)
        assert s.shape == (11, 8)
        np.testing.assert_allclose(s[0], k[0], atol=1e-12)
        np.testing.assert_allclose(s[-1], k[-1], atol=1e-12)
    assert dq.design(spatial, "bezier").degree == len(spatial) - 1
    # two keys: the Bézier is the screw segment
    two = spatial[:2]
    u = np.linspace(0, 1, 7)
    np.testing.assert_allclose(dq.design(two, "bezier").evaluate(u), dq.design(two, "screw").evaluate(u), atol=1e-12)


@pytest.mark.parametrize("param", ["uniform", "chord", "centripetal"])
def test_interpolation_passes_through_every_key(spatial, param):
    m = dq.design(spatial, "interpolate", 3, param)
    at = m.evaluate(m.key_parameters, normalized=True)
    assert np.max(dq.pose_distance(at, spatial)) < 1e-9
    assert m.info["parametrization"] == param
    assert len(m.knots) == len(spatial) + 4


def test_fit_info_and_times(spatial):
    m = dq.design(spatial, "fit", 2, fit_controls=3)
    assert m.info["method"] == "fit" and m.info["controls"] <= len(spatial)
    assert m.control_points.shape[1] == 8
    assert np.isfinite(m.info["fit_max_error"])
    t = np.arange(len(spatial)) * 0.5 + 1.0
    timed = dq.design(spatial, "interpolate", times=t)
    np.testing.assert_allclose(timed.t_of_u(timed.key_parameters), t, atol=1e-12)
    np.testing.assert_allclose(timed.u_of_t(t), timed.key_parameters, atol=1e-12)
    assert dq.motion_tracks(timed, 5)["tracks"][0]["t"].shape == (5,)


@pytest.mark.parametrize("table", ["table_3_1_planar.csv", "table_3_2_spatial.csv", "table_4_1_femur.csv",
                                   "table_4_2_spine.csv"])
@pytest.mark.parametrize("method", METHODS)
def test_design_matches_the_cli(cli, tmp_path, table, method):
    out = tmp_path / f"{method}.csv"
    args = ["design", TABLES / table, "--method", method, "--samples", 23, "-o", out]
    if method == "fit":
        args += ["--degree", 2, "--fit-controls", 3]
    cli(*args)
    got = dq.read(out)["tracks"][0]
    keys = keys_of(table)
    m = dq.design(keys, method, 2 if method == "fit" else 3, fit_controls=3 if method == "fit" else 0)
    ours = m.sample(23, normalized=True)
    # both sides are the same doubles: the CSV holds shortest round-trip decimals
    assert same_poses(got["poses"], ours) < 1e-12
    np.testing.assert_allclose(got["u"], dq.sample_parameters(23), atol=1e-15)


@pytest.mark.parametrize("call, words", [
    (lambda k: dq.design(k[:2], "bspline", 3), "degree"),
    (lambda k: dq.design(k, "spline"), "spline"),
    (lambda k: dq.design(np.zeros((0, 8))), "key"),
    (lambda k: dq.design(np.vstack([k, np.full(8, np.nan)])), "finite"),
    (lambda k: dq.design(np.vstack([k, np.zeros(8)])), "degenerate"),
    (lambda k: dq.design(k[:, :7]), "shape"),
    (lambda k: dq.design(k).evaluate(1.5), "outside"),
    (lambda k: dq.design(k, "interpolate", times=[0, 1]), "time"),
    (lambda k: dq.design(k).t_of_u(0.5), "without times"),
])
def test_design_errors(spatial, call, words):
    with pytest.raises(dq.InputError) as e:
        call(spatial)
    assert words in str(e.value).lower() or words in str(e.value)


def test_clamp_degree(spatial):
    m = dq.design(spatial[:3], "bspline", 5, clamp_degree=True)
    assert m.degree == 2 and m.info["degree_clamped"]
