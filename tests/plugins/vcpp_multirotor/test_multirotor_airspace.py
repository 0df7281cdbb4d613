"""Where the multirotor may be: altitude band, geofence, exact clearance, inside solids."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcpp import testing
from vcpp.errors import MissionError
from vcpp.model.scene import GeoOrigin, Scene
from vcpp.options import parse_options
from vcpp.plugins import load_plugins
from vcpp_multirotor.platform import MultirotorPlatform


def platform(**options):
    return MultirotorPlatform(parse_options(MultirotorPlatform.Options, options, "platform"))


def box_scene(extents=(10.0, 10.0, 10.0)) -> Scene:
    box = trimesh.creation.box(extents=extents)
    box.apply_translation([0, 0, extents[2] / 2])  # on the ground, faces at x, y = +-5, top at 10
    return Scene(targets=(box,), ground_z_m=0.0, origin=GeoOrigin(lat_deg=47.0, lon_deg=8.0))


def test_the_platform_passes_the_conformance_checks():
    registries = load_plugins().registries
    testing.check_platform(registries["platforms"].get("multirotor"), testing.small_problem(registries))


def test_clearance_is_exact_at_the_boundary():
    scene = box_scene()
    p = platform(clearance_m=2.0, min_altitude_m=1.0, position_error_m=0.0)
    pts = np.array([[6.9, 0, 5], [7.1, 0, 5],         # 1.9 m and 2.1 m from a wall
                    [0, 0, 11.9], [0, 0, 12.1],       # above the roof
                    [6.0, 6.0, 5.0], [6.5, 6.5, 5.0],  # off the vertical edge: 1.41 m, 2.12 m
                    [0.0, 0.0, 5.0]])                 # inside the box
    assert p.admissible(scene, pts).tolist() == [False, True, False, True, False, True, False]


def test_the_position_error_widens_the_clearance():
    scene = box_scene()
    p = platform(clearance_m=2.0, min_altitude_m=1.0, position_error_m=0.5)
    pts = np.array([[7.4, 0, 5], [7.6, 0, 5], [0, 0, 12.4], [0, 0, 12.6]])  # 2.4 / 2.6 m from a face
    assert p.admissible(scene, pts).tolist() == [False, True, False, True]


def test_altitude_band_and_geofence_filter():
    scene = box_scene()
    p = platform(clearance_m=1.0, min_altitude_m=3.0, max_altitude_m=20.0,
                 geofence_m=[[-20.0, -20.0], [20.0, -20.0], [20.0, 20.0], [-20.0, 20.0]])
    pts = np.array([[15, 0, 2.9], [15, 0, 3.1], [15, 0, 19.9], [15, 0, 20.1], [19.9, 0, 10], [20.1, 0, 10]])
    assert p.admissible(scene, pts).tolist() == [False, True, True, False, True, False]


def test_geofence_in_latitude_longitude():
    from vcpp.geo import LocalFrame

    scene = box_scene()
    frame = LocalFrame(scene.origin)
    ring = frame.to_geodetic(np.array([[-30.0, -30, 0], [30, -30, 0], [30, 30, 0], [-30, 30, 0]]))
    p = platform(geofence_latlon_deg=[[float(a), float(b)] for a, b, _ in ring])
    assert p.admissible(scene, np.array([[29.0, 0, 5], [31.0, 0, 5]])).tolist() == [True, False]


def test_candidates_are_filtered_before_visibility():
    from vcpp.model.viewpoints import Viewpoints

    scene = box_scene()
    vps = Viewpoints.looking(np.array([[8.0, 0, 5], [5.5, 0, 5], [8, 0, 0.5]]), np.array([[-1.0, 0, 0]] * 3))
    keep = platform(clearance_m=2.0, min_altitude_m=1.0).filter(scene, vps, testing.context())
    assert keep.tolist() == [True, False, False]


@pytest.mark.parametrize("table, key", [({"cruise_speed_m_s": 0}, "cruise_speed_m_s"),
                                        ({"min_altitude_m": 50, "max_altitude_m": 40}, "min_altitude_m"),
                                        ({"geofence_m": [[0, 0], [1, 1]]}, "geofence_m"),
                                        ({"battery_s": -5}, "battery_s"),
                                        ({"home_m": [0, 0, 0], "home_latlon_deg": [47, 8]}, "home_m")])
def test_impossible_options_name_the_key(table, key):
    with pytest.raises(MissionError, match=key):
        parse_options(MultirotorPlatform.Options, table, "platform")
