"""`vcpp upload` against real MAVLink peers on 127.0.0.1 (MAVSDK's MissionRawServer autopilot,
a lossy relay in front of it, and a scripted older-ArduPilot peer)."""

from __future__ import annotations

import math
import time
import re

import numpy as np
import pytest

from vcpp.cli import main
from vcpp.plugins import load_plugins
from vcpp.stages import export_plan
from vcpp_mavlink.link import LinkError, VehicleLink
from vcpp_mavlink.qgc_plan import read_plan
from vcpp_mavlink.source import load_source
from vcpp_mavlink.transfer import Timing
from vcpp_mavlink.uploader import fence_items, send_and_verify
from vcpp_mavlink.verify import mismatches


@pytest.fixture(scope="module")
def plan_dir(box_plan, tmp_path_factory):
    out = tmp_path_factory.mktemp("upload")
    cls = load_plugins().exporters.get("qgc-plan")
    for fw in ("ardupilot", "px4"):
        export_plan(cls(cls.Options(firmware=fw)), box_plan, out)
    return out


def received(autopilot, wait_s: float = 10.0):
    # MAVSDK reports the incoming mission from its own thread, possibly just after our final ACK
    deadline = time.monotonic() + wait_s
    while not autopilot.missions and time.monotonic() < deadline:
        time.sleep(0.05)
    assert autopilot.missions, "the autopilot received no mission"
    result, plan = autopilot.missions[-1]
    return plan.mission_items


def assert_same(wire, ours):
    assert len(wire) == len(ours)
    for seq, (w, o) in enumerate(zip(wire, ours)):
        assert (w.seq, w.command, w.frame, w.x, w.y) == (seq, o.command, o.frame, o.x, o.y)
        for a, b in zip((w.param1, w.param2, w.param3, w.param4, w.z), (*o.params, o.z)):
            assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, abs=1e-5)


def test_px4_upload_is_accepted_and_read_back(plan_dir, autopilot, capsys):
    rc = main(["upload", str(plan_dir), "--firmware", "px4", "--connect", f"udpout:127.0.0.1:{autopilot.port}"])
    assert rc == 0
    assert "read-back matches" in capsys.readouterr().out
    assert_same(received(autopilot), read_plan(plan_dir / "mission_px4.plan")[0])


def test_upload_over_tcp(plan_dir, tcp_autopilot):
    rc = main(["upload", str(plan_dir), "--firmware", "px4", "--connect", f"tcp:127.0.0.1:{tcp_autopilot.port}"])
    assert rc == 0
    assert_same(received(tcp_autopilot), read_plan(plan_dir / "mission_px4.plan")[0])


def test_ardupilot_upload_puts_home_at_item_0(plan_dir, autopilot):
    rc = main(["upload", str(plan_dir / "mission_ardupilot.plan"), "--connect", f"udpout:127.0.0.1:{autopilot.port}"])
    assert rc == 0
    wire = received(autopilot)
    items, doc = read_plan(plan_dir / "mission_ardupilot.plan")
    lat, lon, alt = doc["mission"]["plannedHomePosition"]
    assert (wire[0].command, wire[0].frame, wire[0].x, wire[0].y) == (16, 0, round(lat * 1e7), round(lon * 1e7))
    assert wire[0].z == pytest.approx(alt, abs=0.01)
    assert len(wire) == len(items) + 1
    assert_same([_renumbered(w, k) for k, w in enumerate(wire[1:])], items)


def test_upload_of_a_mission_file_plans_it_first(tmp_path, autopilot, peers):
    peers.plan_box(tmp_path)  # writes box.toml
    rc = main(["upload", str(tmp_path / "box.toml"), "--firmware", "px4", "--connect", f"udpout:127.0.0.1:{autopilot.port}"])
    assert rc == 0
    src = load_source(tmp_path / "box.toml", "px4", 1)
    assert_same(received(autopilot), src.mission)


def test_geofence_is_uploaded_and_verified_too(autopilot, plan_dir):
    src = load_source(plan_dir, "px4", 1)
    fence = fence_items([(47.3970, 8.5440), (47.3985, 8.5440), (47.3985, 8.5470), (47.3970, 8.5470)])
    link = VehicleLink(f"udpout:127.0.0.1:{autopilot.port}", wait_s=10)
    try:
        report = send_and_verify(link, src.mission, "px4", fence)
    finally:
        link.close()
    assert (report.mission_items, report.fence_items) == (len(src.mission), 4)


