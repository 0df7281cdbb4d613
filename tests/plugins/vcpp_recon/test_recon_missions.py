"""Missions 50-52: plan with a `recon` check and the `colmap` exporter wired in; the verdict
each mission's comment states, over the five SfM seeds the check runs."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pycolmap
import pytest

from vcpp.model.mission import load_mission
from vcpp.outputs import write_outputs
from vcpp.pipeline import make_stage, run
from vcpp.plugins import load_plugins

MISSIONS = Path(__file__).resolve().parents[3] / "missions"
VERDICTS = {"50_box_reconstruction_check.toml": "PASSED in 5/5",
            "51_box_minimal_plan_check.toml": "FAILED (passed in 0/5)",
            "52_box_connected_plan_check.toml": "PASSED in 5/5"}
GLOG_LINE = re.compile(r"^[IWEF]\d{8} |Failed to create any sparse model|sparse model", re.M)


@pytest.fixture(scope="module")
def plugins():
    return load_plugins()


@pytest.mark.parametrize("mission, views", [("50_box_reconstruction_check.toml", 29),
                                            ("51_box_minimal_plan_check.toml", 10),
                                            ("52_box_connected_plan_check.toml", 24)])
def test_mission_plans_and_exports_the_planned_cameras_for_colmap(plugins, tmp_path, mission, views, recheck_coverage):
    m = load_mission(MISSIONS / mission)
    plan = run(m, plugins)
    assert plan.coverage.met
    recheck_coverage(plan)
    assert len(plan.route.order) == pytest.approx(views, abs=3)
    write_outputs(plan, tmp_path, plugins)
    rec = pycolmap.Reconstruction()
    rec.read_text(tmp_path / "colmap")
    assert rec.num_reg_images() == len(plan.route.order)
    centres = {im.name: im.projection_center() for im in rec.images.values()}
    assert np.allclose(centres["vp0000.jpg"], plan.viewpoints.positions_m[0])
    checker = make_stage(plugins.checkers, m.checks[0])
    assert checker.name == "recon"
    o = checker.options
    assert o.max_image_side_px == (800 if mission.startswith("51") else 1024)
    assert o.min_recall == 0.5 and o.repeats == 5 and o.rematch
    assert (o.init_min_inliers, o.register_min_inliers) == (100, 30)  # COLMAP's own mapper thresholds
    assert o.map_threads == 1  # a seed's model is reproducible
    if mission.startswith(("50", "52")):  # the connected cover of thesis ch. 5
        assert m.stages["solver"].name == "connected-greedy" and plan.selection.info["components"] == 1


@pytest.mark.slow
@pytest.mark.parametrize("mission", sorted(VERDICTS))
def test_the_recon_verdict_is_the_one_the_mission_states_in_all_five_seeds(mission, tmp_path):
    """`vcpp plan MISSION -o OUT` as a user runs it (one test per mission: each runs five SfM
    seeds, so nothing here may run twice): the verdict, the spread, a clean console."""
    done = subprocess.run([sys.executable, "-m", "vcpp.cli", "plan", str(MISSIONS / mission),
                           "-o", str(tmp_path), "--quiet"], capture_output=True, text=True, timeout=1800)
    report = json.loads((tmp_path / "checks" / "recon" / "report.json").read_text())
    runs = report["metrics"]["runs"]
    assert len(runs) == 5 and len({r["seed"] for r in runs}) == 5
    verdict = VERDICTS[mission]
    assert verdict in (MISSIONS / mission).read_text()  # the comment says what the check says
    planned = report["metrics"]["planned"]
    assert f"recon: {verdict}" in done.stdout, done.stdout
    assert done.returncode == (0 if verdict.startswith("PASSED") else 1)
    assert report["passed"] == verdict.startswith("PASSED")
    if mission.startswith("51"):  # nothing reconstructs
        assert all(r["registered"] == 0 for r in runs)
    else:  # every planned view registered and placed, in one model, in every seed
        assert all(r["registered"] == r["placed"] == planned and r["models"] == 1 for r in runs)
        assert all(r["recall"] > 0.7 for r in runs)
    assert not GLOG_LINE.search(done.stdout + done.stderr), done.stdout + done.stderr  # COLMAP's log
