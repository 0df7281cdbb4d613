"""QGC .plan, WPL 110, GeoJSON/KML and summary files, and their round trips through other tools."""

from __future__ import annotations

import json
import math

import pytest
from pymavlink import mavwp

from vcpp import testing
from vcpp.plugins import load_plugins
from vcpp.stages import export_plan
from vcpp_mavlink import items as it
from vcpp_mavlink.qgc_plan import read_plan
from vcpp_mavlink.wpl import read_wpl

EXPORTERS = ("qgc-plan", "wpl", "flight-geojson", "flight-kml", "mission-summary")


@pytest.fixture(scope="module")
def written(box_plan, tmp_path_factory):
    out = tmp_path_factory.mktemp("files")
    reg = load_plugins().exporters
    for fw in ("ardupilot", "px4"):
        for name in EXPORTERS:
            cls = reg.get(name)
            export_plan(cls(cls.Options(firmware=fw)), box_plan, out)
    return out


@pytest.mark.parametrize("name", EXPORTERS)
def test_exporters_pass_the_conformance_checks(name, box_plan, tmp_path):
    testing.check_exporter(load_plugins().exporters.get(name), box_plan, tmp_path)


def test_plan_file_schema(written):
    doc = json.loads((written / "mission_ardupilot.plan").read_text())
    assert (doc["fileType"], doc["version"]) == ("Plan", 1) and "groundStation" in doc
    m = doc["mission"]
    assert (m["version"], m["firmwareType"], m["vehicleType"]) == (2, 3, 2)
    assert m["cruiseSpeed"] == m["hoverSpeed"] == 4.0 and len(m["plannedHomePosition"]) == 3
    for i, item in enumerate(m["items"]):
        assert set(item) == {"type", "command", "frame", "params", "autoContinue", "doJumpId",
                             "Altitude", "AltitudeMode", "AMSLAltAboveTerrain"}
        assert item["type"] == "SimpleItem" and item["doJumpId"] == i + 1 and len(item["params"]) == 7
    assert doc["geoFence"] == {"version": 2, "circles": [], "polygons": []}
    assert doc["rallyPoints"] == {"version": 2, "points": []}
    px4 = json.loads((written / "mission_px4.plan").read_text())["mission"]
    gimbal = next(x for x in px4["items"] if x["command"] == it.GIMBAL_PITCHYAW)
    assert gimbal["params"][2] is None and gimbal["params"][3] is None  # NaN -> null
    assert px4["firmwareType"] == 12


def test_plan_and_wpl_read_back_to_the_same_items(written, box_plan):
    from vcpp_mavlink.bundle import FlightOptions, flight_bundle

    for fw in ("ardupilot", "px4"):
        items = flight_bundle(box_plan, FlightOptions(firmware=fw)).items[0]
        assert _same(read_plan(written / f"mission_{fw}.plan")[0], items)
        wpl = read_wpl(written / f"mission_{fw}.waypoints")
        assert _same(wpl[1:] if fw == "ardupilot" else wpl, items)


def test_pymavlink_loads_our_wpl_with_the_same_items(written):
    for fw in ("ardupilot", "px4"):
        ours = read_wpl(written / f"mission_{fw}.waypoints")
        loader = mavwp.MAVWPLoader()
        assert loader.load(str(written / f"mission_{fw}.waypoints")) == len(ours)
        for seq, mine in enumerate(ours):
            w = loader.wp(seq)
            assert (w.seq, w.command, w.frame, w.autocontinue) == (seq, mine.command, mine.frame, mine.autocontinue)
            for a, b in zip((w.param1, w.param2, w.param3, w.param4), mine.params):
                assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, abs=1e-6)
            if mine.has_position:
                assert (w.x, w.y, w.z) == pytest.approx((mine.lat_deg, mine.lon_deg, mine.z), abs=1e-7)
    first = mavwp.MAVWPLoader()
    first.load(str(written / "mission_ardupilot.waypoints"))
    assert first.wp(0).frame == it.FRAME_GLOBAL and first.wp(1).command == it.NAV_TAKEOFF  # home at seq 0


def test_mavsdk_imports_our_plan_files_with_the_same_items(written, autopilot):
    from mavsdk import ComponentType, Configuration, Mavsdk
    from mavsdk.plugins.mission_raw import MissionRaw

    gcs = Mavsdk(Configuration.create_with_component_type(ComponentType.GROUND_STATION))
    try:
        assert int(gcs.add_any_connection(f"udpout://127.0.0.1:{autopilot.port}")) == 0
        system = gcs.first_autopilot(10.0)
        assert system is not None
        raw = MissionRaw(system)
        for fw in ("ardupilot", "px4"):
            ours = read_plan(written / f"mission_{fw}.plan")[0]
            imported = raw.import_qgroundcontrol_mission(str(written / f"mission_{fw}.plan")).mission_items
            assert len(imported) == len(ours)
            for seq, (m, o) in enumerate(zip(imported, ours)):
                assert (m.seq, m.command, m.frame, m.x, m.y) == (seq, o.command, o.frame, o.x, o.y)
                for a, b in zip((m.param1, m.param2, m.param3, m.param4, m.z), (*o.params, o.z)):
                    assert (math.isnan(a) and math.isnan(b)) or a == pytest.approx(b, abs=1e-5)
        raw.destroy()
    finally:
        gcs.destroy()


def test_map_files_and_summary(written, box_plan):
    geo = json.loads((written / "mission.geojson").read_text())
    kinds = [f["properties"]["kind"] for f in geo["features"]]
    assert kinds.count("path") == 1 and kinds.count("viewpoint") == len(box_plan.route.order)
    line = geo["features"][0]["geometry"]["coordinates"]
    assert line[0] == line[-1] and line[0][2] == 0.0  # starts and ends on the ground at home
    kml = (written / "mission.kml").read_text()
    assert kml.count("<Placemark>") == 1 + len(box_plan.route.order)
    s = json.loads((written / "mission_px4_summary.json").read_text())
    assert s["batteries"] == 1 and s["photos"] == len(box_plan.route.order)
    assert s["min_clearance_m"] >= s["clearance_m"] == 2.0
    assert s["distance_m"] == pytest.approx(box_plan.route.path_length_m, rel=0.05)


def _same(a, b) -> bool:
    if len(a) != len(b):
        return False
    for x, y in zip(a, b):
        if (x.command, x.frame, x.x, x.y, x.autocontinue) != (y.command, y.frame, y.x, y.y, y.autocontinue):
            return False
        for p, q in zip((*x.params, x.z), (*y.params, y.z)):
            if not ((math.isnan(p) and math.isnan(q)) or abs(p - q) <= 1e-6):
                return False
    return True
