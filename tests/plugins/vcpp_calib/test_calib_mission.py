"""Mission 60 plans with the shipped calibration file, and that file is what `vcpp calibrate` makes."""
from pathlib import Path

import numpy as np
import pytest

from vcpp_algorithms.kinematics import CalibratedKinematics
from vcpp_calib.calibrate import position_errors_mm
from vcpp_calib.measurements import read_csv

MISSIONS = Path(__file__).resolve().parents[3] / "missions"
CAL = MISSIONS / "60_calibration"


def test_shipped_calibration_fits_its_measurements_and_matches_the_truth():
    model = CalibratedKinematics.load(CAL / "calibration.json")
    truth = CalibratedKinematics.load(CAL / "irb4600_truth.json")
    meas = read_csv(CAL / "irb4600_measurements.csv")
    assert model.tool_frame == "tool0" and model.residual is not None and len(meas) == 300
    assert position_errors_mm(model, meas).mean() < 0.1
    # the geometric part matches the simulated truth (payload deflection aside) to well under 1 mm
    q = meas.q_rad[:20]
    gap = [np.linalg.norm(model.poe_pose(qi)[:3, 3] - truth.pose(qi)[:3, 3]) for qi in q]
    assert max(gap) < 5e-4


@pytest.mark.slow
def test_mission_60_plans_with_the_calibrated_arm(tmp_path):
    from vcpp.cli import main

    import csv
    import json

    from scipy.spatial.transform import Rotation

    assert main(["plan", str(MISSIONS / "60_arm_calibrated.toml"), "-o", str(tmp_path), "-q"]) == 0
    plan = json.loads((tmp_path / "plan.json").read_text())
    rows = list(csv.DictReader((tmp_path / "scan_triggers.csv").open()))
    assert len(rows) == len(plan["viewpoints"]) >= 3
    calibrated = CalibratedKinematics.load(CAL / "calibration.json")
    nominal = CalibratedKinematics.from_urdf(MISSIONS.parent / "plugins/vcpp_arm/data/irb4600_60_205.urdf", "tool0")
    tool = np.eye(4)  # the mission's scanner mount: tool_xyz_m, tool_rpy_deg
    tool[:3, :3] = Rotation.from_euler("xyz", [0.0, -30.0, 0.0], degrees=True).as_matrix()
    tool[:3, 3] = [0.0, 0.0, 0.26]
    for row, vp in zip(rows, plan["viewpoints"]):
        assert row["viewpoint"] == vp["id"]
        q = np.array([float(row[f"joint_{j}_rad"]) for j in range(1, 7)])
        centre = np.array(vp["position_m"])
        # the planned joints put the scanner on the viewpoint according to the calibrated model
        # (GP residual at the mission's 2 kg payload included), not the nominal one
        assert np.linalg.norm((calibrated.pose(q, 2.0) @ tool)[:3, 3] - centre) < 1e-6
        assert np.linalg.norm((calibrated.poe_pose(q) @ tool)[:3, 3] - centre) > 1e-5
        assert np.linalg.norm((nominal.pose(q) @ tool)[:3, 3] - centre) > 2e-3
    # the reported scan poses are the calibrated arm's (0.1 mm / 0.01 deg of their viewpoints)
    traj = json.loads((tmp_path / "joint_trajectory.json").read_text())
    for pose, vp in zip(traj["scan_poses"], plan["viewpoints"]):
        pose = np.array(pose)
        assert np.linalg.norm(pose[:3, 3] - np.array(vp["position_m"])) < 1e-4
        cos = (np.trace(np.array(vp["rotation"]).T @ pose[:3, :3]) - 1) / 2
        assert np.degrees(np.arccos(min(1.0, cos))) < 0.01
    assert max(abs(r) for r in traj["scan_roll_deg"]) < 0.01
    # the cell carries the calibration; the checker replays with it and verifies the poses
    cell = json.loads((tmp_path / "arm_cell.json").read_text())
    assert cell["calibration"] == "arm_calibration.json" and cell["payload_kg"] == 2.0
    from vcpp.plugins import load_plugins
    from vcpp.stages import StageContext, run_check

    checker = load_plugins().checkers.get("arm-trajectory")()
    ctx = StageContext(mission_dir=tmp_path, rng=np.random.default_rng(0))
    report = run_check(checker, tmp_path, None, tmp_path / "check", ctx)
    assert report.passed, report.lines
    poses = report.metrics["scan_poses"]
    assert poses["model"] == "calibrated" and poses["against"] == "plan.json viewpoints"
    assert poses["max_position_mm"] < 0.1 and poses["max_rotation_deg"] < 0.01
    # the same plan judged with the nominal model misses its viewpoints by millimetres: caught
    cell["calibration"] = None
    (tmp_path / "arm_cell.json").write_text(json.dumps(cell))
    report = run_check(checker, tmp_path, None, tmp_path / "check2", ctx)
    assert not report.passed and report.metrics["scan_poses"]["max_position_mm"] > 2.0
