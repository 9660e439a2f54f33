"""The robot: FK against `cgda robot fk` and Pinocchio's golden values,
IK against FK, and the chain's description."""

import numpy as np
import pytest

import cgda
from conftest import REPO, read_csv


def random_configurations(robot, n, seed):
    rng = np.random.default_rng(seed)
    lo, hi = robot.limits[:, 0], robot.limits[:, 1]
    lo, hi = np.where(np.isfinite(lo), lo, -np.pi), np.where(np.isfinite(hi), hi, np.pi)
    return lo + (hi - lo) * rng.random((n, robot.dof))


def write_configurations(path, names, q):
    with open(path, "w") as f:
        f.write(",".join(names) + "\n")
        for row in q:
            f.write(",".join(repr(float(v)) for v in row) + "\n")


def test_teo_describes_its_chain():
    teo = cgda.Robot.teo()
    assert teo.dof == 6 and len(teo.joint_names) == 6
    assert teo.joint_names[0] == "FrontalRightShoulder"
    assert teo.base == "world"
    assert teo.limits.shape == (6, 2)
    assert np.all(teo.limits[:, 0] < teo.limits[:, 1])
    # TEO's URDF: 30 deg/s on every joint.
    np.testing.assert_allclose(teo.velocity_limits, np.full(6, np.radians(30.0)), atol=1e-12)
    np.testing.assert_allclose(teo.tool, (0.0, 0.00892, -0.2672))


def test_fk_matches_the_cli(cli, tmp_path):
    teo = cgda.Robot.teo()
    q = random_configurations(teo, 50, seed=1)
    write_configurations(tmp_path / "q.csv", teo.joint_names, q)
    cli("robot", "fk", "q.csv", "-o", "poses.csv")
    names, poses = read_csv(tmp_path / "poses.csv")
    assert names == ["x", "y", "z", "qx", "qy", "qz", "qw"]
    positions, quaternions = teo.fk(q)
    assert positions.shape == (50, 3) and quaternions.shape == (50, 4)
    np.testing.assert_allclose(positions, poses[:, :3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(quaternions, poses[:, 3:], rtol=0, atol=1e-12)
    # One configuration gives 1-D results, the same row.
    p, r = teo.fk(q[7])
    assert p.shape == (3,) and r.shape == (4,)
    np.testing.assert_array_equal(p, positions[7])
    np.testing.assert_array_equal(r, quaternions[7])


def test_urdf_fk_matches_the_cli_and_pinocchio(cli, tmp_path):
    urdf = REPO / "tests" / "fixtures" / "ur5.urdf"
    ur5 = cgda.Robot.from_urdf(str(urdf), tip="tool0", tool=(0.01, 0.02, 0.03))
    assert ur5.base == "world" and ur5.tip == "tool0" and ur5.dof == 6
    names, golden = read_csv(REPO / "tests" / "fixtures" / "fk_ur5.csv")
    q = golden[:, :6]
    positions, quaternions = ur5.fk(q)
    # Pinocchio, an independent implementation: the library's own tolerance.
    np.testing.assert_allclose(positions, golden[:, 6:9], rtol=0, atol=1e-9)
    sign = np.sign(golden[:, 12:13])
    np.testing.assert_allclose(quaternions, golden[:, 9:13] * sign, rtol=0, atol=1e-9)
    write_configurations(tmp_path / "q.csv", ur5.joint_names, q)
    cli("robot", "fk", "--robot", urdf, "--tip", "tool0", "--tool", "0.01,0.02,0.03", "q.csv", "-o", "poses.csv")
    _, poses = read_csv(tmp_path / "poses.csv")
    np.testing.assert_allclose(positions, poses[:, :3], rtol=0, atol=1e-12)
    np.testing.assert_allclose(quaternions, poses[:, 3:], rtol=0, atol=1e-12)


def test_ik_reaches_points_fk_gives():
    teo = cgda.Robot.teo()
    for q in random_configurations(teo, 5, seed=2):
        target, _ = teo.fk(q)
        solution, error = teo.ik(target)
        assert error < 1e-5
        reached, _ = teo.fk(solution)
        assert np.linalg.norm(reached - target) == pytest.approx(error, abs=1e-15)
        assert np.all(solution >= teo.limits[:, 0]) and np.all(solution <= teo.limits[:, 1])


def test_ik_moves_only_free_joints():
    teo = cgda.Robot.teo()
    seed = np.zeros(6)
    target, _ = teo.fk(np.array([0.3, -0.4, 0.2, -0.5, 0.0, 0.0]))
    free = [True, True, True, True, False, False]
    q, error = teo.ik(target, seed=seed, free=free)
    assert q[4] == 0.0 and q[5] == 0.0
    assert error < 1e-5


def test_robot_errors_carry_the_library_message(tmp_path):
    teo = cgda.Robot.teo()
    with pytest.raises(cgda.CgdaError, match=r"expected \(n, 6\) or \(6,\)"):
        teo.fk(np.zeros((2, 5)))
    with pytest.raises(cgda.CgdaError, match="not a finite joint value"):
        teo.fk([0.0, np.nan, 0, 0, 0, 0])
    with pytest.raises(cgda.CgdaError, match="seed: 3 values for 6 joints"):
        teo.ik([0.3, -0.3, 0.6], seed=[0.0, 0.0, 0.0])
    with pytest.raises(cgda.CgdaError, match="free: 2 flags"):
        teo.ik([0.3, -0.3, 0.6], free=[True, False])
    missing = tmp_path / "missing.urdf"
    with pytest.raises(cgda.CgdaError, match="missing.urdf"):
        cgda.Robot.from_urdf(str(missing))
    with pytest.raises(cgda.CgdaError, match="no_such_link"):
        cgda.Robot.from_urdf(str(REPO / "tests" / "fixtures" / "ur5.urdf"), tip="no_such_link")
    with pytest.raises(cgda.CgdaError, match="teo"):
        cgda.Robot.preset("nao")
