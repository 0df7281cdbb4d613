"""Leg planner: a straight segment when it keeps the clearance, else a roadmap detour."""

from __future__ import annotations

import math

import numpy as np
import shapely
from shapely.prepared import prep

from vcpp_multirotor.collision import SceneCollider
from vcpp_multirotor.roadmap import Lattice, Roadmap
from vcpp_multirotor.timing import Kinematics, Speeds

MARGIN = 1.001  # plan slightly wider than the clearance so the exact checker never sees rounding
MAX_CELLS = 4_000_000


class LegPlanner:
    """Connects free points inside the flight volume (altitude band above the ground, geofence).
    With ``kinematics``, a detour's corners are flown through, cutting them by
    ``Kinematics.corner_cut_m``: both segments at a corner must then keep the clearance plus that
    cut, else the leg is planned again on a roadmap widened by the largest cut."""

    def __init__(self, collider: SceneCollider, speeds: Speeds, *, ground_z_m: float,
                 min_altitude_m: float, max_altitude_m: float, bounds_m: np.ndarray,
                 step_m: float, fence: shapely.Polygon | None = None, kinematics: Kinematics | None = None):
        self.collider = collider
        self.kinematics = kinematics
        self._wide: LegPlanner | None = None
        self._args = dict(speeds=speeds, ground_z_m=ground_z_m, min_altitude_m=min_altitude_m,
                          max_altitude_m=max_altitude_m, bounds_m=bounds_m, step_m=step_m, fence=fence)
        self.z_lo = ground_z_m + min_altitude_m
        self.z_hi = ground_z_m + max_altitude_m
        self.fence = fence
        self._fence = prep(fence) if fence is not None else None
        lattice = self._lattice(bounds_m, step_m)
        self._deep_radius_m = collider.radius_m + lattice.step_m * math.sqrt(3.0) / 2.0
        self._convex_fence = fence is None or fence.equals(fence.convex_hull)
        self.roadmap = Roadmap(lattice, self.point_free, self.segment_free, speeds.delta_s,
                               point_deep=self.point_deep)

    def point_free(self, p: np.ndarray) -> bool:
        if not (self.z_lo - 1e-9 <= p[2] <= self.z_hi + 1e-9):
            return False
        if self._fence is not None and not self._fence.contains(shapely.Point(p[0], p[1])):
            return False
        return self.collider.point_clear(p) and not bool(self.collider.inside(p[None])[0])

    def point_deep(self, p: np.ndarray) -> bool:
        """Free with the margin that makes every lattice edge from here free (convex fence only:
        then an edge between two points inside the fence stays inside)."""
        return self._convex_fence and self.point_free(p) and self.collider.point_clear(p, self._deep_radius_m)

    def segment_free(self, p: np.ndarray, q: np.ndarray) -> bool:
        if self._fence is not None and not self._fence.contains(shapely.LineString([p[:2], q[:2]])):
            if not np.allclose(p[:2], q[:2]):
                return False
        return self.collider.segment_clear(p, q)

    def connect(self, p: np.ndarray, q: np.ndarray) -> np.ndarray | None:
        path = self.roadmap.path(np.asarray(p, float), np.asarray(q, float))
        if path is None or len(path) <= 2 or self.kinematics is None or self.corners_clear(path):
            return path
        wide = self._widened().roadmap.path(np.asarray(p, float), np.asarray(q, float))
        return wide if wide is not None and self.corners_clear(wide) else path

    def corners_clear(self, path: np.ndarray) -> bool:
        """Both segments at each interior corner keep the clearance plus the corner's cut."""
        k = self.kinematics
        return all(self.corner_clear(path, i, k.corner_cut_m(path[i - 1], path[i], path[i + 1]))
                   for i in range(1, len(path) - 1))

    def corner_clear(self, path: np.ndarray, i: int, cut_m: float) -> bool:
        r = self.collider.radius_m + cut_m
        return self.collider.segment_clear(path[i - 1], path[i], r) and self.collider.segment_clear(path[i], path[i + 1], r)

    def _widened(self) -> "LegPlanner":
        if self._wide is None:
            c = self.collider
            wide = SceneCollider(c.mesh, c.radius_m + self.kinematics.corner_cut_bound_m(), parts=c.parts)
            self._wide = LegPlanner(wide, **self._args)
        return self._wide

    def _lattice(self, bounds_m: np.ndarray, step_m: float) -> Lattice:
        lo, hi = np.array(bounds_m[0], float), np.array(bounds_m[1], float)
        pad = 2.0 * step_m + self.collider.radius_m
        lo[:2] -= pad
        hi[:2] += pad
        lo[2], hi[2] = self.z_lo, min(self.z_hi, hi[2] + pad)
        if self.fence is not None:
            fx0, fy0, fx1, fy1 = self.fence.bounds
            lo[:2] = np.maximum(lo[:2], [fx0, fy0])
            hi[:2] = np.minimum(hi[:2], [fx1, fy1])
        step = float(step_m)
        shape = np.maximum(np.floor((hi - lo) / step).astype(int) + 1, 1)
        while int(np.prod(shape)) > MAX_CELLS:  # keep the lattice's index space bounded
            step *= 1.25
            shape = np.maximum(np.floor((hi - lo) / step).astype(int) + 1, 1)
        return Lattice(origin_m=lo, step_m=step, shape=tuple(int(v) for v in shape))


def default_step_m(clearance_m: float, bounds_m: np.ndarray) -> float:
    """Lattice spacing: fine enough to pass between buildings, coarse enough to stay fast."""
    extent = float(np.max(bounds_m[1] - bounds_m[0]))
    return max(clearance_m, extent / 40.0, 1.0) if math.isfinite(extent) else max(clearance_m, 1.0)
