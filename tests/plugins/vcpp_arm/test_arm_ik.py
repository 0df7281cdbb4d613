"""IK: every analytic branch reproduces the pose; branch counts on known poses; numeric IK for other arms."""
from pathlib import Path

import numpy as np
import pytest

from vcpp_arm import ik_analytic
from vcpp_arm.ik import ArmIK
from vcpp_arm.robot import DEFAULT_URDF, homogeneous, load_arm


@pytest.fixture(scope="module")
def arm():
    return load_arm(tool=homogeneous(np.eye(3), [0.0, 0.0, 0.26]))


def test_irb4600_is_recognised_as_ortho_parallel(arm):
    geo = ik_analytic.extract_geometry(arm.model, arm.flange_id, arm.n_arm)
    assert geo is not None
    # wrist centre of the datasheet geometry at q = 0: x = 0.175 + 0.960, z = 0.495 + 0.900 + 0.175
    assert np.allclose(geo.wrist_m, [1.135, 0.0, 1.57], atol=1e-9)


def test_every_branch_reaches_the_pose_and_the_source_is_among_them(arm):
    ik = ArmIK(arm)
    rng = np.random.default_rng(3)
    worst, counts = 0.0, []
    for _ in range(150):
        q = rng.uniform(arm.lower_rad, arm.upper_rad)
        target = arm.flange_pose(q)
        raw = ik_analytic.solve(ik.geometry, target)
        counts.append(len(raw))
        worst = max(worst, max(np.abs(arm.flange_pose(s) - target).max() for s in raw))
        wrapped = np.abs(np.mod(raw - q + np.pi, 2 * np.pi) - np.pi).max(axis=1)
        assert wrapped.min() < 1e-6  # the configuration we started from is one of the branches
    assert worst < 1e-6
    assert set(counts) <= {4, 8} and counts.count(8) > 100


def test_branch_counts_on_known_poses(arm):
    ik = ArmIK(arm)
    # a generic pose close to the base: both shoulder sides x elbow up/down x wrist flip = 8
    near = arm.flange_pose(np.array([0.3, 0.2, -0.3, 0.4, 0.8, 0.1]))
    assert len(ik_analytic.solve(ik.geometry, near)) == 8
    # far in front (1.9 m): reaching backwards over the shoulder is impossible -> 4 branches
    far = homogeneous(np.diag([1.0, -1.0, -1.0]) @ np.eye(3), [1.9, 0.0, 1.0])
    assert len(ik_analytic.solve(ik.geometry, far)) == 4
    # out of reach -> none
    assert len(ik_analytic.solve(ik.geometry, homogeneous(np.eye(3), [4.0, 0.0, 1.0]))) == 0
    # looking straight down 1.24 m in front: joint limits keep 2 of the 4 reachable branches, each
    # with 2 (joint 4 at +-180 deg) or 3 (at 0, +-360) turns of joint 4 x 2 of joint 6: 12 vectors
    down = homogeneous(np.diag([1.0, -1.0, -1.0]), [1.24, 0.0, 1.63])
    sols = ik.solve_flange(down, np.random.default_rng(0))
    assert len(sols) == 12
    assert sorted(set(np.degrees(sols[:, 4]).round(1))) == [-103.0, 103.0]


def test_wrist_singularity_still_solves(arm):
    ik = ArmIK(arm)
    q = np.array([0.2, 0.3, -0.2, 0.0, 0.0, 0.0])  # joint 5 = 0: axes 4 and 6 align
    target = arm.flange_pose(q)
    sols = ik.solve_flange(target, np.random.default_rng(0))
    assert len(sols) >= 1
    assert max(np.abs(arm.flange_pose(s) - target).max() for s in sols) < 1e-6


def test_solutions_respect_joint_limits(arm):
    ik = ArmIK(arm)
    rng = np.random.default_rng(5)
    for _ in range(50):
        target = arm.flange_pose(rng.uniform(arm.lower_rad, arm.upper_rad))
        for s in ik.solve_flange(target, rng):
            assert np.all(s >= arm.lower_rad - 1e-12) and np.all(s <= arm.upper_rad + 1e-12)


def test_sensor_pose_goes_through_the_tool_transform(arm):
    ik = ArmIK(arm)
    q = np.array([0.1, 0.4, -0.5, 0.3, 1.0, -0.2])
    sensor = arm.sensor_pose(q)
    assert np.allclose(sensor[:3, 3], arm.flange_pose(q)[:3, 3] + 0.26 * arm.flange_pose(q)[:3, 2])
    sols = ik.solve_sensor(sensor, np.random.default_rng(0))
    assert max(np.abs(arm.sensor_pose(s) - sensor).max() for s in sols) < 1e-6


def test_other_arms_fall_back_to_numeric_ik(tmp_path):
    # move joint 6 sideways: the wrist is no longer spherical, so no closed form applies
    text = Path(DEFAULT_URDF).read_text().replace('<origin xyz="0.135 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>',
                                                    '<origin xyz="0.135 0.04 0" rpy="0 0 0"/><axis xyz="1 0 0"/>')
    path = tmp_path / "offset_wrist.urdf"
    path.write_text(text)
    arm = load_arm(path)
    ik = ArmIK(arm, restarts=12)
    assert not ik.analytic
    rng = np.random.default_rng(2)
    q = np.array([0.2, 0.3, -0.4, 0.5, 0.9, -0.3])
    target = arm.flange_pose(q)
    sols = ik.solve_flange(target, rng)
    assert len(sols) >= 2  # random restarts find several branches
    assert max(np.abs(arm.flange_pose(s) - target).max() for s in sols) < 1e-6
    assert len({tuple(np.round(s, 3)) for s in sols}) == len(sols)


def test_numeric_ik_agrees_with_analytic_on_the_irb4600(arm):
    analytic, numeric = ArmIK(arm), ArmIK(arm, force_numeric=True, restarts=40)
    target = arm.flange_pose(np.array([0.3, 0.2, -0.3, 0.4, 0.8, 0.1]))
    rng = np.random.default_rng(0)
    a = analytic.solve_flange(target, rng)
    n = numeric.solve_flange(target, rng)
    assert len(n) >= 2
    # every numeric solution is an analytic branch up to whole turns of joints 4 and 6
    for s in n:
        d = np.abs(np.mod(a - s + np.pi, 2 * np.pi) - np.pi).max(axis=1)
        assert d.min() < 1e-5


def test_every_joint_vector_within_limits_equals_brute_force_numeric_ik(arm):
    """All turns of joints 4 and 6 (+-400 deg) are solutions: the analytic set (branches x turns)
    equals what damped least squares finds from many uniform seeds, vector for vector."""
    ik = ArmIK(arm)
    rng = np.random.default_rng(11)
    from vcpp_arm import ik_numeric

    for _ in range(3):
        q = rng.uniform(arm.lower_rad, arm.upper_rad)
        target = arm.flange_pose(q)
        sols = ik.solve_flange(target, rng)
        brute = ik_numeric.solve_restarts(arm.flange_pose, target, ik.lower, ik.upper, rng,
                                          restarts=1500, jacobian=ik._jacobian)
        assert len(sols) > 8  # more than the 8 branches: the other turns are offered
        assert len(brute) == len(sols)
        for s in brute:
            assert np.min(np.max(np.abs(sols - s), axis=1)) < 1e-5
        assert np.min(np.max(np.abs(sols - q), axis=1)) < 1e-6
