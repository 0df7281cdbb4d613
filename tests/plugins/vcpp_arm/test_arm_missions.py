"""Missions 40 (fixed table, SCTSP) and 41 (turntable, SC-GTSP) plan, export and check end to end."""
import json
from pathlib import Path

import numpy as np
import pytest

from vcpp.model.mission import load_mission
from vcpp.outputs import write_outputs
from vcpp.pipeline import run
from vcpp.plugins import load_plugins
from vcpp.stages import StageContext, run_check

MISSIONS = Path(__file__).resolve().parents[3] / "missions"


@pytest.mark.slow
@pytest.mark.parametrize("mission, dof", [("40_arm_fixed_table.toml", 6), ("41_arm_turntable.toml", 7)])
def test_arm_mission_end_to_end(mission, dof, tmp_path, recheck_coverage):
    plugins = load_plugins()
    plan = run(load_mission(MISSIONS / mission), plugins)
    assert plan.coverage.met
    recheck_coverage(plan)
    route, sel = plan.route, plan.selection
    travel_owner = np.asarray(route.nodes)
    assert sel.ordered and len(route.order) == len(travel_owner) >= 3
    cycle = route.joint_cycle.trajectory
    assert cycle.configurations.shape == (len(route.order), dof)
    assert route.total_s == pytest.approx(cycle.duration_s)
    write_outputs(plan, tmp_path, plugins)
    doc = json.loads((tmp_path / "joint_trajectory.json").read_text())
    assert doc["n_viewpoints"] == len(route.order) and len(doc["joint_names"]) == dof
    plan_json = json.loads((tmp_path / "plan.json").read_text())
    assert plan_json["cost"]["total_s"] == pytest.approx(doc["cycle_s"])
    platform = plan_json["platform"]  # the arm's own section: cycle, configurations, scan times
    assert platform["cycle_s"] == pytest.approx(doc["cycle_s"])
    assert len(platform["configurations"]) == len(plan_json["viewpoints"]) == len(platform["scan_times_s"])
    checker = plugins.checkers.get("arm-trajectory")()
    report = run_check(checker, tmp_path, None, tmp_path / "check", StageContext(mission_dir=tmp_path, rng=np.random.default_rng(0)))
    assert report.passed, report.lines
    assert report.metrics["min_clearance_m"] > 0.0
    from .conftest import assert_interpolation_holds

    assert_interpolation_holds(tmp_path)  # CSV, JSON, ROS YAML; cubic and quintic at 1 kHz


@pytest.mark.slow
def test_mission_40_plans_the_same_after_other_motion_planning_in_the_process(tmp_path):
    """Same mission + seed = same plan: mission 40 planned by the CLI, then (after a cell with
    other configurations planned RRT-connect motions in this process) planned again; the
    plan.json fingerprints (clocks removed) agree, and both exports passed their own checks."""
    import sys

    from vcpp.cli import main
    from vcpp_arm.demo import demo_route

    sys.path.insert(0, str(MISSIONS.parent / "tools"))
    from plan_fingerprint import fingerprint

    def plan_once(name):
        assert main(["plan", str(MISSIONS / "40_arm_fixed_table.toml"), "-o", str(tmp_path / name), "--quiet"]) == 0
        return fingerprint(json.loads((tmp_path / name / "plan.json").read_text()))

    first = plan_once("first")
    demo_route({"tool_rpy_deg": [0, -30, 0], "cluster_size": 4}, seed=3)  # other motions, other seeds
    second = plan_once("second")
    assert first["sha256"] == second["sha256"], sorted(k for k in first["keys"] if first["keys"][k] != second["keys"].get(k))
