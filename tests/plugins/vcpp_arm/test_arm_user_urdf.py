"""A user's URDF next to the mission works (numeric IK when not ortho-parallel); bad files are one-line errors."""
from pathlib import Path

import numpy as np
import pytest

from vcpp.errors import InputFileError, StageError
from vcpp_arm.demo import demo_route
from vcpp_arm.robot import DEFAULT_URDF, load_arm


def test_user_urdf_with_offset_wrist_plans_with_numeric_ik(tmp_path, monkeypatch):
    text = Path(DEFAULT_URDF).read_text().replace('<origin xyz="0.135 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>',
                                                    '<origin xyz="0.135 0.03 0" rpy="0 0 0"/><axis xyz="1 0 0"/>')
    (tmp_path / "my_arm.urdf").write_text(text)
    monkeypatch.chdir(tmp_path)
    platform, scene, cands, route = demo_route({"urdf": "my_arm.urdf", "tool_rpy_deg": [0, -30, 0],
                                                "home_deg": [0, 0, 0, 0, 30, 0], "ik_restarts": 8})
    assert route.platform_json["ik"] == "numeric"
    assert len(cands) >= 2
    setup = platform._setup
    for k, cand in enumerate(route.order):
        pose = setup.sensor_world(route.joint_cycle.trajectory.configurations[k])
        assert np.allclose(pose[:3, 3], cands.positions_m[cand], atol=1e-6)


def test_bad_robot_files_are_named(tmp_path):
    with pytest.raises(InputFileError, match="not found"):
        load_arm(tmp_path / "nope.urdf")
    bad = tmp_path / "bad.urdf"
    bad.write_text("<robot name='x'><link name='a'/>")
    with pytest.raises(InputFileError, match="bad.urdf"):
        load_arm(bad)
    with pytest.raises(StageError, match="no frame 'flange'"):
        load_arm(DEFAULT_URDF, flange_frame="flange")
    with pytest.raises(StageError, match="acceleration_rad_s2"):
        load_arm(DEFAULT_URDF, acceleration_rad_s2=(1.0, 2.0))
