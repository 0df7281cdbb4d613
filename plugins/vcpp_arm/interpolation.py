"""Exported points re-interpolated as ros_control's joint_trajectory_controller does, checked on limits.

The controller interpolates consecutive points with a cubic polynomial when they carry positions
and velocities and with a quintic one when they also carry accelerations (Hermite conditions at
both ends); scipy's BPoly.from_derivatives builds exactly these polynomials.

Limits are checked exactly, up to what float64 points can say. A span of length h turns an
error e in an end value into up to C e / h^3 of jerk (C = 12 cubic, 60 quintic; acceleration
and velocity feel it as 1 / h^2 and 1 / h). ``float_allowance`` bounds that per tick from the
span's own data (16 ulps of each joint's largest value, the time stamps' rounding, and for
nanosecond stamps the up to 0.5 ns a jerk switch moved), and a limit counts as held when
|value| <= limit + allowance. For jerk that bound is only useful on spans that are not too short:
at |q| = 2 rad and the bundled arm's 61 rad/s^3 (joints 1-3) it is 7e-6 of the limit on a 1 ms
span (cubic 1.4e-6), 0.7 % on 100 us (0.14 %), but 4.0 x the limit on a 12 us span (cubic 0.81 x):
**a ruckig phase of ~12 us cannot have its jerk checked from float64 points** (a jerk several
times the limit would pass there); its position, velocity and acceleration still are, to ~5e-5
of their limits. Grid times within 1 ms of a switch are left out (trajectory.GRID_CLEAR_S), so
only a span between two jerk switches (one joint's ruckig phase, or two joints' switches that
close) can be that short; ``worst_ratios`` reports the largest jerk allowance
as a fraction of the limit (``jerk_allowance``), so every export says how exactly its jerk was
checked (tools/bench_arm.py --interpolation measures it on the demo and mission cycles).
"""
from __future__ import annotations

from functools import lru_cache

import numpy as np
from scipy.interpolate import BPoly

from .timing import Limits

CONTROLLER_RATE_HZ = 1000.0
"""The control rate the exported points are made for (and re-checked at)."""
SAMPLE_ROUNDING_ULPS = 16.0
"""Error of a sampled position/velocity/acceleration in units of the roundoff of the joint's
largest |value| (ruckig evaluates each phase's cubic from the phase's start state, the spline
adds its own roundings): 4 was too few for 2 of 40 random tours of mission 41, 8 enough for 40
tours of each of missions 40 (two seeds) and 41; twice that is used."""
ROUNDOFF = np.finfo(float).eps / 2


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


@lru_cache(maxsize=2)
def _basis_peaks(orders: int) -> np.ndarray:
    """(2 * orders, 4): max over s in [0, 1] of |d-th derivative| of the unit Hermite basis
    function of each end value (p0, v0[, a0], p1, v1[, a1]); scaled to a span h, the basis of
    a k-th derivative end value times h^(k - d) is that span's d-th derivative sensitivity."""
    s = np.linspace(0.0, 1.0, 2001)
    peaks = np.zeros((2 * orders, 4))
    for slot in range(2 * orders):
        ends = np.zeros(2 * orders)
        ends[slot] = 1.0
        poly = BPoly.from_derivatives([0.0, 1.0], [ends[:orders], ends[orders:]])
        for d in range(4):
            peaks[slot, d] = np.abs(poly.derivative(d)(s) if d else poly(s)).max()
    return peaks


def float_allowance(t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray, quintic: bool,
                    ticks: np.ndarray, jerk_limit: np.ndarray, stamp_s: float = 0.0) -> np.ndarray:
    """(4, k, n) bound on position, velocity, acceleration and jerk errors at ``ticks`` that the
    float64 representation of the points (and stamps rounded by up to ``stamp_s``) can cause."""
    orders = 3 if quintic else 2
    peaks = _basis_peaks(orders)
    i = np.clip(np.searchsorted(t, ticks, side="right") - 1, 0, len(t) - 2)
    h = (t[i + 1] - t[i])[:, None]
    clock = ROUNDOFF * np.abs(t[i + 1])[:, None]  # a time stamp's own rounding
    values, rates = (q, v, a), (v, a, None)
    # a sample is computed from its segment's and phase's start states: its rounding is relative
    # to the largest magnitude along the way, bounded by the joint's largest over the trajectory
    scale = [np.abs(x).max(axis=0) for x in values]
    out = np.zeros((4, len(ticks), q.shape[1]))
    for k in range(orders):  # error of each end value: its rounding + the stamp's, times its rate
        for side, end in enumerate((i, i + 1)):
            e = SAMPLE_ROUNDING_ULPS * ROUNDOFF * scale[k]
            e = e + clock * (np.abs(rates[k][end]) if rates[k] is not None else jerk_limit)
            if stamp_s:  # a switch up to stamp_s inside the span: (jump <= 2 j) stamp^(3-k) / (3-k)!
                e = e + 2.0 * jerk_limit * stamp_s ** (3 - k) / (1.0, 1.0, 2.0, 6.0)[3 - k]
            for d in range(4):
                out[d] += peaks[side * orders + k, d] * h ** (k - d) * e
    if stamp_s:  # and the span's polynomial is the next phase's, extended back over the sliver
        for d in range(3):
            out[d] += 2.0 * jerk_limit * stamp_s ** (3 - d) / (6.0, 2.0, 1.0)[d]
    return out


def worst_ratios(t: np.ndarray, q: np.ndarray, v: np.ndarray, a: np.ndarray, lower: np.ndarray,
                 upper: np.ndarray, limits: Limits, rate_hz: float = CONTROLLER_RATE_HZ,
                 stamp_s: float = 0.0) -> dict:
    """{"cubic"|"quintic": {quantity: max |value| / limit}} over the controller ticks and the
    points, positions as the largest excursion beyond a limit (rad, 0 inside); ``held``: every
    value within its limit widened by ``float_allowance`` (what float64 points can say);
    ``jerk_allowance``: that widening's largest share of a jerk limit (above ~1 the points cannot
    show the jerk limit held, see the module docstring)."""
    ticks = np.union1d(np.arange(0.0, t[-1], 1.0 / rate_hz), t)
    caps = (limits.velocity, limits.acceleration, limits.jerk)
    out = {}
    for name, acc in (("cubic", None), ("quintic", a)):
        p, vel, ac, jerk = interpolate(t, q, v, acc, ticks)
        slack = float_allowance(t, q, v, a, acc is not None, ticks, limits.jerk, stamp_s)
        held = bool(np.all(p >= lower - slack[0]) and np.all(p <= upper + slack[0]))
        for value, cap, allowed in zip((vel, ac, jerk), caps, slack[1:]):
            held &= bool(np.all(np.abs(value) <= cap + allowed))
        out[name] = {"position_excess_rad": float(max(0.0, (lower - p).max(), (p - upper).max())),
                     "jerk_allowance": float((slack[3] / limits.jerk).max()),
                     "velocity": float((np.abs(vel) / limits.velocity).max()),
                     "acceleration": float((np.abs(ac) / limits.acceleration).max()),
                     "jerk": float((np.abs(jerk) / limits.jerk).max()),
                     "min_span_s": float(np.diff(t).min()), "held": held}
    return out
