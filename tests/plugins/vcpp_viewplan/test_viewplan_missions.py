"""Missions 10-15 plan end to end through the pipeline and meet what they promise."""

from pathlib import Path

import numpy as np
import pytest

from vcpp.model.mission import load_mission
from vcpp.pipeline import run

from vcpp_viewplan.adjacency import adjacency, is_connected

MISSIONS = Path(__file__).resolve().parents[3] / "missions"


def plan(name, plugins):
    return run(load_mission(MISSIONS / name), plugins)


@pytest.mark.slow
@pytest.mark.parametrize("name,sampler,solver", [
    ("10_box_dilation_inspection.toml", "dilation", "greedy"),
    ("12_buildings_medial_rkga.toml", "medial", "rkga"),
    ("13_statue_dilation_reconstruction.toml", "dilation", "ilp"),
])
def test_cover_missions_meet_their_requirement(plugins, name, sampler, solver, recheck_coverage):
    p = plan(name, plugins)
    recheck_coverage(p)
    assert p.stages["sampler"]["name"] == sampler and p.stages["solver"]["name"] == solver
    assert p.coverage.met and p.selection.status in ("heuristic", "optimal", "timeout")
    assert len(p.route.order) == len(p.selection.chosen) > 0
    if solver == "ilp":
        assert p.selection.lower_bound <= len(p.selection.chosen)


@pytest.mark.slow
@pytest.mark.parametrize("name", ["14_footprint_connected_reconstruction.toml", "15_footprint_connected_ilp.toml"])
def test_connected_missions_return_one_component_above_min_height(plugins, name, recheck_coverage):
    p = plan(name, plugins)
    recheck_coverage(p)
    solver = p.mission.stages["solver"].options
    adj = adjacency(p.candidates.positions_m, p.visibility, solver["distance_m"], solver["min_shared"])
    assert p.coverage.met and p.selection.info["components"] == 1
    assert is_connected(adj, p.selection.chosen)
    assert np.all(p.candidates.positions_m[p.selection.chosen, 2] >= 10.0 - 1e-9)
