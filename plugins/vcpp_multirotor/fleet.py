"""The `multirotor-fleet` platform: k multicopters from their own take-off points share the
viewpoints (min-max: the longest vehicle's time is minimised), each in battery sorties, with
start times staggered so that no two are ever closer than the separation distance."""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from vcpp.errors import StageError
from vcpp.model.scene import Scene
from vcpp.model.viewpoints import Viewpoints
from vcpp.options import Annotated, Ge
from vcpp.stages import HOME, FlightSortie, Leg, Route, Selection, StageContext

from vcpp_algorithms.tour import nearest_neighbour_2opt
from vcpp_multirotor.options import MultirotorOptions
from vcpp_multirotor.platform import MultirotorPlatform, _leg

Point3 = tuple[float, float, float]


@dataclass(frozen=True, kw_only=True)
class FleetOptions(MultirotorOptions):
    """``vehicles`` multicopters taking off from ``homes_m`` (one (e, n, u) each; the first is
    also the airspace's home), at least ``separation_m`` apart at all times; a battery swap at
    home takes ``swap_s``."""

    vehicles: Annotated[int, Ge(1)] = 1
    """number of multicopters sharing the viewpoints"""
    homes_m: tuple[Point3, ...] = ()
    """take-off point of each vehicle, local (east, north, up) metres; the first is also the airspace's home (empty: one vehicle from home_m)"""
    separation_m: Annotated[float, Ge(0)] = 10.0
    """least distance kept between any two vehicles at all times (start times are staggered for it)"""
    swap_s: Annotated[float, Ge(0)] = 60.0
    """time on the ground at home to swap a battery between two sorties"""

    def __post_init__(self) -> None:  # checks across fields
        super().__post_init__()
        if self.vehicles > 1 and len(self.homes_m) != self.vehicles:
            raise ValueError(f"homes_m: {self.vehicles} vehicles need {self.vehicles} take-off points, "
                             f"got {len(self.homes_m)}")
        homes = np.array(self.homes_m, float).reshape(-1, 3)
        for a, b in itertools.combinations(range(len(homes)), 2):
            if np.linalg.norm(homes[a] - homes[b]) < self.separation_m:
                raise ValueError(f"homes_m: take-off points {a + 1} and {b + 1} are closer than "
                                 f"separation_m = {self.separation_m:g} m")

    def base(self, home_m: Point3 | None) -> MultirotorOptions:
        """The single-vehicle options of one vehicle."""
        fields = {f.name: getattr(self, f.name) for f in dataclasses.fields(MultirotorOptions)}
        if home_m is not None:
            fields.update(home_m=tuple(home_m), home_latlon_deg=None)
        return MultirotorOptions(**fields)


