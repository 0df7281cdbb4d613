"""The timed cycle home -> viewpoints -> home: ruckig segments, dwells at viewpoints, scan triggers."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .timing import Limits, Segment, sample


@dataclass(frozen=True, kw_only=True, eq=False)
class CycleTrajectory:
    """``segments`` timed on one clock; ``scan_times_s[i]`` is when the robot, at rest at the
    i-th viewpoint, triggers the scan (it then dwells ``inspection_s``); ``leg_bounds`` are the
    (start, end) segment indices of each leg."""
    joint_names: tuple[str, ...]
    segments: tuple[Segment, ...]
    scan_times_s: np.ndarray
    inspection_s: float
    home: np.ndarray
    configurations: np.ndarray
    limits: Limits
    leg_bounds: tuple[tuple[int, int], ...]
    leg_durations_s: tuple[float, ...]

    @property
    def duration_s(self) -> float:
        end = self.segments[-1].start_s + self.segments[-1].duration_s if self.segments else 0.0
        last_scan = self.scan_times_s[-1] + self.inspection_s if len(self.scan_times_s) else 0.0
        return float(max(end, last_scan))

    def sample(self, rate_hz: float, knots: bool = False, stamp_ns: bool = False
               ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Times (k,) and positions, velocities, accelerations (k, n) at ``rate_hz``; the end
        time is always included. ``knots``: also every time the jerk of some joint switches, so
        that between two samples every joint is one cubic polynomial (cubic and quintic
        interpolation of the samples then reproduce the motion), and no grid time within
        ``GRID_CLEAR_S`` of a switch (it would only add a span too short for float64 data, see
        interpolation.py). ``stamp_ns``: every time rounded to whole nanoseconds (what a ROS
        time stamp holds) before sampling, so the values belong to the stamps."""
        dt = 1.0 / rate_hz
        times = np.arange(0.0, self.duration_s, dt)
        times = np.append(times, self.duration_s) if not len(times) or times[-1] < self.duration_s - 1e-12 else times
        rounded = (lambda x: np.round(x * 1e9) / 1e9) if stamp_ns else (lambda x: x)  # noqa: E731
        if knots:
            switches = _merge(rounded(self.knots_s()), rounded(self.duration_s))
            times = np.union1d(switches, _clear_of(rounded(times), switches, min(GRID_CLEAR_S, 0.25 * dt)))
        else:
            times = rounded(times)
        q, v, a = sample(list(self.segments), times, self.home)
        return times, q, v, a

    def knots_s(self) -> np.ndarray:
        """Segment ends, dwell ends and the phase switches of every joint's jerk profile (s)."""
        out = [0.0, self.duration_s] + [t + self.inspection_s for t in self.scan_times_s]
        for seg in self.segments:
            out.append(seg.start_s)
            for dof in seg.trajectory.profiles:
                for profile in dof:
                    brake = float(profile.brake.duration)
                    out += list(seg.start_s + np.cumsum([0.0, *profile.brake.t])[: 3])
                    out += list(seg.start_s + brake + np.cumsum([0.0, *profile.t]))
            out.append(seg.start_s + seg.duration_s)
        return np.array(out)


SAME_SWITCH_S = 1e-7
"""Switch times closer than this are one switch computed twice (a segment's end and its last
phase's end differ by float rounding); every ruckig phase of missions 40/41 lasts >= 12 us."""
GRID_CLEAR_S = 1e-3
"""Grid times closer than this to a switch are left out (at most a quarter grid step)."""


def _merge(times: np.ndarray, end_s: float) -> np.ndarray:
    times = np.unique(np.clip(times, 0.0, end_s))
    keep = [times[0]]
    for t in times[1:]:
        if t - keep[-1] >= SAME_SWITCH_S:
            keep.append(t)
    if keep[-1] != times[-1]:
        keep[-1] = times[-1]  # the end stamp stays exact
    return np.array(keep)


def _clear_of(grid: np.ndarray, switches: np.ndarray, gap_s: float) -> np.ndarray:
    """The grid times at least ``gap_s`` from every switch (``switches`` sorted)."""
    i = np.searchsorted(switches, grid)
    before = np.abs(grid - switches[np.clip(i - 1, 0, len(switches) - 1)])
    after = np.abs(switches[np.clip(i, 0, len(switches) - 1)] - grid)
    return grid[np.minimum(before, after) >= gap_s]


def build_cycle(travel, nodes: np.ndarray, joint_names: list[str], limits: Limits) -> CycleTrajectory:
    """Time the tour through ``nodes``: each leg segment by segment, a dwell at each viewpoint."""
    from vcpp.stages.travel import HOME

    nodes = np.asarray(nodes, int)
    stops = [HOME] + list(nodes) + [HOME]
    segments: list[Segment] = []
    scans, bounds, durations = [], [], []
    t = 0.0
    for k, (a, b) in enumerate(zip(stops[:-1], stops[1:])):
        path = travel.path(int(a), int(b))
        if path is None:
            raise RuntimeError(f"no collision-free motion between nodes {a} and {b}")
        first = len(segments)
        leg = travel.planner.timed(path, t)
        segments += leg
        leg_time = sum(s.duration_s for s in leg)
        durations.append(leg_time)
        t += leg_time
        bounds.append((first, len(segments)))
        if k < len(nodes):
            scans.append(t)
            t += travel.inspection_s
    return CycleTrajectory(
        joint_names=tuple(joint_names), segments=tuple(segments), scan_times_s=np.array(scans),
        inspection_s=travel.inspection_s, home=travel.home.copy(),
        configurations=np.array([travel.config(int(n)) for n in nodes]).reshape(-1, len(travel.home)),
        limits=limits, leg_bounds=tuple(bounds), leg_durations_s=tuple(durations))
