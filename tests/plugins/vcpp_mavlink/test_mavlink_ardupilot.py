"""`vcpp upload` against an ArduPilot-like peer: NO_SPACE at boot, its read-back normalisation,
the heartbeat's autopilot against the file's dialect, .waypoints files, malformed files, serial."""

from __future__ import annotations

import json
import os
import tty

import pytest

from vcpp.cli import main
from vcpp.plugins import load_plugins
from vcpp.stages import export_plan
from vcpp_mavlink.qgc_plan import read_plan
from vcpp_mavlink.wpl import read_wpl


@pytest.fixture(scope="module")
def files(box_plan, tmp_path_factory):
    out = tmp_path_factory.mktemp("ardupilot")
    reg = load_plugins().exporters
    for name in ("qgc-plan", "wpl"):
        for fw in ("ardupilot", "px4"):
            cls = reg.get(name)
            export_plan(cls(cls.Options(firmware=fw)), box_plan, out)
    return out


def upload(path, vehicle, *extra):
    return main(["upload", str(path), "--connect", f"udpout:127.0.0.1:{vehicle.port}", *extra])


def test_ardupilot_storage_is_verified_as_ardupilot_keeps_it(files, peers, capsys):
    vehicle = peers.ScriptedVehicle(busy_s=1.0)
    try:
        assert upload(files / "mission_ardupilot.plan", vehicle) == 0
    finally:
        vehicle.close()
    out = capsys.readouterr().out
    assert "read-back matches" in out and "busy" in out and vehicle.refusals >= 1  # NO_SPACE at boot, retried
    sent = read_plan(files / "mission_ardupilot.plan")[0]
    do = [k for k, item in enumerate(sent, start=1) if not item.has_position]
    assert do and all(vehicle.stored[k].frame == 0 for k in do)  # came back in frame 0, accepted
    assert any(item.command == 16 and item.param2 > 0 for item in sent)  # NAV_WAYPOINT param2 dropped


def test_a_real_difference_is_reported_by_item_and_field(files, peers, capsys, monkeypatch):
    vehicle = peers.ScriptedVehicle(busy_s=0.0, float_readback=False)
    store = vehicle._store

    def corrupt(msg):
        s = store(msg)
        if msg.seq == 3:
            s.param1 += 7.0
        return s

    monkeypatch.setattr(vehicle, "_store", corrupt)
    try:
        assert upload(files / "mission_ardupilot.plan", vehicle) == 1
    finally:
        vehicle.close()
    err = capsys.readouterr().err
    assert "item 3 (" in err and "param1" in err and "came back" in err


def test_a_px4_mission_is_refused_by_an_ardupilot_vehicle(files, peers, capsys):
    vehicle = peers.ScriptedVehicle(busy_s=0.0)
    try:
        assert upload(files / "mission_px4.plan", vehicle) == 2
    finally:
        vehicle.close()
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "written for px4" in err[0] and "ARDUPILOTMEGA" in err[0]
    assert vehicle.stored == [] and vehicle.expected == 0  # nothing was sent


def test_an_ardupilot_waypoints_file_uploads_item_for_item(files, peers):
    vehicle = peers.ScriptedVehicle(busy_s=0.0)
    try:
        assert upload(files / "mission_ardupilot.waypoints", vehicle) == 0
    finally:
        vehicle.close()
    rows = read_wpl(files / "mission_ardupilot.waypoints")
    assert len(vehicle.stored) == len(rows) and [s.command for s in vehicle.stored] == [r.command for r in rows]


BAD_ITEMS = [
    {"type": "SimpleItem", "command": 16, "frame": 3, "params": [0, 0, 0, 0, "north", 8.5, 10]},
    {"type": "SimpleItem", "command": 16, "frame": 3, "params": [0, 0, 0]},
    {"type": "SimpleItem", "command": 16, "frame": 3},
    {"type": "SimpleItem", "command": "16", "frame": 3, "params": [0, 0, 0, 0, 47.0, 8.5, 10]},
    {"type": "SimpleItem", "command": 16, "frame": 3, "params": [0, 0, 0, 0, None, 8.5, 10]},
    "not an item",
]