def test_mavsdk_mission_raw_client_uploads_our_items(plan_dir, autopilot):
    from mavsdk import ComponentType, Configuration, Mavsdk
    from mavsdk.plugins.mission_raw import MissionRaw

    ours = read_plan(plan_dir / "mission_px4.plan")[0]
    gcs = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    try:
        gcs.add_any_connection(f"udpout://127.0.0.1:{autopilot.port}")
        raw = MissionRaw(gcs.first_autopilot(10.0))
        raw.upload_mission(raw.import_qgroundcontrol_mission(str(plan_dir / "mission_px4.plan")).mission_items)
        assert_same(received(autopilot), ours)
        raw.destroy()
    finally:
        gcs.destroy()
    link = VehicleLink(f"udpout:127.0.0.1:{autopilot.port}", wait_s=10)  # and our downloader reads it back
    try:
        from vcpp_mavlink.transfer import download

        assert mismatches(ours, download(link), "px4") == []
    finally:
        link.close()


def test_older_ardupilot_messages_and_its_own_home_are_handled(plan_dir, peers):
    vehicle = peers.ScriptedVehicle()
    try:
        rc = main(["upload", str(plan_dir / "mission_ardupilot.plan"), "--connect", f"udpout:127.0.0.1:{vehicle.port}"])
        assert rc == 0
        assert len(vehicle.stored) == len(read_plan(plan_dir / "mission_ardupilot.plan")[0]) + 1
    finally:
        vehicle.close()


def test_a_refused_item_is_named_with_the_nack_code(plan_dir, capsys, peers):
    vehicle = peers.ScriptedVehicle(nack_at=4, nack=6)  # MAV_MISSION_INVALID_PARAM1
    try:
        rc = main(["upload", str(plan_dir / "mission_ardupilot.plan"), "--connect", f"udpout:127.0.0.1:{vehicle.port}"])
    finally:
        vehicle.close()
    assert rc == 1
    err = capsys.readouterr().err
    assert "mission upload refused at item 4" in err and "MAV_MISSION_INVALID_PARAM1" in err


def test_no_vehicle_is_a_clear_failure(plan_dir, capsys, peers):
    rc = main(["upload", str(plan_dir), "--firmware", "px4", "--wait-s", "1",
               "--connect", f"udpout:127.0.0.1:{peers.free_udp_port()}"])
    assert rc == 1
    assert "no autopilot heartbeat" in capsys.readouterr().err


@pytest.mark.slow
def test_upload_through_a_lossy_link_completes_or_fails_clearly(autopilot, box_plan, peers):
    # take-off, speed, the first three shots and RTL: MAVSDK's server re-requests a lost item only
    # after seconds (it ignores the resent previous item), so a short mission keeps this test short
    full = load_source_items(box_plan)
    src_items = full[:11] + full[-1:]
    relay = peers.LossyRelay(autopilot.port, np.random.default_rng(11), drop=0.2, delay=0.2)
    try:
        link = VehicleLink(f"udpout:127.0.0.1:{relay.port}", wait_s=10)
        try:
            report = send_and_verify(link, src_items, "px4", timing=Timing(timeout_s=0.3, retries=10))
            assert_same(received(autopilot), src_items)  # completed: exactly our mission arrived
            assert report.mission_items == len(src_items)
            print(f"lossy upload completed: {report.notes}")
        except LinkError as exc:  # or failed, saying where and why
            print(f"lossy upload failed clearly: {exc}")
            assert re.search(r"item \d+", str(exc)) and re.search(r"timeout|refused|never arrived|differs", str(exc))
        finally:
            link.close()
    finally:
        relay.close()
    assert relay.stats["dropped"] > 0 and relay.stats["delayed"] > 0


def _renumbered(w, seq):
    w.seq = seq
    return w


def load_source_items(plan):
    from vcpp_mavlink.bundle import FlightOptions, flight_bundle

    return flight_bundle(plan, FlightOptions(firmware="px4")).items[0]


def test_a_plan_with_a_geofence_uploads_the_fence_first(tmp_path, autopilot, peers, capsys):
    plan = peers.plan_box(tmp_path, 'geofence_m = [[-40.0, -40.0], [40.0, -40.0], [40.0, 40.0], [-40.0, 40.0]]')
    cls = load_plugins().exporters.get("qgc-plan")
    export_plan(cls(cls.Options(firmware="px4")), plan, tmp_path)
    fence = read_plan(tmp_path / "mission_px4.plan")[1]["geoFence"]["polygons"][0]["polygon"]
    assert len(fence) == 4
    rc = main(["upload", str(tmp_path / "mission_px4.plan"), "--connect", f"udpout:127.0.0.1:{autopilot.port}"])
    assert rc == 0 and "and 4 fence vertices" in capsys.readouterr().out
    assert_same(received(autopilot), read_plan(tmp_path / "mission_px4.plan")[0])
