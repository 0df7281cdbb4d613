"""Shipped missions no other test plans, and the missions on messy meshes (open, several bodies,
a multi-part glTF): each plans, and the independent re-count agrees with what it claims."""

import json
from pathlib import Path

import pytest

from vcpp.cli import main

MISSIONS = Path(__file__).resolve().parents[3] / "missions"


@pytest.mark.slow
@pytest.mark.parametrize("name", ["02_bunny_reconstruction.toml", "11_tower_dilation_ilp.toml",
                                  "70_teapot_open_mesh.toml", "71_multibody_two_bodies.toml",
                                  "72_milk_truck_gltf.toml"])
def test_mission_plans_and_its_coverage_rechecks(name, tmp_path, capsys):
    out = tmp_path / "plan"
    code = main(["plan", str(MISSIONS / name), "-o", str(out), "--quiet"])
    printed = capsys.readouterr().out
    assert code == 0, printed
    assert "check coverage: passed" in printed  # the mission's [[checks]]
    report = json.loads((out / "checks" / "coverage" / "report.json").read_text())["metrics"]
    assert report["gap_pp"] <= 0.5 and report["sample_distance_max_m"] <= report["surface_tolerance_m"]
    doc = json.loads((out / "plan.json").read_text())
    fidelity = doc["patches"]["fidelity"]
    assert fidelity["normal_deviation_max_deg"] <= 80.0
    assert fidelity["sample_distance_max_m"] <= 1e-3  # every sample within 1 mm of the original faces
    if doc["stages"]["target"]["name"] == "mesh":
        assert "shells" in doc["scene"]["mesh_diagnosis"]
