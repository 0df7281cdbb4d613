"""Jerk-limited timing: closed-form rest-to-rest times, and ruckig segments sampled as one trajectory."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import ruckig


@dataclass(frozen=True, kw_only=True)
class Limits:
    """Per-joint limits (n,): rad/s, rad/s^2, rad/s^3."""
    velocity: np.ndarray
    acceleration: np.ndarray
    jerk: np.ndarray


def rest_to_rest_s(distance: np.ndarray, lim: Limits) -> np.ndarray:
    """(..., n) -> (..., n) minimal time of a jerk-limited rest-to-rest move per joint (the
    seven-phase profile with its degenerate cases; what ruckig finds for one joint)."""
    d = np.abs(np.asarray(distance, float))
    v, a, j = lim.velocity, lim.acceleration, lim.jerk
    a_eff = np.minimum(a, np.sqrt(v * j))           # peak acceleration when cruising at v
    d_cruise = v * (v / a_eff + a_eff / j)            # shortest move that reaches v
    t_cruise = d / v + v / a_eff + a_eff / j
    d_acc = 2.0 * a**3 / j**2                          # shortest move that reaches a
    vp = 0.5 * a * (-a / j + np.sqrt((a / j) ** 2 + 4.0 * d / a))
    t_trap = 2.0 * (vp / a + a / j)
    t_tri = 4.0 * np.cbrt(d / (2.0 * j))
    return np.where(d >= d_cruise, t_cruise, np.where(d >= d_acc, t_trap, t_tri))


def segment_lower_bound_s(qa: np.ndarray, qb: np.ndarray, lim: Limits) -> np.ndarray:
    """(...,) time of the slowest joint between configurations (broadcasting over leading axes)."""
    return rest_to_rest_s(np.asarray(qb) - np.asarray(qa), lim).max(axis=-1)


@dataclass(frozen=True, eq=False)
class Segment:
    """One ruckig rest-to-rest motion starting at ``start_s``."""
    trajectory: ruckig.Trajectory
    start_s: float
    qa: np.ndarray
    qb: np.ndarray

    @property
    def duration_s(self) -> float:
        return float(self.trajectory.duration)


def plan_segment(qa: np.ndarray, qb: np.ndarray, lim: Limits, start_s: float = 0.0) -> Segment:
    """Phase-synchronised rest-to-rest motion: every joint follows the straight joint-space line."""
    n = len(qa)
    inp = ruckig.InputParameter(n)
    inp.current_position = list(map(float, qa))
    inp.target_position = list(map(float, qb))
    inp.current_velocity = inp.current_acceleration = [0.0] * n
    inp.target_velocity = inp.target_acceleration = [0.0] * n
    inp.max_velocity = list(map(float, lim.velocity))
    inp.max_acceleration = list(map(float, lim.acceleration))
    inp.max_jerk = list(map(float, lim.jerk))
    inp.synchronization = ruckig.Synchronization.Phase
    traj = ruckig.Trajectory(n)
    result = ruckig.Ruckig(n).calculate(inp, traj)
    if result not in (ruckig.Result.Working, ruckig.Result.Finished):
        raise RuntimeError(f"ruckig could not time the segment ({result})")
    return Segment(traj, start_s, np.asarray(qa, float), np.asarray(qb, float))


def plan_path(waypoints: np.ndarray, lim: Limits, start_s: float = 0.0) -> list[Segment]:
    """A polyline in joint space timed segment by segment (rest at each inner waypoint, so the
    motion stays on the checked segments)."""
    segments, t = [], start_s
    for qa, qb in zip(waypoints[:-1], waypoints[1:]):
        if np.max(np.abs(qb - qa)) < 1e-12:
            continue
        seg = plan_segment(qa, qb, lim, t)
        segments.append(seg)
        t += seg.duration_s
    return segments


def sample(segments: list[Segment], times_s: np.ndarray, q_rest: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities, accelerations (k, n) at ``times_s``; between/after segments the
    robot rests at the last reached configuration (``q_rest`` before the first)."""
    n = len(q_rest)
    pos, vel, acc = np.zeros((len(times_s), n)), np.zeros((len(times_s), n)), np.zeros((len(times_s), n))
    starts = np.array([s.start_s for s in segments])
    last = np.asarray(q_rest, float)
    for k, t in enumerate(times_s):
        i = int(np.searchsorted(starts, t, side="right")) - 1
        if i < 0:
            pos[k] = last if not segments else segments[0].qa
            continue
        seg = segments[i]
        local = t - seg.start_s
        if local >= seg.duration_s:
            pos[k] = seg.qb
            continue
        p, v, a = seg.trajectory.at_time(local)
        pos[k], vel[k], acc[k] = p, v, a
    return pos, vel, acc