class FleetPlatform(MultirotorPlatform):
    """``multirotor`` for several vehicles: the single tour is cut into one stretch per vehicle
    minimising the longest vehicle time, each vehicle re-tours its stretch from its own home and
    splits it into sorties; vehicles then start as soon as their timed tracks keep the
    separation from every vehicle started before (ground holds, checked at 0.5 s steps)."""

    name: ClassVar[str] = "multirotor-fleet"
    Options: ClassVar[type[FleetOptions]] = FleetOptions

    def __init__(self, options=None):
        super().__init__(options)
        homes = self.options.homes_m or (None,)
        first = self.options.base(homes[0])
        self.options = dataclasses.replace(self.options, home_m=first.home_m, home_latlon_deg=first.home_latlon_deg)
        self.vehicles = [MultirotorPlatform(self.options.base(h)) for h in homes]

    def route(self, scene: Scene, candidates: Viewpoints, selection: Selection, travel, ctx: StageContext) -> Route:
        travels = [v.travel_model(scene, candidates, ctx) for v in self.vehicles]
        chosen = np.asarray(selection.chosen, int)
        order = chosen if selection.ordered else chosen[self._tour(travels[0], chosen)]
        stretches = minmax_split(order, travels, self.options.hover_s)
        plans = [self._vehicle(v, travels[j], stretch) for j, (v, stretch) in enumerate(zip(self.vehicles, stretches))]
        o = self.options
        top_speed = float(np.hypot(o.cruise_speed_m_s, max(o.climb_speed_m_s, o.descent_speed_m_s)))
        starts = deconflict([p["track"] for p in plans], o.separation_m, top_speed)
        return self._assemble(scene, travels, plans, starts, order)

    def _vehicle(self, platform: MultirotorPlatform, travel, stretch: np.ndarray) -> dict:
        """One vehicle's own tour of its stretch from its home, in sorties, with its timed track."""
        if len(stretch):
            nodes = np.concatenate([[HOME], stretch])
            stretch = stretch[nearest_neighbour_2opt(travel.lower_bound_s(nodes[:, None], nodes[None, :]))]
        sorties, t, track = [], 0.0, []
        for start, stop in platform._sorties(travel, stretch):
            path = np.concatenate([[HOME], stretch[start:stop], [HOME]])
            legs = tuple(_leg(travel, int(a), int(b)) for a, b in zip(path[:-1], path[1:]))
            duration = sum(l.duration_s for l in legs) + travel.inspection_s * (stop - start)
            if sorties:
                t += self.options.swap_s
                track.append((t - self.options.swap_s, t, travel.home_m, travel.home_m))  # on the ground
            track += timed_legs(legs, travel.inspection_s, t)
            sorties.append({"visits": (start, stop), "legs": legs, "duration_s": duration, "start_s": t})
            t += duration
        return {"order": stretch, "sorties": sorties, "duration_s": t, "track": track, "home_m": travel.home_m}

    def _assemble(self, scene, travels, plans, starts, order) -> Route:
        parts, legs, visits, offset = [], [], [], 0
        for j, (p, start) in enumerate(zip(plans, starts)):
            for s in p["sorties"]:
                a, b = s["visits"]
                parts.append(FlightSortie(visits=(a + offset, b + offset), legs=s["legs"], duration_s=s["duration_s"],
                                          vehicle=j + 1, home_m=p["home_m"], start_s=s["start_s"] + start))
                legs.extend(s["legs"])
            visits.append(p["order"])
            offset += len(p["order"])
        full = np.concatenate(visits) if visits else np.zeros(0, int)
        if not legs:
            legs = [_leg(travels[0], HOME, HOME)]
        longest = max(p["duration_s"] + s for p, s in zip(plans, starts))
        single = self._single_s(travels[0], order)
        closest = min((min_separation_m(plans[a]["track"], plans[b]["track"], starts[a], starts[b])
                       for a, b in itertools.combinations(range(len(plans)), 2)), default=np.inf)
        fleet = {"sorties": [{"vehicle": q.vehicle, "start_s": q.start_s,
                              "legs": [[l.points_m.tolist(), l.duration_s] for l in q.legs]} for q in parts],
                 "vehicles": [{"vehicle": j + 1, "home_m": p["home_m"].tolist(), "start_s": s,
                               "flight_s": p["duration_s"], "end_s": s + p["duration_s"],
                               "viewpoints": len(p["order"]), "sorties": len(p["sorties"])}
                              for j, (p, s) in enumerate(zip(plans, starts))],
                 "longest_vehicle_s": longest, "single_vehicle_s": single,
                 "single_vehicle_s_per_vehicle": single / len(plans),
                 "separation_m": self.options.separation_m, "min_separation_m": closest}
        return Route(order=full, legs=tuple(legs), home_m=travels[0].home_m,
                     travel_s=float(sum(l.duration_s for l in legs)),
                     inspection_s=travels[0].inspection_s * len(full), nodes=full.copy(),
                     platform_json={"fleet": fleet},
                     flight=self.flight(scene, parts, separation_m=self.options.separation_m))

    def _single_s(self, travel, order: np.ndarray) -> float:
        """What one vehicle (the first) would fly for the whole tour, sorties and swaps included."""
        total, n = 0.0, 0
        for start, stop in self.vehicles[0]._sorties(travel, order):
            path = np.concatenate([[HOME], order[start:stop], [HOME]])
            total += sum(travel.leg_s(int(a), int(b)) for a, b in zip(path[:-1], path[1:]))
            total += travel.inspection_s * (stop - start)
            n += 1
        return total + self.options.swap_s * max(n - 1, 0)


def minmax_split(order: np.ndarray, travels: list, hover_s: float, rotations: int = 24) -> list[np.ndarray]:
    """Cut the closed tour ``order`` into one consecutive stretch per vehicle, minimising the
    longest vehicle time home -> stretch -> home (lower-bound legs, hover included; battery
    returns are added afterwards). Tries ``rotations`` starting points and every assignment of
    vehicles to stretches (k <= 4), each by bisection on the longest time with greedy cuts."""
    k, n = len(travels), len(order)
    if k == 1 or n == 0:
        return [order] + [order[:0]] * (k - 1)
    home = np.full(n, HOME)
    out_s = np.array([t.lower_bound_s(home, order) for t in travels])  # (k, n) home j -> visit
    back_s = np.array([t.lower_bound_s(order, home) for t in travels])
    step = travels[0].lower_bound_s(order, np.roll(order, -1))  # visit i -> i + 1 (cyclic)
    best: tuple[float, list[np.ndarray]] = (np.inf, [])
    perms = list(itertools.permutations(range(k))) if k <= 4 else [tuple(range(k))]
    for r in sorted({int(x) for x in np.linspace(0, n, min(rotations, n), endpoint=False)}):
        idx = np.roll(np.arange(n), -r)
        prefix = np.concatenate([[0.0], np.cumsum(step[idx][:-1])])
        for perm in perms:
            t, cuts = _bisect(out_s[:, idx], back_s[:, idx], prefix, hover_s, perm)
            if t < best[0]:
                stretches = [order[idx[a:b]] for a, b in zip(cuts[:-1], cuts[1:])]
                mine = [None] * k
                for pos, j in enumerate(perm):
                    mine[j] = stretches[pos]
                best = (t, mine)
    return best[1]


