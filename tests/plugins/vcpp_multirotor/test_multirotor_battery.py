"""Battery split: sorties from home that each fit the flight-time budget, one mission file each."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from vcpp import testing
from vcpp.errors import StageError
from vcpp.model.scene import GeoOrigin, Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import parse_options
from vcpp.stages import Selection, export_plan
from vcpp_multirotor.battery import split_sorties
from vcpp_multirotor.platform import MultirotorPlatform


def test_split_is_optimal_for_the_given_order():
    # visits 0..3 in a row, 10 s apart; home is 20 s from the end visits and 30 s from the middle ones
    from_home = to_home = np.array([20.0, 30.0, 30.0, 20.0])
    between = np.array([10.0, 10.0, 10.0])
    assert split_sorties(4, from_home, to_home, between, 0.0, 1000.0) == [(0, 4)]
    assert split_sorties(4, from_home, to_home, between, 0.0, 70.0) == [(0, 4)]  # 20 + 30 + 20
    # 60 s: 0-1 (20+10+30) and 2-3 (30+10+20) = 120 s; any other feasible split takes 160 s
    assert split_sorties(4, from_home, to_home, between, 0.0, 60.0) == [(0, 2), (2, 4)]
    assert split_sorties(4, from_home, to_home, between, 5.0, 70.0) == [(0, 2), (2, 4)]  # hover counts


def test_a_viewpoint_out_of_range_is_reported():
    with pytest.raises(StageError, match="viewpoint 1 alone needs 102 s from home and back, more than the usable 60 s of a battery"):
        split_sorties(2, np.array([10.0, 50.0]), np.array([10.0, 50.0]), np.array([5.0]), 2.0, 60.0)


def ring_of_viewpoints(n=12, radius=25.0):
    angles = np.linspace(0, 2 * np.pi, n, endpoint=False)
    pos = np.column_stack([radius * np.cos(angles), radius * np.sin(angles), np.full(n, 8.0)])
    return Viewpoints.looking(pos, -pos * [1, 1, 0])


def test_a_long_tour_is_split_into_sorties_within_the_budget(tmp_path):
    box = trimesh.creation.box(extents=(10.0, 10.0, 10.0))
    box.apply_translation([0, 0, 5])
    scene = Scene(targets=(box,), ground_z_m=0.0, origin=GeoOrigin(lat_deg=60.0, lon_deg=25.0))
    vps = ring_of_viewpoints()
    opts = {"clearance_m": 2.0, "home_m": [-40.0, 0.0, 0.0], "hover_s": 3.0, "cruise_speed_m_s": 4.0}
    single = MultirotorPlatform(parse_options(MultirotorPlatform.Options, opts, "platform"))
    split = MultirotorPlatform(parse_options(MultirotorPlatform.Options, {**opts, "battery_s": 150.0}, "platform"))
    ctx = testing.context()
    sel = Selection(chosen=np.arange(len(vps)), status="heuristic")
    one = single.route(scene, vps, sel, single.travel_model(scene, vps, ctx), ctx)
    many = split.route(scene, vps, sel, split.travel_model(scene, vps, ctx), ctx)
    assert one.total_s > 150.0 and len(one.flight.sorties) == 1
    sorties = many.flight.sorties
    assert len(sorties) >= 2 and many.flight.battery_s == 150.0 and many.flight.battery_reserve == 0.2
    assert [s.visits for s in sorties] == [(a, b) for a, b in zip([0] + [s.visits[1] for s in sorties[:-1]], [s.visits[1] for s in sorties])]
    assert sorties[-1].visits[1] == len(vps)
    for s in sorties:
        assert s.duration_s <= 150.0 * (1 - 0.2) + 1e-9  # the default 20 % reserve stays unused
        assert np.allclose(s.legs[0].points_m[0], [-40, 0, 0]) and np.allclose(s.legs[-1].points_m[-1], [-40, 0, 0])
    assert len(many.legs) == len(vps) + 1  # contract legs: the sortie changes pass through home
    assert many.total_s > one.total_s


def test_each_sortie_is_its_own_mission_file(tmp_path, box_plan_split):
    from vcpp.plugins import load_plugins

    plan = box_plan_split
    n = len(plan.route.flight.sorties)
    assert n >= 2
    reg = load_plugins().exporters
    for name in ("qgc-plan", "wpl"):
        cls = reg.get(name)
        export_plan(cls(cls.Options(firmware="px4")), plan, tmp_path)
    names = sorted(p.name for p in tmp_path.iterdir())
    assert names == sorted([f"mission_px4_sortie{k}.plan" for k in range(1, n + 1)]
                           + [f"mission_px4_sortie{k}.waypoints" for k in range(1, n + 1)])
    from vcpp_mavlink.qgc_plan import read_plan

    photos = sum(sum(i.command == 2000 for i in read_plan(tmp_path / f"mission_px4_sortie{k}.plan")[0]) for k in range(1, n + 1))
    assert photos == len(plan.route.order)
