"""With a calibration file, IK solutions are refined so the calibrated model reaches the pose."""
import numpy as np
import pytest

from vcpp.errors import InputFileError
from vcpp_algorithms.kinematics import CalibratedKinematics
from vcpp_arm.ik import ArmIK
from vcpp_arm.robot import DEFAULT_URDF, homogeneous, load_arm


@pytest.fixture(scope="module")
def calibration(tmp_path_factory):
    nominal = CalibratedKinematics.from_urdf(DEFAULT_URDF, "tool0")
    rng = np.random.default_rng(4)
    params = nominal.frame_params + rng.normal(0.0, [0.002] * 3 + [0.002] * 3, nominal.frame_params.shape)
    path = tmp_path_factory.mktemp("cal") / "irb4600.json"
    return nominal.with_frame_params(params).save(path)


def test_refined_solutions_reach_the_pose_on_the_calibrated_model(calibration):
    arm = load_arm(tool=homogeneous(np.eye(3), [0.0, 0.0, 0.26]))
    nominal, calibrated = ArmIK(arm), ArmIK(arm, calibration=calibration)
    target = arm.sensor_pose(np.array([0.2, 0.4, -0.3, 0.5, 0.9, -0.4]))
    rng = np.random.default_rng(0)
    q_nom = nominal.solve_sensor(target, rng)
    q_cal = calibrated.solve_sensor(target, rng)
    assert len(q_cal) == len(q_nom) >= 4
    model = CalibratedKinematics.load(calibration)
    for q in q_cal:
        reached = model.pose(q) @ arm.tool
        assert np.abs(reached - target).max() < 1e-8
    # the nominal answers miss on the calibrated model by millimetres, the refined ones do not
    miss = max(np.linalg.norm((model.pose(q) @ arm.tool)[:3, 3] - target[:3, 3]) for q in q_nom)
    assert miss > 1e-3
    assert np.abs(q_cal - q_nom).max() < 0.05  # small corrections of the same branches


def test_calibration_for_another_arm_is_refused(tmp_path):
    other = CalibratedKinematics.from_urdf(DEFAULT_URDF, "link_6")
    path = other.save(tmp_path / "wrong_frame.json")
    with pytest.raises(InputFileError, match="flange frame"):
        ArmIK(load_arm(), calibration=path)
