"""viewpoints.csv and coverage.ply carry what the plan says."""

import csv
from pathlib import Path

import numpy as np
import pytest
import trimesh

from vcpp.model.mission import load_mission
from vcpp.pipeline import run
from vcpp.stages import export_plan
from vcpp.testing import instantiate
from vcpp_exporters.coverage_ply import CoveragePlyExporter, coverage_colors
from vcpp_exporters.viewpoints_csv import ViewpointsCsvExporter

MISSIONS = Path(__file__).resolve().parents[3] / "missions"


@pytest.fixture(scope="module")
def plan(plugins):
    return run(load_mission(MISSIONS / "01_box_inspection.toml"), plugins)


def test_viewpoints_csv(plan, tmp_path):
    (path,) = export_plan(instantiate(ViewpointsCsvExporter), plan, tmp_path)
    rows = list(csv.DictReader(path.open()))
    assert len(rows) == len(plan.route.order)
    first = rows[0]
    assert np.allclose([float(first[k]) for k in ("east_m", "north_m", "up_m")], plan.viewpoints.positions_m[0], atol=1e-4)
    d = plan.viewpoints.directions[0]
    assert float(first["yaw_deg"]) == pytest.approx(np.degrees(np.arctan2(d[0], d[1])) % 360, abs=1e-3)
    assert 60.0 < float(first["lat_deg"]) < 60.4


def test_coverage_ply_colours_by_count(plan, tmp_path):
    (path,) = export_plan(instantiate(CoveragePlyExporter), plan, tmp_path)
    mesh = trimesh.load(path, process=False)
    surface = plan.patches.surface  # the pieces of the real surface, coloured by their patch
    assert len(mesh.faces) == len(surface.triangles_m) > len(plan.patches)
    assert np.allclose(mesh.triangles, surface.triangles_m, atol=1e-5)
    expected = coverage_colors(plan.coverage.per_patch_count[surface.patch], plan.requirement.multiplicity)
    assert np.array_equal(mesh.visual.face_colors, expected)


def test_colour_scale():
    c = coverage_colors(np.array([0, 1, 2, 9]), 2)
    assert tuple(c[0, :3]) == (200, 30, 30) and tuple(c[1, :3]) == (240, 170, 40)
    assert c[3, 1] < c[2, 1]  # more views, darker green
