"""The arm's travel model: nodes are configurations; exact times plan real motions lazily, cached."""
from __future__ import annotations

import numpy as np

from vcpp.stages.travel import HOME

from .motion import MotionPlanner
from .timing import Limits, segment_lower_bound_s

UNREACHABLE_S = 1.0e6
"""Travel time reported when no collision-free motion was found (keeps sums finite for solvers)."""
FULL_BOUNDS_MAX_NODES = 4000
"""Up to this many nodes (+ home) a query of at least that many pairs computes every pair's bound
once (<= 128 MB), so each solver's dense cost matrix is an index into it, not a recomputation."""


class ArmTravel:
    """``nodes`` (N, nq) configurations, ``node_candidate`` (N,), ``home`` (nq,).
    ``lower_bound_s`` is the slowest joint's closed-form rest-to-rest time (exact for a free
    straight segment); ``travel_s`` plans the motion (straight or RRT-connect) once per pair."""

    def __init__(self, nodes: np.ndarray, node_candidate: np.ndarray, home: np.ndarray,
                 limits: Limits, planner: MotionPlanner, inspection_s: float = 1.0,
                 cache: dict | None = None):
        self.nodes = np.asarray(nodes, float).reshape(-1, len(home))
        self.node_candidate = np.asarray(node_candidate, int)
        self.home = np.asarray(home, float)
        self.limits = limits
        self.planner = planner
        self.inspection_s = float(inspection_s)
        self._all = np.vstack([self.nodes, self.home[None, :]])  # HOME (-1) is the last row
        self._paths: dict[tuple[int, int], np.ndarray | None] = {}
        self._times: dict[tuple[int, int], float] = {}
        self._motions = cache if cache is not None else {}  # by configuration bytes, shared
        self._bounds: np.ndarray | None = None

    def config(self, node: int) -> np.ndarray:
        return self._all[node]

    def lower_bound_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a, b = np.asarray(a, int), np.asarray(b, int)
        if self._bounds is not None or (len(self._all) <= FULL_BOUNDS_MAX_NODES and a.size >= len(self._all)):
            return self.all_bounds_s()[a, b]
        return segment_lower_bound_s(self._all[a], self._all[b], self.limits)

    def all_bounds_s(self) -> np.ndarray:
        """(N+1, N+1) lower bounds between all nodes and home (last index), computed once."""
        if self._bounds is None:
            n = len(self._all)
            rows = max(1, 1_000_000 // n)
            bounds = np.empty((n, n))
            for start in range(0, n, rows):
                block = self._all[start:start + rows, None, :]
                bounds[start:start + rows] = segment_lower_bound_s(block, self._all[None, :, :], self.limits)
            self._bounds = bounds
        return self._bounds

    def travel_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        a, b = np.asarray(a, int), np.asarray(b, int)
        flat = [self._time(int(x), int(y)) for x, y in zip(a.ravel(), b.ravel())]
        return np.array(flat, float).reshape(a.shape)

    def path(self, a: int, b: int) -> np.ndarray | None:
        """(k, nq) waypoints from node ``a`` to node ``b`` (HOME allowed), or None."""
        key = self._key(a, b)
        self._time(a, b)
        path = self._paths[key]
        if path is None:
            return None
        return path if self._canon(a) <= self._canon(b) else path[::-1]

    @property
    def planned_pairs(self) -> int:
        return len(self._times)

    def _time(self, a: int, b: int) -> float:
        key = self._key(a, b)
        if key not in self._times:
            if key[0] == key[1]:
                self._paths[key], self._times[key] = np.array([self.config(a)] * 2), 0.0
            else:
                qa, qb = self._all[key[0]], self._all[key[1]]
                mkey = (qa.tobytes(), qb.tobytes())
                if mkey not in self._motions:
                    self._motions[mkey] = self.planner.connect(qa, qb)
                path = self._motions[mkey]
                self._paths[key] = path
                self._times[key] = UNREACHABLE_S if path is None else self.planner.path_time_s(path)
        return self._times[key]

    def _canon(self, node: int) -> int:
        return len(self.nodes) if node == HOME else node

    def _key(self, a: int, b: int) -> tuple[int, int]:
        ca, cb = self._canon(a), self._canon(b)
        return (ca, cb) if ca <= cb else (cb, ca)
