"""`vcpp calibrate`: simulate a CSV, calibrate it, load the result; bad input: one line, exit 2."""
import json

import numpy as np
import pytest

from vcpp.cli import main
from vcpp_algorithms.kinematics import CalibratedKinematics
from vcpp_calib.measurements import read_csv


@pytest.fixture(scope="module")
def simulated(tmp_path_factory):
    d = tmp_path_factory.mktemp("calcmd")
    assert main(["calibrate", "--simulate", "60", "-o", str(d / "data.csv"), "--truth", str(d / "truth.json"),
                 "--seed", "4"]) == 0
    return d


@pytest.mark.slow
def test_simulate_then_calibrate_writes_a_loadable_model(simulated, capsys):
    out = simulated / "out"
    assert main(["calibrate", str(simulated / "data.csv"), "-o", str(out), "--folds", "3", "--compare",
                 "--keep-gp"]) == 0
    text = capsys.readouterr().out
    assert "rank 30 of 42 parameters" in text and "3-fold CV" in text
    assert "WARNING: 60 poses are fewer than the 100 recommended for 'poe+gp'" in text
    assert "WARNING: training error" in text  # the GP interpolates its 60 poses
    assert sorted(p.name for p in out.iterdir()) == ["calibration.json", "report.json", "report.txt"]
    model = CalibratedKinematics.load(out / "calibration.json")
    assert model.residual is not None and model.residual.uses_payload and model.info["method"] == "poe+gp"
    report = json.loads((out / "report.json").read_text())
    assert set(report["cross_validation"]) == {"folds", "base-tool", "poe", "poe+gp-nopayload", "poe+gp"}
    meas = read_csv(simulated / "data.csv")
    err = np.linalg.norm(model.poses(meas.q_rad, meas.payload_kg)[:, :3, 3] - meas.poses[:, :3, 3], axis=1)
    assert report["training"]["poe+gp"]["mean_position_mm"] == pytest.approx(1e3 * err.mean())
    assert report["training"]["nominal"]["mean_position_mm"] > 1.0 > report["training"]["poe+gp"]["mean_position_mm"]
    # the simulated truth is a plain kinematics file too, close to the calibrated POE part
    truth = CalibratedKinematics.load(simulated / "truth.json")
    q = meas.q_rad[0]
    assert np.linalg.norm(truth.pose(q)[:3, 3] - model.poe_pose(q)[:3, 3]) < 2e-3


def test_poe_only_method_and_urdf_option(simulated, tmp_path):
    from vcpp_calib.robots import ROBOTS
    assert main(["calibrate", str(simulated / "data.csv"), "--urdf", str(ROBOTS["irb4400"]), "-o",
                 str(tmp_path), "--method", "poe", "--folds", "2"]) == 0
    model = CalibratedKinematics.load(tmp_path / "calibration.json")
    assert model.residual is None and model.info["method"] == "poe"


@pytest.mark.parametrize("argv, message", [
    (["--method", "poe", "--folds", "0"], "calibrate: folds: must be >= 2, got 0"),
    (["--tool", "nope"], "no frame 'nope'"),
    (["--robot", "kuka"], "unknown robot 'kuka'"),
])
def test_bad_options_exit_2_with_one_line(simulated, tmp_path, capsys, argv, message):
    out = tmp_path / "o"
    assert main(["calibrate", str(simulated / "data.csv"), "-o", str(out), *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert message in err and len(err.splitlines()) == 1
    assert not out.exists()


def test_too_few_and_nan_measurements_exit_2_without_output(simulated, tmp_path, capsys):
    lines = (simulated / "data.csv").read_text().splitlines()
    few = tmp_path / "few.csv"
    few.write_text("\n".join(lines[:2 + 6]) + "\n")  # 2 comment lines, header, 5 rows
    assert main(["calibrate", str(few), "-o", str(tmp_path / "o")]) == 2
    assert "5 measurements are too few for the 42 parameters" in capsys.readouterr().err
    bad = tmp_path / "nan.csv"
    lines[5] = lines[5].replace(lines[5].split(",")[8], "NaN", 1)
    bad.write_text("\n".join(lines) + "\n")
    assert main(["calibrate", str(bad), "-o", str(tmp_path / "o")]) == 2
    assert "line 6: column 'y_m' is not a finite number" in capsys.readouterr().err
    assert not (tmp_path / "o").exists()


def test_poorly_spread_poses_are_flagged(tmp_path, payload_sim, capsys):
    """All poses with joints 4-6 fixed: the wrist frames cannot be identified; the report says so."""
    from vcpp_calib.measurements import write_csv

    rng = np.random.default_rng(3)
    q = payload_sim.sample_joints(30, rng)
    q[:, 3:] = [0.2, 0.5, -0.1]
    path = write_csv(tmp_path / "wrist_fixed.csv", payload_sim.measure(q, 2.0, rng))
    assert main(["calibrate", str(path), "-o", str(tmp_path / "o"), "--method", "poe", "--folds", "2"]) == 0
    out = capsys.readouterr().out
    assert "WARNING: rank" in out and "< 30 identifiable" in out


@pytest.mark.slow
def test_gp_worse_than_poe_on_held_out_payloads_falls_back_and_says_so(simulated, tmp_path, capsys):
    """60 poses, five payloads: leave-one-payload-out, POE + GP loses to POE, so calibration.json
    holds the POE model and the report names both errors."""
    out = tmp_path / "o"
    assert main(["calibrate", str(simulated / "data.csv"), "-o", str(out), "--folds", "3", "-q"]) == 0
    text = capsys.readouterr().out
    report = json.loads((out / "report.json").read_text())
    held = report["held_out_payloads"]
    assert held["payloads_kg"] == [1.0, 2.5, 3.5, 5.0, 7.5]
    assert held["poe+gp"]["mean_position_mm"] >= held["poe"]["mean_position_mm"]
    assert report["fallback"]["to"] == "poe" and "calibration.json holds the POE model" in text
    model = CalibratedKinematics.load(out / "calibration.json")
    assert model.residual is None and model.info["method"] == "poe"
