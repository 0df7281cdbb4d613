"""Missions 40 (fixed table, SCTSP) and 41 (turntable, SC-GTSP) plan, export and check end to end."""
import json
from pathlib import Path

import numpy as np
import pytest

from vcpp.model.mission import load_mission
from vcpp.outputs import write_outputs
from vcpp.pipeline import run
from vcpp.plugins import load_plugins
from vcpp.stages import StageContext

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
    cycle = route.extras["joint_trajectory"]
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
    report = checker.check(tmp_path, None, tmp_path / "check", StageContext(mission_dir=tmp_path, rng=np.random.default_rng(0)))
    assert report.passed, report.lines
    assert report.metrics["min_clearance_m"] > 0.0
    from .conftest import assert_interpolation_holds

    assert_interpolation_holds(tmp_path)  # CSV, JSON, ROS YAML; cubic and quintic at 1 kHz
