"""A fleet plan (two vehicles, three sorties each): every flight exporter writes one mission per
vehicle and sortie (maps and summaries per vehicle besides the fleet's), and `vcpp upload
--vehicle K --sortie S` sends exactly that mission to a real MAVLink autopilot on 127.0.0.1."""

from __future__ import annotations

import json
import re
import time

import pytest

from vcpp.cli import main
from vcpp.plugins import load_plugins
from vcpp.stages import export_plan
from vcpp_mavlink.qgc_plan import read_plan

FLEET = 'name = "multirotor-fleet"\nvehicles = 2\nhomes_m = [[-20.0, -20.0, 0.0], [20.0, 20.0, 0.0]]\n' \
        'separation_m = 6.0\nbattery_s = 90.0\n'


@pytest.fixture(scope="module")
def fleet_dir(tmp_path_factory, peers):
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run

    root = tmp_path_factory.mktemp("fleet")
    mission = root / "fleet.toml"
    mission.write_text(peers.BOX_MISSION.replace('name = "multirotor"\n', FLEET).format(platform_extra=""))
    plan = run(load_mission(mission))
    out = root / "plan"
    exporters = load_plugins().exporters
    for name in ("qgc-plan", "wpl", "flight-geojson", "flight-kml", "mission-summary"):
        cls = exporters.get(name)
        export_plan(cls(cls.Options(firmware="px4")), plan, out)
    return out, plan


def _sorties(plan):
    return sorted((int(s["vehicle"]), n) for v in (1, 2)
                  for n, s in enumerate((x for x in plan.route.platform_json["fleet"]["sorties"] if x["vehicle"] == v), 1))


def test_every_exporter_writes_each_vehicle_and_sortie(fleet_dir):
    out, plan = fleet_dir
    want = _sorties(plan)
    assert len(want) >= 4 and {v for v, _ in want} == {1, 2}
    for ext in ("plan", "waypoints"):
        got = sorted((int(m[1]), int(m[2])) for p in out.glob(f"*.{ext}")
                     if (m := re.match(r"mission_px4_vehicle(\d+)_sortie(\d+)\.", p.name)))
        assert got == want, ext
    fleet = json.loads((out / "mission_px4_summary.json").read_text())
    assert [(r["vehicle"], r["sortie"]) for r in fleet["sorties"]] == want
    assert fleet["mission_end_s"] == max(r["end_s"] for r in fleet["sorties"])
    for v in (1, 2):
        own = json.loads((out / f"mission_px4_vehicle{v}_summary.json").read_text())
        rows = [r for r in fleet["sorties"] if r["vehicle"] == v]
        assert own["sorties"] == rows and own["photos"] == sum(r["photos"] for r in rows)
        assert all((out / f"{r['mission']}.plan").exists() for r in rows)  # names the files the pilot flies
        text = (out / f"mission_px4_vehicle{v}_summary.txt").read_text()
        assert text.startswith(f"vehicle {v} of 2:") and text.count("takes off at +") == len(rows)
        geo = json.loads((out / f"mission_vehicle{v}.geojson").read_text())
        paths = [f["properties"] for f in geo["features"] if f["properties"]["kind"] == "path"]
        assert [(p["vehicle"], p["sortie"]) for p in paths] == [(v, r["sortie"]) for r in rows]
        assert [p["start_s"] for p in paths] == [r["start_s"] for r in rows]
        kml = (out / f"mission_vehicle{v}.kml").read_text()
        assert kml.count("<LineString>") == len(rows) and "<Folder>" not in kml
    assert sum(f["properties"]["kind"] == "viewpoint" for f in json.loads((out / "mission.geojson").read_text())["features"]) \
        == fleet["photos"] == len(plan.route.order)
    kml = (out / "mission.kml").read_text()
    assert kml.count("<Folder><name>vehicle ") == 2 and kml.count("<LineString>") == len(want)


def _received(autopilot, wait_s: float = 10.0):
    deadline = time.monotonic() + wait_s
    while not autopilot.missions and time.monotonic() < deadline:
        time.sleep(0.05)
    assert autopilot.missions, "the autopilot received no mission"
    return autopilot.missions[-1][1].mission_items


def test_upload_sends_the_chosen_vehicle_and_sortie(fleet_dir, autopilot, capsys):
    out, plan = fleet_dir
    vehicle, sortie = _sorties(plan)[-1]  # the second vehicle's last sortie
    rc = main(["upload", str(out), "--vehicle", str(vehicle), "--sortie", str(sortie),
               "--connect", f"udpout:127.0.0.1:{autopilot.port}"])
    assert rc == 0
    assert f"mission_px4_vehicle{vehicle}_sortie{sortie}.plan" in capsys.readouterr().out
    wire = _received(autopilot)
    ours = read_plan(out / f"mission_px4_vehicle{vehicle}_sortie{sortie}.plan")[0]
    assert [(w.seq, w.command, w.x, w.y) for w in wire] == [(k, o.command, o.x, o.y) for k, o in enumerate(ours)]
    first = read_plan(out / "mission_px4_vehicle1_sortie1.plan")[0]
    assert [(o.x, o.y) for o in ours] != [(o.x, o.y) for o in first]  # a different mission than the default would be


@pytest.mark.parametrize("extra, message", [
    ([], "choose one with --vehicle (1, 2)"),
    (["--vehicle", "2"], "choose one with --sortie (1, 2, 3)"),
    (["--vehicle", "3", "--sortie", "1"], "--vehicle 3: the plan has vehicle(s) 1, 2"),
    (["--vehicle", "1", "--sortie", "9"], "--sortie 9: vehicle 1 flies 3 sortie(s)"),
])
def test_ambiguous_or_missing_choices_are_refused_before_sending(fleet_dir, autopilot, capsys, extra, message):
    out, plan = fleet_dir
    if message.endswith("(1, 2, 3)") or "flies 3" in message:
        n = max(k for v, k in _sorties(plan) if v == 1)
        message = message.replace("1, 2, 3", ", ".join(map(str, range(1, n + 1)))).replace("flies 3", f"flies {n}")
    rc = main(["upload", str(out), *extra, "--wait-s", "2", "--connect", f"udpout:127.0.0.1:{autopilot.port}"])
    err = capsys.readouterr().err
    assert rc == 2 and message in err and len(err.strip().splitlines()) == 1, err
    time.sleep(0.3)
    assert autopilot.missions == []


def test_a_named_file_refuses_another_vehicle(fleet_dir, capsys, peers):
    out, _ = fleet_dir
    rc = main(["upload", str(out / "mission_px4_vehicle1_sortie1.plan"), "--vehicle", "2",
               "--connect", f"udpout:127.0.0.1:{peers.free_udp_port()}"])
    err = capsys.readouterr().err
    assert rc == 2 and "vehicle 1's mission, not vehicle 2" in err and len(err.strip().splitlines()) == 1
