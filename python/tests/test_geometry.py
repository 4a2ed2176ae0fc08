# Geometry bindings: conversions against independent NumPy formulas, round trips, shapes, errors.
import numpy as np
import pytest

import dqmotion as dq

RNG = np.random.default_rng(16)


def hamilton(a, b):
    # (v1, s1)(v2, s2) = (s1 v2 + s2 v1 + v1 x v2, s1 s2 - v1.v2) (math (2.3)), scalar last
    v1, s1, v2, s2 = a[..., :3], a[..., 3:], b[..., :3], b[..., 3:]
    return np.concatenate([s1 * v2 + s2 * v1 + np.cross(v1, v2), s1 * s2 - np.sum(v1 * v2, -1, keepdims=True)], -1)


def random_rotations(n):
    q = RNG.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def rot_x(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def rot_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def rot_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def test_known_rotation():
    q = dq.quat_from_axis_angle([0, 0, 2], np.pi / 2)  # the axis is normalised
    assert q.shape == (4,)
    np.testing.assert_allclose(q, [0, 0, np.sqrt(0.5), np.sqrt(0.5)], atol=1e-15)
    np.testing.assert_allclose(dq.quat_to_matrix(q), [[0, -1, 0], [1, 0, 0], [0, 0, 1]], atol=1e-15)
    axis, angle = dq.quat_to_axis_angle(q)
    np.testing.assert_allclose(axis, [0, 0, 1], atol=1e-15)
    assert abs(angle - np.pi / 2) < 1e-15


def test_matrix_round_trip_and_rotation_of_vectors():
    q = random_rotations(50)
    R = dq.quat_to_matrix(q)
    assert R.shape == (50, 3, 3)
    # R v equals q v q* (Hamilton products in NumPy), to a few ulps of |v|
    v = RNG.normal(size=(50, 3))
    qv = hamilton(hamilton(q, np.concatenate([v, np.zeros((50, 1))], 1)), q * [-1, -1, -1, 1])
    np.testing.assert_allclose(np.einsum("nij,nj->ni", R, v), qv[:, :3], atol=1e-14 * 8)
    back = dq.quat_from_matrix(R)
    assert np.all(back[:, 3] >= 0)
    np.testing.assert_allclose(back * np.sign(np.sum(back * q, 1))[:, None], q, atol=1e-14)
    # scale does not matter (homogeneous quaternions)
    np.testing.assert_allclose(dq.quat_to_matrix(3.5 * q), R, atol=1e-14)


def test_euler_is_rz_ry_rx():
    e = RNG.uniform(-1.4, 1.4, size=(20, 3))
    R = dq.euler_to_matrix(e)
    for k in range(20):
        np.testing.assert_allclose(R[k], rot_z(e[k, 2]) @ rot_y(e[k, 1]) @ rot_x(e[k, 0]), atol=1e-14)
    np.testing.assert_allclose(dq.matrix_to_euler(R), e, atol=1e-12)


def test_dual_quaternion_conversions():
    q = random_rotations(30)
    d = RNG.normal(scale=100, size=(30, 3))
    poses = dq.dq_from_quat_translation(q, d)
    # Q0 = 1/2 d Q (math (2.7)), computed independently
    np.testing.assert_allclose(poses[:, 4:], 0.5 * hamilton(np.concatenate([d, np.zeros((30, 1))], 1), q), atol=1e-12)
    np.testing.assert_allclose(dq.dq_translation(poses), d, atol=1e-12)
    M = dq.dq_to_matrix(poses)
    np.testing.assert_allclose(M[:, :3, :3], dq.quat_to_matrix(q), atol=1e-14)
    np.testing.assert_allclose(M[:, :3, 3], d, atol=1e-12)
    np.testing.assert_allclose(M[:, 3], np.tile([0, 0, 0, 1], (30, 1)))
    back = dq.dq_from_matrix(M)
    assert max(np.max(np.abs(dq.dq_to_matrix(back) - M)), 0) < 1e-12
    # Euler + translation, rotation part, normalisation of a scaled pose
    e = dq.matrix_to_euler(M[:, :3, :3])
    np.testing.assert_allclose(dq.dq_to_matrix(dq.dq_from_euler_translation(e, d)), M, atol=1e-11)
    np.testing.assert_allclose(np.abs(np.sum(dq.dq_rotation(poses) * q, 1)), 1, atol=1e-14)
    n = dq.dq_normalize(-2.5 * poses)
    np.testing.assert_allclose(np.linalg.norm(n[:, :4], axis=1), 1, atol=1e-15)
    np.testing.assert_allclose(np.sum(n[:, :4] * n[:, 4:], 1), 0, atol=1e-12)


def test_multiply_is_composition():
    a = dq.dq_from_quat_translation(random_rotations(10), RNG.normal(size=(10, 3)))
    b = dq.dq_from_quat_translation(random_rotations(10), RNG.normal(size=(10, 3)))
    ab = dq.dq_multiply(a, b)
    np.testing.assert_allclose(dq.dq_to_matrix(ab), dq.dq_to_matrix(a) @ dq.dq_to_matrix(b), atol=1e-12)
    # broadcasting: one pose times many
    np.testing.assert_allclose(dq.dq_multiply(a[0], b), dq.dq_multiply(np.tile(a[0], (10, 1)), b))


def test_pose_distance_against_seed_formula():
    R = 100.0
    a = dq.dq_from_quat_translation(random_rotations(8), RNG.normal(scale=50, size=(8, 3)))
    b = dq.dq_from_quat_translation(random_rotations(8), RNG.normal(scale=50, size=(8, 3)))

    def gh(p):  # math (3.4)-(3.6): D = (d, 2R) / sqrt(4R^2 + |d|^2), G = D Q, H = D* Q
        d = dq.dq_translation(p)
        q = dq.dq_rotation(p)
        D = np.concatenate([d, np.full((len(d), 1), 2 * R)], 1) / np.sqrt(4 * R * R + np.sum(d * d, 1))[:, None]
        return hamilton(D, q), hamilton(D * [-1, -1, -1, 1], q)

    (g1, h1), (g2, h2) = gh(a), gh(b)
    plus = np.sqrt(np.sum((g1 - g2) ** 2, 1) + np.sum((h1 - h2) ** 2, 1))
    minus = np.sqrt(np.sum((g1 + g2) ** 2, 1) + np.sum((h1 + h2) ** 2, 1))
    np.testing.assert_allclose(dq.pose_distance(a, b, R), np.minimum(plus, minus), atol=1e-13)
    np.testing.assert_allclose(dq.pose_distance(a, -3 * a, R), 0, atol=1e-7)
    np.testing.assert_allclose(dq.pose_distance(a, b), dq.pose_distance(b, a), atol=1e-15)


def test_leading_dimensions_and_align_signs():
    q = random_rotations(6).reshape(2, 3, 4)
    assert dq.quat_to_matrix(q).shape == (2, 3, 3, 3)
    assert dq.quat_from_axis_angle([1, 0, 0], [0.1, 0.2, 0.3]).shape == (3, 4)
    p = dq.dq_from_quat_translation(random_rotations(5), np.zeros(3))
    p[1::2] *= -1
    a = dq.align_signs(p)
    assert np.all(np.sum(a[1:, :4] * a[:-1, :4], 1) >= 0)
    np.testing.assert_allclose(np.abs(a), np.abs(p))


@pytest.mark.parametrize("call", [
    lambda: dq.quat_to_matrix(np.zeros((3, 5))),            # wrong shape
    lambda: dq.dq_to_matrix([1, 0, 0]),                     # wrong shape
    lambda: dq.dq_to_matrix([np.nan, 0, 0, 1, 0, 0, 0, 0]),  # NaN pose
    lambda: dq.dq_normalize(np.zeros(8)),                   # |Q| = 0: degenerate
    lambda: dq.quat_to_axis_angle([0, 0, 0, 0]),
    lambda: dq.quat_from_matrix(np.ones((3, 3))),           # not a rotation
    lambda: dq.dq_from_matrix(np.ones((4, 4))),
    lambda: dq.quat_from_axis_angle([0, 0, 0], 1.0),        # zero axis, non-zero angle
    lambda: dq.pose_distance(np.zeros((2, 8)) + [0, 0, 0, 1, 0, 0, 0, 0], np.zeros((3, 8))),  # rows
    lambda: dq.pose_distance([0, 0, 0, 1, 0, 0, 0, 0], [0, 0, 0, 1, 0, 0, 0, 0], radius=0),
    lambda: dq.quat_to_matrix("not numbers"),
])
def test_bad_input_is_input_error(call):
    with pytest.raises(dq.InputError) as e:
        call()
    assert isinstance(e.value, ValueError)
    assert str(e.value)  # carries the C++ message


def test_every_public_name_is_documented():
    for name in dq.__all__:
        obj = getattr(dq, name)
        if callable(obj):
            assert obj.__doc__ and len(obj.__doc__) > 20, name
