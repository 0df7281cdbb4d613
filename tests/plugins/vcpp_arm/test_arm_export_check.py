"""Trajectory files (CSV, JSON, ROS YAML, triggers) and the replay checker catching injected faults."""
import csv
import json

import numpy as np
import pytest
import yaml

from vcpp.stages import StageContext, run_check
from vcpp_arm.cellfile import read_cell
from vcpp_arm.check import ArmTrajectoryChecker
from vcpp_arm.demo import write_demo_plan


@pytest.fixture(scope="module")
def plan_dir(tmp_path_factory):
    return write_demo_plan(tmp_path_factory.mktemp("arm_plan"))


def _check(folder, tmp_path):
    ctx = StageContext(mission_dir=tmp_path, rng=np.random.default_rng(0))
    return run_check(ArmTrajectoryChecker(), folder, None, tmp_path / "report", ctx)


def _copy(plan_dir, tmp_path):
    out = tmp_path / "copy"
    out.mkdir()
    for f in plan_dir.iterdir():
        (out / f.name).write_bytes(f.read_bytes())
    return out


def test_files_agree_with_each_other(plan_dir):
    doc = json.loads((plan_dir / "joint_trajectory.json").read_text())
    names = doc["joint_names"]
    assert names == [f"joint_{i}" for i in range(1, 7)]
    t = np.array(doc["time_s"])
    assert t[0] == 0.0 and t[-1] == pytest.approx(doc["cycle_s"]) and np.all(np.diff(t) > 0)
    assert doc["cycle_s"] == pytest.approx(doc["travel_s"] + doc["inspection_s"])
    assert np.all(np.diff(t) <= 0.01 + 1e-9) and np.all(np.isin(np.round(np.arange(0, t[-1], 0.01), 9), np.round(t, 9)))
    assert np.allclose(doc["positions"][0], doc["home"]) and np.allclose(doc["positions"][-1], doc["home"])
    rows = list(csv.reader((plan_dir / "joint_trajectory.csv").open()))
    assert rows[0][:2] == ["time_s", "joint_1_rad"] and len(rows) - 1 == len(t)
    assert np.allclose([float(x) for x in rows[5][1:7]], doc["positions"][4], atol=1e-8)
    ros = yaml.safe_load((plan_dir / "joint_trajectory.yaml").read_text())
    assert ros["joint_names"] == names
    stamps = [p["time_from_start"]["sec"] + 1e-9 * p["time_from_start"]["nanosec"] for p in ros["points"]]
    assert np.all(np.diff(stamps) > 0) and stamps[-1] == pytest.approx(doc["cycle_s"], abs=1e-6)
    assert all(len(p["positions"]) == len(p["velocities"]) == len(p["accelerations"]) == 6 for p in ros["points"])
    trig = list(csv.DictReader((plan_dir / "scan_triggers.csv").open()))
    assert len(trig) == doc["n_viewpoints"] == 4
    assert [float(r["trigger_s"]) for r in trig] == pytest.approx(doc["scan_times_s"])


def test_checker_passes_a_planned_cycle(plan_dir, tmp_path):
    report = _check(plan_dir, tmp_path)
    assert report.passed, report.lines
    assert report.metrics["worst_ratio"]["velocity"] <= 1.0 + 1e-9
    assert report.metrics["worst_ratio"]["velocity"] > 0.5  # the motions do use the arm's speed
    poses = report.metrics["scan_poses"]
    assert poses["model"] == "nominal" and poses["max_position_mm"] < 1e-6 and poses["trajectory_off_rad"] < 1e-9
    assert 0.0 < report.metrics["min_clearance_m"] < 0.5


def test_checker_catches_an_obstacle_put_on_the_path(plan_dir, tmp_path):
    folder = _copy(plan_dir, tmp_path)
    doc = json.loads((folder / "joint_trajectory.json").read_text())
    checker, _, _ = read_cell(folder)
    k = int(np.searchsorted(doc["time_s"], doc["scan_times_s"][1] - 0.3))  # mid-way into leg 2
    sensor = checker.arm.sensor_pose(np.array(doc["positions"][k]))[:3, 3]
    cube = (np.array([[x, y, z] for x in (-1, 1) for y in (-1, 1) for z in (-1, 1)]) * 0.03 + sensor)
    cell = json.loads((folder / "arm_cell.json").read_text())
    from scipy.spatial import ConvexHull

    cell["obstacles"].append({"vertices": cube.tolist(), "faces": ConvexHull(cube).simplices.tolist()})
    (folder / "arm_cell.json").write_text(json.dumps(cell))
    report = _check(folder, tmp_path)
    assert not report.passed
    assert report.metrics["violations"] == []  # limits are fine: only the collision fails
    assert doc["time_s"][k] - 0.5 < report.metrics["first_collision_s"] <= doc["time_s"][k] + 1e-9
    assert any("COLLISION" in line for line in report.lines)


def test_checker_catches_a_trajectory_played_too_fast(plan_dir, tmp_path):
    folder = _copy(plan_dir, tmp_path)
    doc = json.loads((folder / "joint_trajectory.json").read_text())
    doc["time_s"] = (np.array(doc["time_s"]) * 0.6).tolist()  # same path, 1.67x the speed
    (folder / "joint_trajectory.json").write_text(json.dumps(doc))
    report = _check(folder, tmp_path)
    assert not report.passed and report.metrics["first_collision_s"] is None
    assert any(v.startswith("velocity_from_positions") for v in report.metrics["violations"])


