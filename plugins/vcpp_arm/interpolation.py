"""Exported points re-interpolated as ros_control's joint_trajectory_controller does, checked on limits.

The controller interpolates consecutive points with a cubic polynomial when they carry positions
and velocities and with a quintic one when they also carry accelerations (Hermite conditions at
both ends); scipy's BPoly.from_derivatives builds exactly these polynomials.
"""
from __future__ import annotations

import numpy as np
from scipy.interpolate import BPoly

from .timing import Limits

CONTROLLER_RATE_HZ = 1000.0
"""The control rate the exported points are made for (and re-checked at)."""


def interpolate(t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray | None, times_s: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Position, velocity, acceleration, jerk (k, n) at ``times_s``: cubic when ``a`` is None,
    else quintic, per joint between consecutive points."""
    out = np.zeros((4, len(times_s), q.shape[1]))
    for j in range(q.shape[1]):
        ends = np.stack([q[:, j], v[:, j]] + ([] if a is None else [a[:, j]]), axis=1)
        poly = BPoly.from_derivatives(t, ends)
        for d in range(4):
            out[d, :, j] = poly.derivative(d)(times_s) if d else poly(times_s)
    return out[0], out[1], out[2], out[3]


def worst_ratios(t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray, lower: np.ndarray,
                 upper: np.ndarray, limits: Limits, rate_hz: float = CONTROLLER_RATE_HZ) -> dict:
    """{"cubic"|"quintic": {quantity: max |value| / limit}} over the controller ticks and the
    points; positions as the largest excursion beyond a limit (rad, 0 inside)."""
    ticks = np.union1d(np.arange(0.0, t[-1], 1.0 / rate_hz), t)
    out = {}
    for name, acc in (("cubic", None), ("quintic", a)):
        p, vel, ac, jerk = interpolate(t, q, v, acc, ticks)
        out[name] = {"position_excess_rad": float(max(0.0, (lower - p).max(), (p - upper).max())),
                     "velocity": float((np.abs(vel) / limits.velocity).max()),
                     "acceleration": float((np.abs(ac) / limits.acceleration).max()),
                     "jerk": float((np.abs(jerk) / limits.jerk).max())}
    return out