def plan_blended(waypoints: np.ndarray, lim: Limits, free_segment, start_s: float = 0.0,
                 through_share: float = 0.5, lower: np.ndarray | None = None,
                 upper: np.ndarray | None = None) -> list[Segment] | None:
    """A polyline timed without stopping at inner waypoints: each joint keeps moving through a
    waypoint (at ``through_share`` of its speed limit) where both neighbouring segments move it the
    same way. The motion then leaves the checked polyline (ruckig may even back up to gain speed),
    so ``free_segment(qa, qb)`` must accept every piece between samples and every joint's exact
    extrema must stay within ``lower``/``upper``; None when not (use ``plan_path`` then)."""
    if len(waypoints) <= 2:
        return None
    n = waypoints.shape[1]
    d = np.diff(waypoints, axis=0)
    through = np.zeros_like(waypoints)
    same = np.sign(d[:-1]) * np.sign(d[1:]) > 0
    through[1:-1] = np.where(same, np.sign(d[1:]) * through_share * lim.velocity, 0.0)
    segments, t = [], start_s
    for k in range(len(waypoints) - 1):
        inp = ruckig.InputParameter(n)
        inp.current_position, inp.target_position = list(map(float, waypoints[k])), list(map(float, waypoints[k + 1]))
        inp.current_velocity, inp.target_velocity = list(map(float, through[k])), list(map(float, through[k + 1]))
        inp.current_acceleration = inp.target_acceleration = [0.0] * n
        inp.max_velocity, inp.max_acceleration = list(map(float, lim.velocity)), list(map(float, lim.acceleration))
        inp.max_jerk = list(map(float, lim.jerk))
        traj = ruckig.Trajectory(n)
        if ruckig.Ruckig(n).calculate(inp, traj) not in (ruckig.Result.Working, ruckig.Result.Finished):
            return None
        seg = Segment(traj, t, waypoints[k].copy(), waypoints[k + 1].copy())
        if not (_within(traj, lower, upper) and _trajectory_free(seg, free_segment)):
            return None
        segments.append(seg)
        t += seg.duration_s
    return segments


def _within(traj: ruckig.Trajectory, lower: np.ndarray | None, upper: np.ndarray | None) -> bool:
    """Every joint's exact position extrema (ruckig's) within the limits (no limits: True)."""
    if lower is None or upper is None:
        return True
    return all(lo <= e.min and e.max <= hi for e, lo, hi in zip(traj.position_extrema, lower, upper))


def _trajectory_free(seg: Segment, free_segment, samples_per_s: int = 200) -> bool:
    times = np.linspace(0.0, seg.duration_s, max(3, int(np.ceil(seg.duration_s * samples_per_s)) + 1))
    pts = [np.asarray(seg.trajectory.at_time(float(t))[0]) for t in times]
    return all(free_segment(a, b) for a, b in zip(pts[:-1], pts[1:]))


def time_path(waypoints: np.ndarray, lim: Limits, free_segment, start_s: float = 0.0,
              lower: np.ndarray | None = None, upper: np.ndarray | None = None) -> list[Segment]:
    """The faster of blended (when collision-free and within the joint limits) and rest-to-rest
    timing of a polyline."""
    rest = plan_path(waypoints, lim, start_s)
    blended = plan_blended(waypoints, lim, free_segment, start_s, lower=lower, upper=upper)
    if blended is None:
        return rest
    rest_s = sum(s.duration_s for s in rest)
    return blended if sum(s.duration_s for s in blended) < rest_s else rest
