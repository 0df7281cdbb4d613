"""missions/20: a Helsinki building from OSM planned end to end by the CLI; bad map files exit 2."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import trimesh

MISSION = Path(__file__).resolve().parents[3] / "missions" / "20_helsinki_building.toml"


def _vcpp(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "vcpp.cli", *map(str, args)], capture_output=True,
                          text=True, cwd=cwd, timeout=300)


@pytest.mark.slow
def test_helsinki_mission_plans_end_to_end(tmp_path):
    run = _vcpp("plan", MISSION, "-o", tmp_path / "plan")
    assert run.returncode == 0, run.stderr
    assert "geodetic origin: lat 60.1721083 deg, lon 24.9526022 deg" in run.stdout
    assert "relation/6066 'Kansallisarkisto'; 4 obstacle(s) nearby" in run.stdout
    plan = json.loads((tmp_path / "plan" / "plan.json").read_text())
    assert plan["frame"]["origin_lat_deg"] == pytest.approx(60.17210825)
    assert plan["coverage"]["covered_ratio"] >= 0.95
    assert abs(plan["coverage"]["patches"] - 1200) <= 120  # as asked, after the floors are left out
    assert "check coverage: passed" in run.stdout  # the mission's independent re-count
    assert plan["stages"]["target"]["targets"] == ["relation/6066"]
    # no viewpoint sits inside the target or a neighbour, and each maps back to the right place
    scene = _vcpp("scene", MISSION, "-o", tmp_path / "scene")
    assert scene.returncode == 0, scene.stderr
    solids = trimesh.util.concatenate([trimesh.load(tmp_path / "scene" / n) for n in ("targets.ply", "obstacles.ply")])
    positions = np.array([v["position_m"] for v in plan["viewpoints"]])
    assert len(positions) > 10 and not solids.contains(positions).any()
    lat = np.array([v["lat_deg"] for v in plan["viewpoints"]])
    assert np.all(np.abs(lat - 60.1721) < 0.002)
    footprints = json.loads((tmp_path / "scene" / "footprints.geojson").read_text())
    assert len(footprints["features"]) == 5 and "OpenStreetMap" in footprints["attribution"]


@pytest.mark.parametrize("payload", [b"", b'<?xml version="1.0"?><osm version="0.6"><node id="1" lat='])
def test_unreadable_map_file_exits_2_with_one_line(tmp_path, payload):
    (tmp_path / "map.osm").write_bytes(payload)
    mission = MISSION.read_text().replace('"../../shared/data/osm/helsinki/Helsinki.osm.pbf"', '"map.osm"')
    (tmp_path / "m.toml").write_text(mission)
    run = _vcpp("plan", tmp_path / "m.toml", "-o", tmp_path / "out")
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and "map.osm" in run.stderr and "Traceback" not in run.stderr
    assert not (tmp_path / "out").exists()


@pytest.mark.slow
def test_cathedral_parts_merged_leave_no_unseeable_patch(recheck_coverage):
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run

    plan = run(load_mission(MISSION.with_name("21_helsinki_cathedral_parts.toml")))
    assert plan.scene.target_names == ("way/419479428",)
    assert plan.coverage.seeable.all()  # no shared inner wall became a patch
    assert plan.coverage.met and plan.coverage.covered_ratio == 1.0
    recheck_coverage(plan)


@pytest.mark.slow
def test_tower_picked_by_point_plans_to_its_ratio(recheck_coverage):
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run

    plan = run(load_mission(MISSION.with_name("22_helsinki_tower_by_point.toml")))
    assert plan.scene.target_names == ("way/123525580",) and plan.scene.target.bounds[1][2] == 70.0
    assert plan.coverage.met and plan.coverage.covered_ratio >= 0.9
    assert plan.coverage.seeable.mean() > 0.9  # the rest: party walls and narrow gaps
    recheck_coverage(plan)
