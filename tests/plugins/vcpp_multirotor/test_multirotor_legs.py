"""Collision-free legs: straight when clear, detours around or over buildings, lazy travel costs."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcpp import testing
from vcpp.model.scene import GeoOrigin, Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import parse_options
from vcpp.stages import Selection
from vcpp_multirotor.platform import MultirotorPlatform
from vcpp_multirotor.timing import Speeds


def platform(**options):
    return MultirotorPlatform(parse_options(MultirotorPlatform.Options, options, "platform"))


def building(center, extents) -> trimesh.Trimesh:
    b = trimesh.creation.box(extents=extents)
    b.apply_translation([center[0], center[1], extents[2] / 2])
    return b


def exact_min_distance(mesh, path):
    """Independent check: exact segment-triangle distances (the exporters' own proof)."""
    from vcpp_mavlink.clearance import path_clearance

    return path_clearance(mesh, path, clearance_m=0.0, search_m=50.0).min_m


@pytest.fixture(scope="module")
def street():
    """Two viewpoints on opposite sides of a 20 x 20 x 12 m building, low down."""
    scene = Scene(targets=(building((0, 0), (20.0, 20.0, 12.0)),), ground_z_m=0.0,
                  origin=GeoOrigin(lat_deg=60.17, lon_deg=24.94))
    vps = Viewpoints.looking(np.array([[-16.0, 0, 4], [16.0, 0, 4], [-16.0, 5.0, 4]]),
                             np.array([[1.0, 0, 0], [-1.0, 0, 0], [1.0, 0, 0]]))
    return scene, vps


def test_a_straight_leg_through_a_building_becomes_a_detour(street):
    scene, vps = street
    p = platform(clearance_m=3.0, home_m=[-30.0, -30.0, 0.0], min_altitude_m=2.0, max_altitude_m=60.0)
    travel = p.travel_model(scene, vps, testing.context())
    path = travel.leg_points(0, 1)
    straight = np.linalg.norm(vps.positions_m[1] - vps.positions_m[0])
    length = np.sum(np.linalg.norm(np.diff(path, axis=0), axis=1))
    assert len(path) > 2 and length > straight
    assert exact_min_distance(scene.solids, path) >= 3.0
    # a detour around the corners (26 + 2*13 m) or over the roof (15 m up, 32 m, 15 m down) is near-shortest
    assert length < 1.25 * (2 * np.hypot(16 - 13, 13) + 26)
    assert travel.travel_s(np.array([0]), np.array([1]))[0] > travel.lower_bound_s(np.array([0]), np.array([1]))[0]


def test_a_clear_leg_stays_straight_and_costs_its_flown_time(street):
    scene, vps = street
    p = platform(clearance_m=3.0, home_m=[-30.0, -30.0, 0.0])
    travel = p.travel_model(scene, vps, testing.context())
    assert len(travel.leg_points(0, 2)) == 2
    a, b = np.array([0, 2]), np.array([2, 0])
    flown = travel.travel_s(a, b)
    assert np.all(flown > travel.lower_bound_s(a, b))  # accelerating and stopping take time
    k = travel.kinematics
    straight = k.path_s(travel.leg_points(0, 2))
    turn = k.turn_s(abs((travel.headings[2] - travel.headings[0] + 180) % 360 - 180))
    assert np.allclose(flown, max(straight, turn))


def test_travel_is_lazy_and_cached(street):
    scene, vps = street
    travel = platform(clearance_m=3.0).travel_model(scene, vps, testing.context())
    assert travel.exact_calls == 0
    lb = travel.lower_bound_s(np.arange(3)[:, None], np.arange(3)[None, :])
    assert lb.shape == (3, 3) and travel.exact_calls == 0
    travel.travel_s(np.array([0, 1, 0]), np.array([1, 0, 1]))
    assert travel.exact_calls == 1  # one leg planned, reused both ways


def test_the_route_keeps_the_clearance_and_starts_with_a_vertical_takeoff(street):
    scene, vps = street
    p = platform(clearance_m=3.0, home_m=[-30.0, -30.0, 0.0])
    travel = p.travel_model(scene, vps, testing.context())
    route = p.route(scene, vps, Selection(chosen=np.array([0, 1, 2]), status="heuristic"), travel, testing.context())
    assert len(route.legs) == 4
    first, last = route.legs[0].points_m, route.legs[-1].points_m
    assert np.allclose(first[0], [-30, -30, 0]) and np.allclose(first[1][:2], [-30, -30]) and first[1][2] > 0
    assert np.allclose(last[-1], [-30, -30, 0])
    full = np.vstack([route.legs[0].points_m] + [leg.points_m[1:] for leg in route.legs[1:]])
    assert exact_min_distance(scene.solids, full[1:-1]) >= 3.0
    assert route.flight.limits.clearance_m == 3.0 and len(route.flight.sorties) == 1
    assert route.travel_s == pytest.approx(sum(leg.duration_s for leg in route.legs))


def test_segment_time_uses_the_slower_of_horizontal_and_vertical():
    s = Speeds(cruise_m_s=5.0, climb_m_s=2.0, descent_m_s=1.0, yaw_rate_deg_s=30.0)
    a = np.zeros(3)
    assert s.segment_s(a, np.array([10.0, 0, 0])) == pytest.approx(2.0)
    assert s.segment_s(a, np.array([0, 0, 10.0])) == pytest.approx(5.0)
    assert s.segment_s(np.array([0, 0, 10.0]), a) == pytest.approx(10.0)
    assert s.segment_s(a, np.array([30.0, 0, 4.0])) == pytest.approx(6.0)


def test_no_way_through_is_reported(street):
    from vcpp.errors import StageError

    scene, vps = street
    wall = Scene(targets=(building((0, 0), (20.0, 400.0, 30.0)),), ground_z_m=0.0)
    p = platform(clearance_m=3.0, max_altitude_m=25.0, home_m=[-30.0, -30.0, 0.0],
                 geofence_m=[[-60, -60], [60, -60], [60, 60], [-60, 60]])
    travel = p.travel_model(wall, vps, testing.context())
    with pytest.raises(StageError, match="no collision-free path from candidate 0 to candidate 1"):
        travel.require_leg(0, 1)


def test_deep_points_skip_edge_tests_without_changing_the_path(street):
    scene, vps = street
    a, b = vps.positions_m[0], vps.positions_m[1]
    paths, checks = [], []
    for deep in (True, False):
        p = platform(clearance_m=3.0, home_m=[-30.0, -30.0, 0.0])
        planner = p.airspace(scene).planner(np.vstack([vps.positions_m, [[-30.0, -30.0, 0.0]]]))
        if not deep:
            planner.roadmap.point_deep = None
        before = planner.collider.segment_checks
        paths.append(planner.connect(a, b))
        checks.append(planner.collider.segment_checks - before)
    assert np.allclose(paths[0], paths[1])
    assert checks[0] < checks[1]  # fewer capsule tests (each deep point costs one sphere test)


def test_a_detours_corners_keep_the_clearance_plus_their_cut_or_are_stops(street):
    from vcpp_mavlink.clearance import path_clearance

    scene, vps = street
    p = platform(clearance_m=3.0, home_m=[-30.0, -30.0, 0.0], min_altitude_m=2.0, max_altitude_m=60.0)
    travel = p.travel_model(scene, vps, testing.context())
    path = travel.leg_points(0, 1)
    cuts, stops = np.array(travel.corner_cuts_m(0, 1)), np.array(travel.corner_stops(0, 1))
    assert len(cuts) == len(path) and cuts[0] == cuts[-1] == 0.0 and not stops[0] and not stops[-1]
    d = path_clearance(scene.solids, path, 3.0, search_m=50.0).distances_m
    need = 3.0 + p.options.position_error_m + np.maximum(cuts[:-1], cuts[1:])
    assert np.all(d >= need - 1e-6)  # every segment keeps clearance + position error + corner cut
    for i in np.flatnonzero(~stops[1:-1]) + 1:  # a corner flown through is cut by a positive amount
        assert 0 < cuts[i] <= travel.kinematics.corner_cut_bound_m()
    k = travel.kinematics
    assert travel.leg_s(0, 1) == pytest.approx(max(k.path_s(path, stops), k.turn_s(
        abs((travel.headings[1] - travel.headings[0] + 180) % 360 - 180))))


def test_a_corner_that_may_not_be_cut_is_a_stop_with_a_hold():
    from vcpp_multirotor.timing import ARDUCOPTER, CORNER_HOLD_S, Kinematics

    k = Kinematics(speeds=Speeds(cruise_m_s=5.0, climb_m_s=2.5, descent_m_s=1.5, yaw_rate_deg_s=45.0), **ARDUCOPTER)
    pts = np.array([[0, 0, 5], [20, 0, 5], [20, 20, 5]], float)
    through, stopped = k.path_s(pts), k.path_s(pts, np.array([False, True, False]))
    assert stopped == pytest.approx(2 * k.path_s(pts[:2]) + CORNER_HOLD_S) and stopped > through
    assert k.corner_cut_m(*pts) > 0 and k.corner_cut_m(pts[0], pts[1], 2 * pts[1] - pts[0]) == 0.0
