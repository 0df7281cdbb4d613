"""Missions 30 and 31: real OSM buildings to flight-safe ArduPilot and PX4 mission files."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from pymavlink import mavwp

from vcpp.cli import main

MISSIONS = Path(__file__).resolve().parents[3] / "missions"


@pytest.mark.slow
def test_helsinki_building_missions_for_both_firmwares(tmp_path, capsys):
    out = tmp_path / "30"
    assert main(["plan", str(MISSIONS / "30_helsinki_building_uav_missions.toml"), "-o", str(out), "--quiet"]) == 0
    assert "check clearance: passed" in capsys.readouterr().out
    for fw, firmware_type in (("ardupilot", 3), ("px4", 12)):
        doc = json.loads((out / f"mission_{fw}.plan").read_text())
        assert doc["mission"]["firmwareType"] == firmware_type
        loader = mavwp.MAVWPLoader()
        n = loader.load(str(out / f"mission_{fw}.waypoints"))
        assert n == len(doc["mission"]["items"]) + (1 if fw == "ardupilot" else 0)
        assert main(["check", "clearance", str(out / f"mission_{fw}.plan"), "--plan", str(out), "-o", str(tmp_path / fw)]) == 0
    summary = json.loads((out / "mission_ardupilot_summary.json").read_text())
    assert summary["photos"] == len(json.loads((out / "plan.json").read_text())["viewpoints"])
    assert summary["min_clearance_m"] >= 3.0


@pytest.mark.slow
def test_village_missions_split_into_sorties_inside_the_geofence(tmp_path, capsys):
    out = tmp_path / "31"
    assert main(["plan", str(MISSIONS / "31_village_sorties_geofence.toml"), "-o", str(out), "--quiet"]) == 0
    summary = json.loads((out / "mission_px4_summary.json").read_text())
    k = summary["batteries"]
    assert k >= 2 and all(s["time_s"] <= 150.0 * 0.8 for s in summary["sorties"])  # 20 % reserve
    for fw in ("ardupilot", "px4"):
        for i in range(1, k + 1):
            doc = json.loads((out / f"mission_{fw}_sortie{i}.plan").read_text())
            fence = doc["geoFence"]["polygons"][0]
            assert fence["inclusion"] and len(fence["polygon"]) == 4
            assert (out / f"mission_{fw}_sortie{i}.waypoints").is_file()


@pytest.mark.slow
def test_street_mission_detours_around_buildings(tmp_path, capsys):
    out = tmp_path / "32"
    assert main(["plan", str(MISSIONS / "32_street_detours_rkga_sctsp.toml"), "-o", str(out), "--quiet"]) == 0
    assert "check clearance: passed" in capsys.readouterr().out
    legs = json.loads((out / "plan.json").read_text())["route"]["legs"]
    assert sum(len(leg["points_m"]) > 2 for leg in legs) >= 1  # some straight legs would cut a building
    summary = json.loads((out / "mission_px4_summary.json").read_text())
    assert summary["min_clearance_m"] >= 3.0 and (out / "mission_ardupilot.waypoints").is_file()
