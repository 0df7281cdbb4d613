"""End-to-end planning: determinism, plan.json consistent with the visibility matrix."""

import json
from pathlib import Path

import numpy as np
import pytest

from vcpp.model.mission import load_mission
from vcpp.outputs import write_outputs
from vcpp.pipeline import run
from vcpp.planfile import read_plan_dir

MISSIONS = Path(__file__).resolve().parents[1] / "missions"


@pytest.fixture(scope="module")
def box_plan(plugins):
    return run(load_mission(MISSIONS / "01_box_inspection.toml"), plugins)


def test_box_plan_meets_requirement(box_plan, recheck_coverage):
    recheck_coverage(box_plan)
    assert box_plan.coverage.met and box_plan.coverage.covered_ratio == 1.0
    assert 4 <= len(box_plan.route.order) <= 40
    assert box_plan.route.total_s == pytest.approx(box_plan.route.travel_s + box_plan.route.inspection_s)


def test_same_seed_same_plan(plugins, box_plan):
    again = run(load_mission(MISSIONS / "01_box_inspection.toml"), plugins)
    assert np.array_equal(again.route.order, box_plan.route.order)
    assert np.allclose(again.candidates.positions_m, box_plan.candidates.positions_m)


def test_plan_json_counts_match_visibility(tmp_path, plugins, box_plan):
    write_outputs(box_plan, tmp_path / "out", plugins)
    doc = json.loads((tmp_path / "out" / "plan.json").read_text())
    chosen = [v["candidate"] for v in doc["viewpoints"]]
    counts = np.asarray(box_plan.visibility[chosen].sum(axis=0)).ravel()
    assert doc["coverage"]["per_patch_count"] == counts.tolist()
    assert doc["coverage"]["covered_ratio"] == pytest.approx(float(np.mean(counts >= 1)))
    for key in ("vcpp_version", "mission", "frame", "camera", "requirement", "viewpoints", "coverage",
                "cost", "stages", "timings_s"):
        assert key in doc
    assert doc["frame"]["origin_lat_deg"] == 60.1699
    assert {"lat_deg", "lon_deg", "alt_m", "rotation", "position_m"} <= set(doc["viewpoints"][0])
    assert doc["stages"]["sampler"] == {"name": "offset", "distance_m": 12.0, "max_candidates": None, "rounds": 1}


def test_plan_folder_reads_back(tmp_path, plugins, box_plan):
    write_outputs(box_plan, tmp_path / "out", plugins)
    rec = read_plan_dir(tmp_path / "out")
    assert np.allclose(rec.viewpoints.positions_m, box_plan.viewpoints.positions_m)
    assert rec.camera.K.tolist() == box_plan.camera.K.tolist()
    assert len(rec.patches) == len(box_plan.patches)
    assert rec.scene.origin.lat_deg == 60.1699


def test_refinement_rounds_aim_at_short_patches(plugins, tmp_path):
    text = (MISSIONS / "01_box_inspection.toml").read_text()
    plans = {}
    for rounds in (1, 3):
        path = tmp_path / f"m{rounds}.toml"
        path.write_text(text.replace("distance_m = 12.0", f"distance_m = 12.0\nmax_candidates = 6\nrounds = {rounds}"))
        plans[rounds] = run(load_mission(path), plugins)
    assert len(plans[1].candidates) <= 6 < len(plans[3].candidates)
    assert plans[3].coverage.covered_ratio > plans[1].coverage.covered_ratio
