"""Several vehicles: the min-max split against brute force, deconfliction against an independent
simulation of the timed tracks, and the three-vehicle mission's exported missions."""

from __future__ import annotations

import itertools
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from vcpp.errors import MissionError
from vcpp.options import parse_options
from vcpp.stages import HOME, Leg
from vcpp_multirotor.fleet import FleetOptions, deconflict, minmax_split, timed_legs
from vcpp_multirotor.timing import Speeds

ROOT = Path(__file__).resolve().parents[3]
MISSION = ROOT / "missions" / "33_village_fleet_three_vehicles.toml"


class _Straight:
    """A travel model on straight lines (the lower bound the split works on)."""

    def __init__(self, points, home):
        self.points = np.vstack([points, home])
        self.speeds = Speeds(cruise_m_s=2.0, climb_m_s=1.0, descent_m_s=1.0, yaw_rate_deg_s=90.0)

    def lower_bound_s(self, a, b):
        a, b = np.broadcast_arrays(np.asarray(a, int), np.asarray(b, int))
        return np.where(a == b, 0.0, self.speeds.segment_s(self.points[a], self.points[b]))


def _brute_force(order, travels, hover_s):
    """min over rotations, cut points and vehicle orders of the longest vehicle time."""
    n, k = len(order), len(travels)
    best = np.inf
    for r in range(n):
        seq = np.roll(order, -r)
        for cuts in itertools.combinations_with_replacement(range(n + 1), k - 1):
            bounds = [0, *cuts, n]
            for perm in itertools.permutations(range(k)):
                worst = 0.0
                for j, a, b in zip(perm, bounds[:-1], bounds[1:]):
                    if b > a:
                        path = np.concatenate([[HOME], seq[a:b], [HOME]])
                        worst = max(worst, float(travels[j].lower_bound_s(path[:-1], path[1:]).sum()) + hover_s * (b - a))
                best = min(best, worst)
    return best


def _longest(stretches, travels, hover_s):
    worst = 0.0
    for j, s in enumerate(stretches):
        if len(s):
            path = np.concatenate([[HOME], s, [HOME]])
            worst = max(worst, float(travels[j].lower_bound_s(path[:-1], path[1:]).sum()) + hover_s * len(s))
    return worst


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_minmax_split_matches_brute_force_on_the_tour(seed):
    rng = np.random.default_rng(seed)
    points = np.column_stack([rng.uniform(-60, 60, (8, 2)), np.full(8, 10.0)])
    homes = [np.array([-70.0, 0, 0]), np.array([70.0, 0, 0]), np.array([0, 70.0, 0])]
    travels = [_Straight(points, h) for h in homes]
    order = np.arange(8)
    stretches = minmax_split(order, travels, hover_s=2.0)
    assert sorted(np.concatenate(stretches).tolist()) == list(range(8))  # every viewpoint, once
    got, best = _longest(stretches, travels, 2.0), _brute_force(order, travels, 2.0)
    assert got == pytest.approx(best, rel=1e-6)
    single = _longest([order, order[:0], order[:0]], travels, 2.0)
    assert got < single / 1.5  # three vehicles really share the work


def _simulate(legs_by_sortie, hover_s):
    """Independent timed track: cumulative time at each polyline vertex, np.interp between."""
    times, points = [], []
    for start_s, legs in legs_by_sortie:
        t = start_s
        for i, leg in enumerate(legs):
            pts = np.asarray(leg.points_m, float)
            length = np.r_[0.0, np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))]
            frac = length / length[-1] if length[-1] > 0 else np.linspace(0, 1, len(pts))
            times += list(t + frac * leg.duration_s)
            points += list(pts)
            t += leg.duration_s
            if i < len(legs) - 1:
                times.append(t + hover_s)
                points.append(pts[-1])
                t += hover_s
    return np.array(times), np.array(points)


def _position(track, t):
    times, points = track
    return np.column_stack([np.interp(t, times, points[:, d]) for d in range(3)])


def test_deconfliction_holds_a_vehicle_whose_path_crosses_another_at_the_same_time():
    # two vehicles fly through the same point at the same time if they both start at 0
    a = (Leg(points_m=np.array([[-50.0, 0, 10], [50.0, 0, 10]]), duration_s=20.0),)
    b = (Leg(points_m=np.array([[0.0, -50, 10], [0.0, 50, 10]]), duration_s=20.0),)
    tracks = [timed_legs(a, 0.0, 0.0), timed_legs(b, 0.0, 0.0)]
    starts = deconflict(tracks, separation_m=10.0)
    assert starts[0] == 0.0 and starts[1] > 0.0
    sim = [_simulate([(s, legs)], 0.0) for s, legs in zip(starts, (a, b))]
    t = np.arange(0.0, 60.0, 0.05)
    gap = np.linalg.norm(_position(sim[0], t) - _position(sim[1], t), axis=1)
    assert gap.min() >= 10.0
    starts = deconflict(tracks, separation_m=10.0, speed_m_s=5.0)  # with the margin between samples
    sim = [_simulate([(s, legs)], 0.0) for s, legs in zip(starts, (a, b))]
    gap = np.linalg.norm(_position(sim[0], t) - _position(sim[1], t), axis=1)
    assert gap.min() >= 10.0
    assert deconflict(tracks, separation_m=0.0) == [0.0, 0.0]