def test_checker_catches_an_injected_colliding_sample(plan_dir, tmp_path):
    folder = _copy(plan_dir, tmp_path)
    doc = json.loads((folder / "joint_trajectory.json").read_text())
    k = len(doc["time_s"]) // 2
    doc["positions"][k] = [0.0, 1.2, 0.0, 0.0, 0.0, 0.0]  # upper arm on the table
    (folder / "joint_trajectory.json").write_text(json.dumps(doc))
    report = _check(folder, tmp_path)
    assert not report.passed
    assert report.metrics["first_collision_s"] is not None
    assert report.metrics["first_collision_s"] <= doc["time_s"][k] + 1e-9


def test_every_export_holds_the_limits_when_a_controller_interpolates_it(plan_dir):
    """joint_trajectory_controller's cubic (pos + vel) and quintic (pos + vel + acc) splines at
    1 kHz through the CSV, JSON and 20 Hz ROS YAML points stay within the limits, and the motion
    does use them (so the check can fail)."""
    from .conftest import assert_interpolation_holds

    worst = assert_interpolation_holds(plan_dir)
    assert len(worst) == 6
    assert min(ra for _, ra in worst.values()) > 0.9
    doc = json.loads((plan_dir / "joint_trajectory.json").read_text())
    assert doc["controller_rate_hz"] == 1000.0
    assert doc["interpolation_check"]["ros_points"]["quintic"]["acceleration"] <= 1 + 1e-6


def test_plain_20_hz_samples_would_break_the_acceleration_limit(plan_dir):
    """Why the exporter adds the jerk switches: the same cycle sampled at 20 Hz alone, cubic-
    interpolated, exceeds the acceleration limit (the independent spline agrees with the exporter's)."""
    from .conftest import _hermite
    from vcpp_arm.demo import demo_route

    cycle = demo_route()[3].joint_cycle.trajectory
    t, q, v, a = cycle.sample(20.0)
    _, _, acc = _hermite(t, q, v, None, np.arange(0.0, t[-1], 1e-3))
    assert (np.abs(acc) / cycle.limits.acceleration).max() > 1.01


@pytest.mark.parametrize("after_grid_s", [3e-6, 12e-6, 3e-4])
def test_a_jerk_switch_microseconds_after_a_grid_time_is_kept_and_the_points_hold(cell_arm, limits, after_grid_s):
    """The defect seen under load on mission 40: a jerk switch a few microseconds after a 100 Hz
    grid time was merged away (the span then held a switch: quintic jerk over by up to 7 %) or
    left a 10 us span (float noise: cubic jerk over by 1 %). Now the switch is kept, grid times
    within 1 ms of it are left out, and every interpolation holds the limits."""
    from vcpp_arm.interpolation import worst_ratios
    from vcpp_arm.timing import plan_segment
    from vcpp_arm.trajectory import GRID_CLEAR_S, CycleTrajectory

    qa, qb = np.deg2rad([0, 0, 0, 0, 30, 0]), np.deg2rad([60, 20, -15, 90, 40, -120])
    probe = plan_segment(qa, qb, limits)
    first_switch = float(probe.trajectory.profiles[0][0].t[0])  # end of the first jerk phase
    start = 0.5 + (0.01 - first_switch % 0.01) + after_grid_s   # switch lands after_grid_s past a grid time
    seg = plan_segment(qa, qb, limits, start_s=start)
    cycle = CycleTrajectory(joint_names=tuple(f"joint_{i}" for i in range(1, 7)), segments=(seg,),
                            scan_times_s=np.array([start + seg.duration_s]), inspection_s=0.2, home=qa,
                            configurations=qb[None, :], limits=limits, leg_bounds=((0, 1),),
                            leg_durations_s=(seg.duration_s,))
    switch = start + first_switch
    for rate, stamp in ((100.0, 0.0), (20.0, 0.5e-9)):
        t, q, v, a = cycle.sample(rate, knots=True, stamp_ns=bool(stamp))
        assert np.min(np.abs(t - switch)) <= stamp + 1e-12          # the switch is a point
        near = t[(np.abs(t - switch) < GRID_CLEAR_S) & (np.abs(t - switch) > 1e-7)]
        assert len(near) == 0, near - switch                         # no grid time next to it
        ratios = worst_ratios(t, q, v, a, cell_arm.lower_rad, cell_arm.upper_rad, limits, stamp_s=stamp)
        for method, r in ratios.items():
            assert r["held"], (rate, method, r)
            # raw excess: float noise, plus for ns stamps the sliver of a phase (2 j * 0.5 ns)
            assert r["acceleration"] <= 1 + (1e-7 if stamp else 1e-9) and r["jerk"] <= 1 + 1e-6, (rate, method, r)
        assert ratios["quintic"]["acceleration"] > 0.99  # the motion does reach its limits


def test_the_limit_check_refuses_points_that_skip_the_switches(cell_arm, limits):
    """The same check fails a trajectory sampled at 20 Hz without its switches (it can fail)."""
    from vcpp_arm.interpolation import worst_ratios
    from vcpp_arm.demo import demo_route

    cycle = demo_route()[3].joint_cycle.trajectory
    t, q, v, a = cycle.sample(20.0)
    ratios = worst_ratios(t, q, v, a, cell_arm.lower_rad, cell_arm.upper_rad, cycle.limits)
    assert not ratios["cubic"]["held"] and ratios["cubic"]["acceleration"] > 1.01