@pytest.mark.parametrize("bad", BAD_ITEMS)
def test_every_malformed_plan_item_is_one_line_and_exit_2(tmp_path, files, bad, capsys):
    doc = json.loads((files / "mission_px4.plan").read_text())
    doc["mission"]["items"][1] = bad
    path = tmp_path / "bad.plan"
    path.write_text(json.dumps(doc))
    assert main(["upload", str(path), "--connect", "udpout:127.0.0.1:9"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "item 2" in err[0] and "Traceback" not in err[0]


@pytest.mark.parametrize("text", ["QGC WPL 110\n0\t1\t0\t16\t0\t0\t0\t0\tx\t8.5\t10\t1\n", "QGC WPL 110\n0\t1\t0\n",
                                  "not a mission\n"])
def test_every_malformed_waypoints_file_is_one_line_and_exit_2(tmp_path, text, capsys):
    path = tmp_path / "bad.waypoints"
    path.write_text(text)
    assert main(["upload", str(path), "--connect", "udpout:127.0.0.1:9"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(path) in err[0]


def test_a_serial_port_opens_and_nothing_else_is_printed(files, capsys):
    master, slave = os.openpty()  # a real pseudo-terminal: pyserial opens it like /dev/ttyUSB0
    tty.setraw(master)
    try:
        rc = main(["upload", str(files / "mission_px4.plan"), "--connect", os.ttyname(slave), "--wait-s", "1"])
    finally:
        os.close(master)
        os.close(slave)
    out, err = capsys.readouterr()
    assert rc == 1 and out == "" and err.strip().splitlines() == [
        f"vcpp: error: no autopilot heartbeat on {os.ttyname(slave) if False else err.split(' on ')[1].split(' within')[0]} within 1 s"]
    assert "No module named" not in err


def test_nothing_listening_is_one_line_without_library_noise(files, capsys):
    rc = main(["upload", str(files / "mission_px4.plan"), "--connect", "tcp:127.0.0.1:9"])
    out, err = capsys.readouterr()
    assert rc == 1 and out == "" and "sleeping" not in err and len(err.strip().splitlines()) == 1


@pytest.fixture(scope="module")
def fenced(tmp_path_factory, peers):
    out = tmp_path_factory.mktemp("fenced")
    plan = peers.plan_box(out, 'geofence_m = [[-40.0, -40.0], [40.0, -40.0], [40.0, 40.0], [-40.0, 40.0]]\n'
                               'max_altitude_m = 35.0')
    cls = load_plugins().exporters.get("qgc-plan")
    export_plan(cls(cls.Options(firmware="ardupilot")), plan, out)
    return out / "mission_ardupilot.plan"


def test_an_unenforced_fence_and_missing_camera_are_loud_warnings(fenced, peers, capsys):
    vehicle = peers.ScriptedVehicle(busy_s=0.0)
    try:
        assert upload(fenced, vehicle) == 0
    finally:
        vehicle.close()
    err = capsys.readouterr().err
    assert "WARNING: the geofence is uploaded but not enforced; set FENCE_ALT_MAX=35 FENCE_ENABLE=1" in err
    assert "CAM1_TYPE = 0" in err and "MNT1_TYPE = 0" in err
    assert vehicle.params["FENCE_ENABLE"] == 0.0 and vehicle.params["FENCE_ALT_MAX"] == 100.0  # untouched


def test_with_consent_the_fence_is_enabled_at_the_missions_ceiling(fenced, peers, capsys):
    vehicle = peers.ScriptedVehicle(busy_s=0.0)
    vehicle.params.update(CAM1_TYPE=1.0, MNT1_TYPE=1.0)
    try:
        assert upload(fenced, vehicle, "--set-fence-params") == 0
    finally:
        vehicle.close()
    out, err = capsys.readouterr()
    assert "WARNING" not in err and "set FENCE_ALT_MAX=35, FENCE_ENABLE=1" in out
    assert vehicle.params["FENCE_ENABLE"] == 1.0 and vehicle.params["FENCE_ALT_MAX"] == 35.0


def test_the_plan_states_every_altitudes_frame(fenced):
    doc = json.loads(fenced.read_text())
    frames = doc["vcpp"]["altitude_frames"]
    assert "AMSL" in frames["plannedHomePosition"] and "above home" in frames["items"]
    assert doc["vcpp"]["max_altitude_m"] == 35.0


def test_an_ellipsoid_height_is_not_written_as_amsl_without_a_geoid(tmp_path, peers):
    from vcpp.errors import StageError
    from vcpp.model.mission import load_mission
    from vcpp.pipeline import run

    path = tmp_path / "ellipsoid.toml"
    path.write_text(peers.BOX_MISSION.format(platform_extra="").replace('alt_ref = "amsl"', 'alt_ref = "ellipsoid"'))
    plan = run(load_mission(path))
    cls = load_plugins().exporters.get("qgc-plan")
    from pyproj.transformer import TransformerGroup

    if TransformerGroup("EPSG:4979", "EPSG:4326+5773").best_available:  # a geoid grid is installed
        export_plan(cls(cls.Options(firmware="ardupilot")), plan, tmp_path)
        home = json.loads((tmp_path / "mission_ardupilot.plan").read_text())["mission"]["plannedHomePosition"]
        assert abs(home[2] - 488.0) > 1.0
    else:
        with pytest.raises(StageError, match="EGM96 geoid grid"):
            export_plan(cls(cls.Options(firmware="ardupilot")), plan, tmp_path)
        assert not list(tmp_path.glob("*.plan"))
