"""vcpp_algorithms.kinematics: the POE model equals pinocchio's FK, survives save/load, rejects bad files."""
import json

import numpy as np
import pinocchio as pin
import pytest

from vcpp.errors import InputFileError
from vcpp_algorithms.kinematics import CalibratedKinematics, ResidualGP, exp6, log6
from vcpp_calib.robots import ROBOTS


def test_nominal_poe_equals_pinocchio_fk_and_jacobian(irb4400):
    model, nominal = irb4400
    data = model.createData()
    fid = model.getFrameId("tool0")
    rng = np.random.default_rng(0)
    assert nominal.joint_names == tuple(f"joint_{i}" for i in range(1, 7))
    for _ in range(20):
        q = rng.uniform(-2, 2, 6)
        pin.framesForwardKinematics(model, data, q)
        assert np.abs(nominal.pose(q) - data.oMf[fid].homogeneous).max() < 1e-12
        jac = pin.computeFrameJacobian(model, data, q, fid, pin.WORLD)
        assert np.abs(nominal.jacobian(q) - jac).max() < 1e-12
    # zero pose: lower arm up, upper arm along +x: flange at x = 0.2 + 0.88 + 0.14, z = 0.68 + 0.89 + 0.15
    assert np.allclose(nominal.pose(np.zeros(6))[:3, 3], [1.22, 0.0, 1.72])


def test_chain_of_a_generic_arm_with_a_prismatic_joint(tmp_path):
    urdf = tmp_path / "rpr.urdf"
    urdf.write_text(RPR_URDF)
    model = CalibratedKinematics.from_urdf(urdf, "tip")
    assert model.joint_names == ("a", "slide", "c")
    assert np.allclose(model.joint_twists[1], [0, 0, 1, 0, 0, 0])  # prismatic along z
    pm = pin.buildModelFromUrdf(str(urdf))
    data = pm.createData()
    q = np.array([0.3, 0.25, -0.7])
    assert [pm.names[i] for i in range(1, pm.njoints)] == ["a", "slide", "c", "grip"]
    pin.framesForwardKinematics(pm, data, np.r_[q, 0.03])  # the finger is not on the chain
    assert np.abs(model.pose(q) - data.oMf[pm.getFrameId("tip")].homogeneous).max() < 1e-12


def test_save_load_round_trip_keeps_poses_and_gp(tmp_path, irb4400):
    _, nominal = irb4400
    rng = np.random.default_rng(1)
    k, d = 15, 7
    gp = ResidualGP(uses_payload=True, input_mean=rng.normal(size=d), input_scale=rng.uniform(1, 2, d),
                    train_inputs=rng.normal(size=(k, d)), theta=rng.uniform(0.1, 1, (6, 4)),
                    alpha=rng.normal(size=(k, 6)) * 1e-4, output_mean=rng.normal(size=6) * 1e-4,
                    output_scale=rng.uniform(1e-4, 2e-4, 6), relevance=rng.uniform(0.1, 1, (6, d)))
    model = nominal.with_frame_params(nominal.frame_params + 1e-3).with_residual(gp, method="test")
    path = model.save(tmp_path / "cal.json")
    back = CalibratedKinematics.load(path)
    assert back.joint_names == model.joint_names and back.tool_frame == "tool0"
    assert back.info["method"] == "test"
    q = rng.uniform(-1, 1, (5, 6))
    for qi, m in zip(q, [0, 1, 2.5, 5, 7.5]):
        assert np.array_equal(back.pose(qi, m), model.pose(qi, m))
        assert not np.allclose(back.pose(qi, m), back.poe_pose(qi), atol=1e-9)  # the GP is applied
        # the GP twist premultiplies the POE pose (thesis eq. 6.9)
        g = gp.predict(qi[None], m)[0]
        assert np.allclose(back.pose(qi, m), exp6(g) @ back.poe_pose(qi), atol=1e-15)
    assert np.array_equal(back.poses(q, 2.5), np.stack([model.pose(qi, 2.5) for qi in q]))


def test_exp_log_are_inverse():
    rng = np.random.default_rng(2)
    for _ in range(10):
        twist = rng.normal(size=6)
        assert np.allclose(log6(exp6(twist)), twist) or np.linalg.norm(twist[3:]) > np.pi


@pytest.mark.parametrize("content, message", [
    ("{not json", "not a readable calibration file"),
    ('{"format": "other", "version": 1}', "format"),
    ('{"format": "vcpp-kinematics", "version": 1, "joint_names": ["a"], "tool_frame": "t", '
     '"joint_twists": [[0,0,0,0,0,1]], "frame_params": [[0,0,0,0,0,0]]}', "frame_params"),
])
def test_bad_calibration_files_are_refused_with_the_file_named(tmp_path, content, message):
    path = tmp_path / "bad.json"
    path.write_text(content)
    with pytest.raises(InputFileError, match=message) as err:
        CalibratedKinematics.load(path)
    assert str(path) in str(err.value)


def test_missing_file_and_wrong_joint_count(tmp_path, irb4400):
    with pytest.raises(InputFileError, match="not found"):
        CalibratedKinematics.load(tmp_path / "none.json")
    with pytest.raises(ValueError, match="expected 6 joint values"):
        irb4400[1].pose(np.zeros(5))
    with pytest.raises(InputFileError, match="no frame 'nope'"):
        CalibratedKinematics.from_urdf(ROBOTS["irb4400"], "nope")


def test_file_is_plain_json_with_documented_keys(tmp_path, irb4400):
    data = json.loads(irb4400[1].save(tmp_path / "n.json").read_text())
    assert data["format"] == "vcpp-kinematics" and data["version"] == 1
    assert np.array(data["frame_params"]).shape == (7, 6) and data["residual"] is None


RPR_URDF = """<?xml version="1.0"?>
<robot name="rpr">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tip"/>
  <link name="finger"/>
  <joint name="a" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3"/><axis xyz="0 0 1"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="slide" type="prismatic"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.2 0 0" rpy="0 0.4 0"/><axis xyz="0 0 1"/><limit lower="0" upper="0.5" effort="1" velocity="1"/></joint>
  <joint name="c" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0.1 0.2"/><axis xyz="0 0.6 0.8"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
  <joint name="fix" type="fixed"><parent link="l3"/><child link="tip"/><origin xyz="0.1 0 0.05" rpy="0.1 0.2 0.3"/></joint>
  <joint name="grip" type="prismatic"><parent link="l3"/><child link="finger"/>
    <axis xyz="1 0 0"/><limit lower="0" upper="0.05" effort="1" velocity="1"/></joint>
</robot>
"""