@pytest.mark.parametrize("table, message", [
    ({"vehicles": 3, "homes_m": [[0, 0, 0], [20, 0, 0]]}, "homes_m: 3 vehicles need 3 take-off points"),
    ({"vehicles": 2, "homes_m": [[0, 0, 0], [3, 0, 0]], "separation_m": 5.0}, "closer than separation_m = 5 m"),
    ({"vehicles": 0}, "vehicles: must be >= 1"),
])
def test_impossible_fleets_are_rejected(table, message):
    with pytest.raises(MissionError, match=message):
        parse_options(FleetOptions, table, "platform")


@pytest.fixture(scope="module")
def fleet_plan(tmp_path_factory):
    out = tmp_path_factory.mktemp("fleet") / "plan"
    run = subprocess.run([sys.executable, "-m", "vcpp.cli", "plan", str(MISSION), "-o", str(out)],
                         capture_output=True, text=True, timeout=600)
    assert run.returncode == 0, run.stderr[-2000:]
    return out, run.stdout


@pytest.mark.slow
def test_three_vehicle_mission_meets_coverage_and_shares_the_time(fleet_plan):
    out, stdout = fleet_plan
    doc = json.loads((out / "plan.json").read_text())
    fleet = doc["platform"]["fleet"]
    assert len(fleet["vehicles"]) == 3 and all(v["viewpoints"] > 0 for v in fleet["vehicles"])
    assert doc["coverage"]["met"]
    # the longest vehicle against one vehicle flying everything, divided by k
    ratio = fleet["longest_vehicle_s"] / fleet["single_vehicle_s_per_vehicle"]
    print(f"longest vehicle {fleet['longest_vehicle_s']:.0f} s, single vehicle / 3 = "
          f"{fleet['single_vehicle_s_per_vehicle']:.0f} s, ratio {ratio:.2f}")
    assert fleet["longest_vehicle_s"] < fleet["single_vehicle_s"] and ratio < 2.0
    assert fleet["min_separation_m"] >= fleet["separation_m"]


@pytest.mark.slow
def test_every_exported_mission_passes_the_clearance_checker(fleet_plan):
    out, _ = fleet_plan
    plans = sorted(out.glob("mission_ardupilot_vehicle*.plan"))
    wpls = sorted(out.glob("mission_px4_vehicle*.waypoints"))
    assert {p.name.split("_")[2].split(".")[0] for p in plans} == {"vehicle1", "vehicle2", "vehicle3"}
    assert len(wpls) == len(plans)
    for path in [*plans, *wpls]:
        run = subprocess.run([sys.executable, "-m", "vcpp.cli", "check", "clearance", str(path), "--plan", str(out)],
                             capture_output=True, text=True, timeout=120)
        assert run.returncode == 0 and "passed" in run.stdout, (path.name, run.stdout, run.stderr)
    homes = {json.loads(p.read_text())["mission"]["plannedHomePosition"][1] for p in plans}
    assert len(homes) == 3  # each vehicle's mission starts from its own take-off point


@pytest.mark.slow
def test_simulated_timed_tracks_of_the_mission_keep_the_separation(fleet_plan):
    out, _ = fleet_plan
    doc = json.loads((out / "plan.json").read_text())
    fleet = doc["platform"]["fleet"]
    hover = doc["stages"]["platform"]["hover_s"]
    tracks = {}
    for s in fleet["sorties"]:  # every leg as planned, with its duration, from the sortie's start
        legs = tuple(Leg(points_m=np.asarray(p, float), duration_s=d) for p, d in s["legs"])
        tracks.setdefault(s["vehicle"], []).append((s["start_s"], legs))
    assert set(tracks) == {1, 2, 3}
    sims = {v: _simulate(legs, hover) for v, legs in tracks.items()}
    end = max(v["end_s"] for v in fleet["vehicles"])
    t = np.arange(0.0, end + 1.0, 0.05)
    for a, b in itertools.combinations(sims, 2):
        gap = np.linalg.norm(_position(sims[a], t) - _position(sims[b], t), axis=1)
        assert gap.min() >= fleet["separation_m"], (a, b, gap.min())
    # and the sortie paths the summary exporter wrote are those legs
    summary = json.loads((out / "mission_ardupilot_summary.json").read_text())
    assert [(s["vehicle"], s["start_s"]) for s in summary["sorties"]] == \
        [(s["vehicle"], round(s["start_s"], 1)) for s in fleet["sorties"]]
