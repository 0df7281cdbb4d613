"""Dense replay of a sampled joint trajectory: collisions and position/velocity/acceleration/jerk limits."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .collision import CollisionChecker
from .timing import Limits


@dataclass
class ReplayResult:
    samples: int = 0
    collision_checks: int = 0
    first_collision_s: float | None = None
    colliding_pairs: list = field(default_factory=list)
    worst_ratio: dict = field(default_factory=dict)      # quantity -> max |value| / limit
    violations: list = field(default_factory=list)       # one line each
    min_clearance_m: float | None = None                 # smallest pair distance over the samples
    min_clearance_s: float | None = None
    min_clearance_pair: tuple[str, str] | None = None

    @property
    def passed(self) -> bool:
        return self.first_collision_s is None and not self.violations


def replay(checker: CollisionChecker, limits: Limits, t: np.ndarray, q: np.ndarray, v: np.ndarray,
           a: np.ndarray, *, step_rad: float = 0.0175, rel_tol: float = 1e-6) -> ReplayResult:
    """Check every sample and the straight joint-space pieces between samples (at ``step_rad``);
    velocities, accelerations and jerks are also re-derived from differences of the samples,
    so a file whose columns disagree with its positions is caught too."""
    res = ReplayResult(samples=len(t))
    arm = checker.arm
    dt = np.diff(t)
    if np.any(dt <= 0):
        res.violations.append("time stamps are not strictly increasing")
        return res
    _limit(res, "position_low", arm.lower_rad - q, 0.0, "below lower position limit", t, tol=1e-9)
    _limit(res, "position_high", q - arm.upper_rad, 0.0, "above upper position limit", t, tol=1e-9)
    checks = {
        "velocity": (np.abs(v), limits.velocity, t),
        "acceleration": (np.abs(a), limits.acceleration, t),
        "velocity_from_positions": (np.abs(np.diff(q, axis=0)) / dt[:, None], limits.velocity, t[1:]),
        "acceleration_from_velocities": (np.abs(np.diff(v, axis=0)) / dt[:, None], limits.acceleration, t[1:]),
        "jerk_from_accelerations": (np.abs(np.diff(a, axis=0)) / dt[:, None], limits.jerk, t[1:]),
    }
    for name, (values, lim, times) in checks.items():
        ratio = values / lim
        res.worst_ratio[name] = float(ratio.max()) if ratio.size else 0.0
        bad = np.argwhere(ratio > 1.0 + rel_tol)
        if len(bad):
            k, j = bad[0]
            res.violations.append(f"{name} of {arm.joint_names[j]} at t={times[k]:.4f} s is "
                                  f"{values[k, j]:.6g} (limit {lim[j]:.6g})")
    _collisions(res, checker, t, q, step_rad)
    _clearance(res, checker, t, q)
    return res


def _clearance(res: ReplayResult, checker: CollisionChecker, t, q) -> None:
    """The closest approach of any checked pair (robot/cell and robot/robot, scanner included)."""
    for k in range(len(t)):
        gap, pair = checker.clearance(q[k])
        if res.min_clearance_m is None or gap < res.min_clearance_m:
            res.min_clearance_m, res.min_clearance_s, res.min_clearance_pair = gap, float(t[k]), pair


def _limit(res, key, excess, lim, text, t, tol):
    bad = np.argwhere(excess > tol)
    res.worst_ratio[key] = float(excess.max()) if excess.size else 0.0
    if len(bad):
        k, j = bad[0]
        res.violations.append(f"joint {j} {text} at t={t[k]:.4f} s by {excess[k, j]:.3g} rad")


def _collisions(res: ReplayResult, checker: CollisionChecker, t, q, step_rad: float) -> None:
    before = checker.queries
    for k in range(len(t)):
        if not checker.free(q[k]):
            res.first_collision_s = float(t[k])
            res.colliding_pairs = checker.colliding_pairs(q[k])
            break
        if k + 1 < len(t) and np.max(np.abs(q[k + 1] - q[k])) > step_rad:
            n = int(np.ceil(np.max(np.abs(q[k + 1] - q[k])) / step_rad))
            hit = next((i for i in range(1, n) if not checker.free(q[k] + (q[k + 1] - q[k]) * i / n)), None)
            if hit is not None:
                qh = q[k] + (q[k + 1] - q[k]) * hit / n
                res.first_collision_s = float(t[k] + (t[k + 1] - t[k]) * hit / n)
                res.colliding_pairs = checker.colliding_pairs(qh)
                break
    res.collision_checks = checker.queries - before
