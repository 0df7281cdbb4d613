"""The multirotor's lazy travel model: straight-line lower bounds, exact collision-free legs cached."""

from __future__ import annotations

import numpy as np

from vcpp.errors import StageError
from vcpp.stages import HOME

from vcpp_multirotor.timing import Kinematics, Speeds

UNREACHABLE_S = 1.0e6
"""Travel time reported for a pair with no collision-free connection (kept finite for solvers)."""


class MultirotorTravel:
    """Nodes are the candidates (one node each). A leg from or to HOME climbs or descends
    vertically between home and the take-off point above it.

    ``lower_bound_s``: straight-line time at the speeds (and the heading turn), vectorised.
    ``travel_s``: the planned leg's flown time (``kinematics``: from rest to rest, through the
    detour's corners, the take-off from home and the landing at home included): the straight
    segment when it keeps the clearance, else the roadmap's detour; computed once per pair and
    cached. Without ``kinematics`` a leg takes its lower bound along the planned path."""

    def __init__(self, positions_m: np.ndarray, headings_deg: np.ndarray, home_m: np.ndarray,
                 takeoff_m: np.ndarray, speeds: Speeds, hover_s: float, planner,
                 kinematics: Kinematics | None = None):
        self.positions_m = np.asarray(positions_m, float)
        self.points = np.vstack([self.positions_m, takeoff_m[None]])  # HOME (-1) -> take-off point
        self.headings = np.concatenate([np.asarray(headings_deg, float), [np.nan]])
        self.home_m = np.asarray(home_m, float)
        self.takeoff_m = np.asarray(takeoff_m, float)
        self.node_candidate = np.arange(len(self.positions_m))
        self.inspection_s = float(hover_s)
        self.speeds = speeds
        self.kinematics = kinematics
        self.planner = planner
        self._paths: dict[tuple[int, int], np.ndarray | None] = {}
        self._cuts: dict[tuple[int, int], tuple[tuple, tuple]] = {}
        self.exact_calls = 0

    def lower_bound_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a, b = np.broadcast_arrays(np.asarray(a, int), np.asarray(b, int))
        t = self.speeds.segment_s(self.points[a], self.points[b])
        t = np.maximum(t, self._turn_s(a, b))
        t = t + np.where(a == HOME, self._vertical_s(up=True), 0.0) + np.where(b == HOME, self._vertical_s(up=False), 0.0)
        return np.where(a == b, 0.0, t)

    def travel_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a, b = np.broadcast_arrays(np.asarray(a, int), np.asarray(b, int))
        out = np.empty(a.shape, float)
        for idx in np.ndindex(a.shape):
            out[idx] = self.leg_s(int(a[idx]), int(b[idx]))
        return out

    def leg_s(self, a: int, b: int) -> float:
        if a == b:
            return 0.0
        path = self.leg_points(a, b)
        if path is None:
            return UNREACHABLE_S
        k = self.kinematics
        if k is None:
            return float(max(self.speeds.polyline_s(path), float(self._turn_s(np.array(a), np.array(b)))))
        up = float(self.takeoff_m[2] - self.home_m[2])
        lo, hi = (1 if a == HOME else 0), len(path) - (1 if b == HOME else 0)
        core = path[lo:hi]
        t = k.path_s(core, np.asarray(self.corner_stops(a, b))[lo:hi]) if len(core) > 1 else 0.0
        ha, hb = self.headings[a], self.headings[b]
        if not (np.isnan(ha) or np.isnan(hb)):
            t = max(t, k.turn_s(abs((hb - ha + 180.0) % 360.0 - 180.0)))
        t += (k.takeoff_s(up) if a == HOME else 0.0) + (k.landing_s(up) if b == HOME else 0.0)
        return float(t)

    def leg_points(self, a: int, b: int) -> np.ndarray | None:
        """Polyline from node a to node b (HOME: from/to the ground at home), or None."""
        key = (min(a, b), max(a, b))
        if key not in self._paths:
            self.exact_calls += 1
            self._paths[key] = self.planner.connect(self.points[key[0]], self.points[key[1]])
        core = self._paths[key]
        if core is None:
            return None
        if key != (a, b):
            core = core[::-1]
        if a == HOME:
            core = np.vstack([self.home_m, core])
        if b == HOME:
            core = np.vstack([core, self.home_m])
        return core

    def corner_cuts_m(self, a: int, b: int) -> tuple[float, ...]:
        """Per point of ``leg_points(a, b)``: how far the flown track may cut it (0 at stops: the
        leg's ends, the take-off point, the point above home and corners that must not be cut)."""
        key = (a, b)
        if key not in self._cuts:
            path = self.require_leg(a, b)
            cuts, stops = np.zeros(len(path)), np.zeros(len(path), bool)
            lo, hi = (2 if a == HOME else 1), len(path) - (2 if b == HOME else 1)
            if self.kinematics is not None:
                for i in range(lo, hi):
                    cuts[i] = self.kinematics.corner_cut_m(path[i - 1], path[i], path[i + 1])
                    if not self.planner.corner_clear(path, i, cuts[i]):
                        cuts[i], stops[i] = 0.0, True
            self._cuts[key] = (tuple(float(c) for c in cuts), tuple(bool(s) for s in stops))
        return self._cuts[key][0]

    def corner_stops(self, a: int, b: int) -> tuple[bool, ...]:
        """Per point of ``leg_points(a, b)``: a detour corner the vehicle must stop at, because
        cutting it would come closer than the clearance (flown with a hold, CORNER_HOLD_S)."""
        self.corner_cuts_m(a, b)
        return self._cuts[(a, b)][1]

    def require_leg(self, a: int, b: int) -> np.ndarray:
        path = self.leg_points(a, b)
        if path is None:
            name = lambda n: "home" if n == HOME else f"candidate {n}"
            raise StageError(f"no collision-free path from {name(a)} to {name(b)} within the roadmap "
                             "(raise max_altitude_m, widen the geofence or lower clearance_m)")
        return path

    def _turn_s(self, a, b) -> np.ndarray:
        ha, hb = self.headings[a], self.headings[b]
        change = np.abs((hb - ha + 180.0) % 360.0 - 180.0)
        return np.where(np.isnan(change), 0.0, self.speeds.turn_s(np.nan_to_num(change)))

    def _vertical_s(self, up: bool) -> float:
        dz = float(self.takeoff_m[2] - self.home_m[2])
        return dz / (self.speeds.climb_m_s if up else self.speeds.descent_m_s)