def _bisect(out_s, back_s, prefix, hover_s, perm, iterations: int = 40):
    """(longest time, cut positions) for one rotation and one vehicle order."""
    n = len(prefix)

    def stretch_s(j: int, a: int) -> np.ndarray:  # vehicle j flying visits a..b-1, for b = a+1..n
        b = np.arange(a + 1, n + 1)
        return out_s[j, a] + prefix[b - 1] - prefix[a] + hover_s * (b - a) + back_s[j, b - 1]

    def cuts_for(limit: float) -> list[int]:  # each vehicle takes as much as fits; the last, the rest
        cuts = [0]
        for pos, j in enumerate(perm):
            a = cuts[-1]
            if a == n or pos == len(perm) - 1:
                cuts.append(n)
                continue
            ok = np.flatnonzero(stretch_s(j, a) <= limit)
            cuts.append(a + 1 + int(ok[-1]) if len(ok) else a)
        return cuts

    def longest(cuts: list[int]) -> float:
        return max((float(stretch_s(j, a)[b - a - 1]) if b > a else 0.0)
                   for j, a, b in zip(perm, cuts[:-1], cuts[1:]))

    best = cuts_for(np.inf)  # the first vehicle flies everything
    lo, hi = 0.0, longest(best)
    for _ in range(iterations):
        mid = (lo + hi) / 2
        cuts = cuts_for(mid)
        if longest(cuts) <= mid:
            hi, best = mid, cuts
        else:
            lo = mid
    return longest(best), best


Segment = tuple[float, float, np.ndarray, np.ndarray]  # (t0, t1, p0, p1): straight at constant speed


def timed_legs(legs: tuple[Leg, ...], hover_s: float, t0: float) -> list[Segment]:
    """The timed track of a sortie: each leg's polyline flown with time proportional to length
    over its duration, then a hover at the shot (every leg but the last ends at a viewpoint)."""
    out, t = [], t0
    for i, leg in enumerate(legs):
        pts = np.asarray(leg.points_m, float)
        seg = np.linalg.norm(np.diff(pts, axis=0), axis=1)
        total = seg.sum()
        for (p, q), d in zip(zip(pts[:-1], pts[1:]), seg):
            dt = leg.duration_s * (d / total if total > 0 else 1.0 / max(len(seg), 1))
            out.append((t, t + dt, p, q))
            t += dt
        if i < len(legs) - 1:
            out.append((t, t + hover_s, pts[-1], pts[-1]))
            t += hover_s
    return out


def position_at(track: list[Segment], times: np.ndarray) -> np.ndarray:
    """(m, 3) positions at ``times``; before the first segment and after the last the vehicle
    stands at the track's first / last point (its home)."""
    t0 = np.array([s[0] for s in track])
    t1 = np.array([s[1] for s in track])
    p0 = np.array([s[2] for s in track])
    p1 = np.array([s[3] for s in track])
    k = np.clip(np.searchsorted(t1, times, side="left"), 0, len(track) - 1)
    span = np.where(t1[k] > t0[k], t1[k] - t0[k], 1.0)
    u = np.clip((times - t0[k]) / span, 0.0, 1.0)[:, None]
    return p0[k] + u * (p1[k] - p0[k])


def min_separation_m(a: list[Segment], b: list[Segment], start_a: float, start_b: float,
                     step_s: float = 0.5) -> float:
    """Smallest distance between two vehicles flying their tracks from their start times, sampled
    every ``step_s`` from the first start to the last landing (standing at home before and after)."""
    if not a or not b:
        return np.inf
    lo = min(start_a + a[0][0], start_b + b[0][0])
    hi = max(start_a + a[-1][1], start_b + b[-1][1])
    times = np.arange(lo, hi + step_s, step_s)
    d = np.linalg.norm(position_at(a, times - start_a) - position_at(b, times - start_b), axis=1)
    return float(d.min())


def deconflict(tracks: list[list[Segment]], separation_m: float, speed_m_s: float = 0.0,
               hold_step_s: float = 5.0, max_hold_s: float = 36_000.0, step_s: float = 0.5) -> list[float]:
    """Start time of each vehicle: the first keeps 0; each next one waits on the ground in
    ``hold_step_s`` steps until its whole track keeps ``separation_m`` from every vehicle started
    before. A waiting vehicle stands at its home, which is checked too. Tracks are compared every
    ``step_s``; two vehicles at ``speed_m_s`` at most close in by ``speed_m_s * step_s`` between
    two samples, so that much is added to the distance required at the samples."""
    required = separation_m + speed_m_s * step_s if separation_m > 0 else 0.0
    starts: list[float] = []
    for j, track in enumerate(tracks):
        t = 0.0
        while any(min_separation_m(tracks[i], track, starts[i], t, step_s) < required for i in range(j)):
            t += hold_step_s
            if t > max_hold_s:
                raise StageError(f"vehicle {j + 1} cannot start within {max_hold_s:g} s without coming "
                                 f"closer than separation_m = {separation_m:g} m to another vehicle")
        starts.append(t)
    return starts
