"""The clearance proof: exact distances, and exporters refusing a plan that breaks it."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import trimesh

from vcpp.errors import UnsafePlanError
from vcpp.plugins import load_plugins
from vcpp.stages import Flight, FlightLimits, FlightSortie, Leg, Route, export_plan
from vcpp_mavlink.clearance import path_clearance


def test_exact_distances_to_a_box():
    box = trimesh.creation.box(extents=(10.0, 10.0, 10.0))  # faces at +-5
    path = np.array([[7.5, -20.0, 0.0], [7.5, 20.0, 0.0],    # parallel to a face, 2.5 m out
                     [7.5, 20.0, 9.0],                        # up past the top edge
                     [-7.0, 20.0, 9.0],                       # across, 15 m from the box
                     [0.0, 0.0, 0.0]])                        # into the box
    res = path_clearance(box, path, clearance_m=2.0, search_m=20.0)
    assert res.distances_m[0] == pytest.approx(2.5, abs=1e-9)
    assert res.distances_m[1] == pytest.approx(np.hypot(2.5, 15.0), abs=1e-9)
    assert res.distances_m[2] == pytest.approx(np.hypot(4.0, 15.0), abs=1e-9)
    assert res.distances_m[3] == 0.0
    assert list(res.failing) == [3] and not res.ok


def colliding(plan):
    """The same viewpoints flown on a hand-made straight line through the middle of the box."""
    home = plan.route.home_m
    through = np.array([[-15.0, 0.0, 3.0], [15.0, 0.0, 3.0]])
    up = home + [0, 0, 3.0]
    legs = [Leg(points_m=np.vstack([home, up, through[0], through[1], plan.viewpoints.positions_m[0]]), duration_s=30.0)]
    for a, b in zip(plan.viewpoints.positions_m[:-1], plan.viewpoints.positions_m[1:]):
        legs.append(Leg(points_m=np.vstack([a, b]), duration_s=5.0))
    legs.append(Leg(points_m=np.vstack([plan.viewpoints.positions_m[-1], home]), duration_s=10.0))
    flight = Flight(sorties=(FlightSortie(visits=(0, len(plan.route.order)), legs=tuple(legs), duration_s=100.0),),
                    limits=FlightLimits(clearance_m=2.0), cruise_speed_m_s=5.0, yaw_rate_deg_s=45.0, hold_s=1.0)
    route = Route(order=plan.route.order, legs=tuple(legs), home_m=home, travel_s=100.0,
                  inspection_s=plan.route.inspection_s, flight=flight)
    return dataclasses.replace(plan, route=route)


@pytest.mark.parametrize("name", ["qgc-plan", "wpl", "flight-geojson", "flight-kml", "mission-summary"])
def test_every_flight_exporter_refuses_a_colliding_mission(name, box_plan, tmp_path):
    cls = load_plugins().exporters.get(name)
    with pytest.raises(UnsafePlanError, match=r"sortie 1 segment 2 .* passes 0\.00 m from a surface; the clearance is 2 m"):
        export_plan(cls(cls.Options()), colliding(box_plan), tmp_path)
    assert list(tmp_path.iterdir()) == []


def test_the_planned_route_keeps_the_clearance_everywhere(box_plan):
    from vcpp_mavlink.flight import plan_sorties

    path = plan_sorties(box_plan)[0].path_m
    res = path_clearance(box_plan.scene.solids, path, clearance_m=2.0)
    assert res.ok and res.min_m >= 2.0


def test_an_exporter_clearance_stricter_than_the_platform_refuses(box_plan, tmp_path):
    cls = load_plugins().exporters.get("qgc-plan")
    with pytest.raises(UnsafePlanError, match="the clearance is 6 m"):
        export_plan(cls(cls.Options(clearance_m=6.0)), box_plan, tmp_path)


@pytest.fixture(scope="module")
def written_plan(box_plan, tmp_path_factory):
    out = tmp_path_factory.mktemp("checked")
    reg = load_plugins().exporters
    for name in ("plan-json", "qgc-plan", "mission-summary"):
        cls = reg.get(name)
        export_plan(cls(cls.Options()), box_plan, out)
    return out


def test_clearance_checker_passes_the_written_plan(written_plan, tmp_path):
    from vcpp import testing

    report = testing.check_checker(load_plugins().checkers.get("clearance"), written_plan, None, tmp_path)
    assert report.passed and report.metrics["min_clearance_m"] >= 2.0 and report.metrics["paths"] == 1


def test_clearance_checker_refuses_a_hand_edited_mission(written_plan, tmp_path, capsys):
    import json

    from vcpp.cli import main

    doc = json.loads((written_plan / "mission_ardupilot.plan").read_text())
    wp = [i for i in doc["mission"]["items"] if i["command"] == 16][1]
    lat, lon = doc["mission"]["plannedHomePosition"][:2]
    home_to_box = json.loads((written_plan / "plan.json").read_text())["frame"]
    wp["params"][4:7] = [home_to_box["origin_lat_deg"], home_to_box["origin_lon_deg"], 4.0]  # the box's middle
    bad = tmp_path / "edited.plan"
    bad.write_text(json.dumps(doc))
    good = main(["check", "clearance", str(written_plan / "mission_ardupilot.plan"), "--plan", str(written_plan),
                 "-o", str(tmp_path / "good")])
    assert good == 0
    code = main(["check", "clearance", str(bad), "--plan", str(written_plan), "-o", str(tmp_path / "bad")])
    out = capsys.readouterr().out
    assert code == 1 and "check clearance: FAILED" in out and "passes 0.00 m from a surface (clearance 2 m)" in out


def with_limits(plan, **limits):
    flight = plan.route.flight
    flight = dataclasses.replace(flight, limits=dataclasses.replace(flight.limits, **limits))
    return dataclasses.replace(plan, route=dataclasses.replace(plan.route, flight=flight))


def test_exporters_refuse_flights_outside_the_altitude_band_or_the_geofence(box_plan, tmp_path):
    cls = load_plugins().exporters.get("wpl")
    low = min(vp[2] for vp in box_plan.viewpoints.positions_m)
    with pytest.raises(UnsafePlanError, match=r"m above ground, outside \[.*\] m"):
        export_plan(cls(cls.Options()), with_limits(box_plan, min_altitude_m=low + 0.5), tmp_path)
    tiny = np.array([[-3.0, -3.0], [3.0, -3.0], [3.0, 3.0], [-3.0, 3.0]])
    with pytest.raises(UnsafePlanError, match="is outside the geofence"):
        export_plan(cls(cls.Options()), with_limits(box_plan, geofence_m=tiny), tmp_path)
    assert list(tmp_path.iterdir()) == []
