"""mpcue.Hexapod against an independent numpy computation from the platform file's geometry:
l_i = m0 + t + R r_i - b_i (docs/platform.md, eq. H1), R = Rz(yaw) Ry(pitch) Rx(roll)."""

import tomllib

import numpy as np
import pytest

from binding_support import require_extension

require_extension()
import mpcue  # noqa: E402


def rotation(roll, pitch, yaw):
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    rx = np.array([[1, 0, 0], [0, cr, -sr], [0, sr, cr]])
    ry = np.array([[cp, 0, sp], [0, 1, 0], [-sp, 0, cp]])
    rz = np.array([[cy, -sy, 0], [sy, cy, 0], [0, 0, 1]])
    return rz @ ry @ rx


def numpy_legs(geometry, pose):
    b, u, h, z0 = geometry
    m0 = np.array([0.0, 0.0, z0]) + h
    r = rotation(*pose[3:])
    return np.linalg.norm(m0 + pose[:3] + (r @ (u - h).T).T - b, axis=1)


@pytest.fixture(scope="module")
def hexapod_file(tmp_path_factory):
    """generic-hexapod written as a platform file, read back by both sides."""
    path = tmp_path_factory.mktemp("hexapod") / "hexapod.toml"
    path.write_text(mpcue.platform("generic-hexapod").toml)
    return path


def geometry_of(path):
    hx = tomllib.loads(path.read_text())["hexapod"]
    return (np.array(hx["base_joints"], dtype=float), np.array(hx["platform_joints"], dtype=float),
            np.array(hx["motion_reference_point"], dtype=float), float(hx["neutral_height"]))


def random_poses(n, seed=7):
    rng = np.random.default_rng(seed)
    scale = np.array([0.1, 0.1, 0.08, 0.1, 0.1, 0.15])
    return rng.uniform(-1.0, 1.0, size=(n, 6)) * scale


def test_inverse_kinematics_equals_numpy(hexapod_file):
    geometry = geometry_of(hexapod_file)
    hexapod = mpcue.Hexapod(hexapod_file)
    poses = random_poses(50)
    many = hexapod.leg_lengths(poses)
    assert many.shape == (50, 6)
    for q, legs in zip(poses, many):
        np.testing.assert_allclose(legs, numpy_legs(geometry, q), rtol=0, atol=1e-12)
        np.testing.assert_array_equal(hexapod.leg_lengths(q), legs)
    np.testing.assert_allclose(hexapod.neutral_lengths, numpy_legs(geometry, np.zeros(6)),
                               atol=1e-12)


def test_forward_kinematics_inverts_inverse(hexapod_file):
    hexapod = mpcue.Hexapod(hexapod_file)
    for q in random_poses(30, seed=8):
        f = hexapod.forward(hexapod.leg_lengths(q))
        assert f.converged and f.residual <= 1e-11
        np.testing.assert_allclose(f.pose, q, atol=1e-9)


def test_jacobian_equals_numpy_differences(hexapod_file):
    geometry = geometry_of(hexapod_file)
    hexapod = mpcue.Hexapod(hexapod_file)
    q = random_poses(1, seed=9)[0]
    numeric = np.empty((6, 6))
    for j in range(6):
        dq = np.zeros(6)
        dq[j] = 1e-6
        numeric[:, j] = (numpy_legs(geometry, q + dq) - numpy_legs(geometry, q - dq)) / 2e-6
    np.testing.assert_allclose(hexapod.jacobian(q), numeric, atol=1e-7)


def test_workspace_against_the_strokes(hexapod_file):
    geometry = geometry_of(hexapod_file)
    hexapod = mpcue.Hexapod(hexapod_file)
    strokes = hexapod.strokes
    hx = tomllib.loads(hexapod_file.read_text())["hexapod"]
    assert strokes.shape == (6, 2)
    for q in random_poses(40, seed=10) * 3.0:
        legs = numpy_legs(geometry, q)
        inside = bool(np.all((legs >= strokes[:, 0]) & (legs <= strokes[:, 1])))
        assert hexapod.reachable(q) == inside
    ranges = hexapod.single_axis_ranges()
    assert list(ranges) == list(mpcue.AXES)
    for j, axis in enumerate(mpcue.AXES):
        for end in ranges[axis]:
            q = np.zeros(6)
            q[j] = end
            legs = numpy_legs(geometry, q)
            # At the end of a single-axis range some leg is at the end of its stroke.
            gap = np.minimum(np.abs(legs - strokes[:, 0]), np.abs(legs - strokes[:, 1])).min()
            assert gap < 1e-6, (axis, end, gap)
    assert "actuator" in hx


def test_a_platform_without_a_hexapod_is_refused():
    with pytest.raises(ValueError, match="has no hexapod geometry"):
        mpcue.Hexapod("generic-mid")
    assert set(mpcue.hexapod_presets()) <= set(mpcue.platform_presets())
    assert mpcue.platform("generic-hexapod").has_hexapod
    assert not mpcue.platform("generic-mid").has_hexapod
