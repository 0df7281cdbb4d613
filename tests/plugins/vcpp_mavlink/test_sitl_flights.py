"""Missions 30, 31 (every sortie) and 32 flown in AUTO by a real ArduPilot Copter (SITL, 127.0.0.1):
uploaded with `vcpp upload`, every navigation item executed, landed and disarmed, flown time
within 15 % of the plan's prediction, the flown track clear of the scene, each sortie in budget."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from vcpp.cli import main
from vcpp_mavlink.flown import fly_plan_folder
from vcpp_mavlink.sitl import sitl_dir

ROOT = Path(__file__).resolve().parents[3]
MISSIONS = {"30": "30_helsinki_building_uav_missions.toml", "31": "31_village_sorties_geofence.toml",
            "32": "32_street_detours_rkga_sctsp.toml"}
SPEEDUP = 10.0


def fly(key: str, tmp_path_factory, directory: Path):
    folder = tmp_path_factory.mktemp(f"m{key}")
    assert main(["plan", str(ROOT / "missions" / MISSIONS[key]), "-o", str(folder), "--quiet"]) == 0
    run = tmp_path_factory.mktemp(f"sitl{key}")  # the SITL's working files; nothing in shared/
    return folder, fly_plan_folder(folder, directory, run, SPEEDUP)


@pytest.mark.slow
def test_missions_30_31_32_fly_as_planned_on_ardupilot(tmp_path_factory):
    """One test (so one xdist worker, one SITL at a time on the shared cores); one SITL per home."""
    directory = sitl_dir(ROOT)
    if not (directory / "arducopter").is_file():
        pytest.fail(f"no ArduPilot SITL binary at {directory} (set VCPP_SITL_DIR)")
    for key in sorted(MISSIONS):
        folder, rows = fly(key, tmp_path_factory, directory)
        check_flights(key, folder, rows)
        if key == "31":
            assert len(rows) >= 2  # several batteries


def check_flights(key, folder, rows):
    platform = json.loads((folder / "plan.json").read_text())["stages"]["platform"]
    summary = json.loads(next(folder.glob("*_summary.json")).read_text())
    assert len(rows) == summary["batteries"]
    for r in rows:
        assert "read-back matches" in r["upload"]
        if key == "31" and r["sortie"] == 1:  # its geofence, enabled with the consent flag, at the plan's ceiling
            assert "set FENCE_ALT_MAX=40, FENCE_ENABLE=1" in r["upload"]
        assert "WARNING: the geofence" not in r["upload"]  # later sorties find it enabled already
        assert r["missed"] == [], f"mission {key} sortie {r['sortie']}: navigation items never current nor reached"
        assert r["landed_disarmed"]
        assert abs(r["flown_s"] - r["planned_s"]) <= 0.15 * r["planned_s"], (key, r["flown_s"], r["planned_s"])
        assert r["flown_min_clearance_m"] >= r["clearance_m"], (key, r["flown_min_clearance_m"])
        assert r["planned_allowance_min_clearance_m"] >= r["clearance_m"]  # the proof the exporter made
        if platform.get("battery_s"):
            assert r["flown_s"] <= platform["battery_s"]
            assert r["planned_s"] <= platform["battery_s"] * (1 - platform["battery_reserve"]) + 0.1
