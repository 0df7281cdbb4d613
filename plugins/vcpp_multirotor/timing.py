"""Flight time of a multirotor: straight-line lower bounds, and the jerk-limited flown time."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, kw_only=True)
class Speeds:
    """Horizontal and vertical speeds are flown together, so a segment takes the longer of the two;
    the heading turn runs during the leg, so a leg takes at least the turn time. A lower bound of
    the flown time (no acceleration): the tour solvers' and the roadmap's cost."""

    cruise_m_s: float
    climb_m_s: float
    descent_m_s: float
    yaw_rate_deg_s: float

    def segment_s(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """Elementwise time of straight segments a -> b, arrays (..., 3)."""
        d = np.asarray(b, float) - np.asarray(a, float)
        horizontal = np.hypot(d[..., 0], d[..., 1]) / self.cruise_m_s
        vertical = np.where(d[..., 2] >= 0, d[..., 2] / self.climb_m_s, -d[..., 2] / self.descent_m_s)
        return np.maximum(horizontal, vertical)

    def delta_s(self, dx: float, dy: float, dz: float) -> float:
        """``segment_s`` for one displacement, in plain floats (the roadmap's inner loop)."""
        vertical = dz / self.climb_m_s if dz >= 0 else -dz / self.descent_m_s
        return max(math.hypot(dx, dy) / self.cruise_m_s, vertical)

    def polyline_s(self, points: np.ndarray) -> float:
        points = np.asarray(points, float)
        return float(np.sum(self.segment_s(points[:-1], points[1:])))

    def turn_s(self, yaw_change_deg: np.ndarray) -> np.ndarray:
        return np.asarray(yaw_change_deg, float) / self.yaw_rate_deg_s


ARDUCOPTER = {"accel_m_s2": 2.5, "accel_z_m_s2": 1.0, "jerk_m_s3": 1.0, "yaw_accel_deg_s2": 270.0,
              "land_speed_m_s": 0.5, "land_alt_low_m": 10.0, "rtl_loiter_s": 5.0}
"""ArduPilot Copter 4.7's defaults (its SITL's parameters): WPNAV_ACCEL, WPNAV_ACCEL_Z, WPNAV_JERK,
ATC_ACCEL_Y_MAX, LAND_SPEED, LAND_ALT_LOW, RTL_LOIT_TIME in metres, seconds and degrees."""

CORNER_HOLD_S = 1.0
"""Hold at a detour corner that may not be cut: ArduPilot stops at a waypoint only with a hold,
and keeps holds in whole seconds."""


@dataclass(frozen=True, kw_only=True)
class Kinematics:
    """How the autopilot flies a mission (defaults: ArduPilot Copter 4.7's parameters, read from
    its SITL: WPNAV_SPEED_UP/DN 250/150 cm/s, WPNAV_ACCEL 250 cm/s^2, WPNAV_ACCEL_Z 100 cm/s^2,
    WPNAV_JERK 1 m/s^3, ATC_ACCEL_Y_MAX 270 deg/s^2, LAND_SPEED 50 cm/s below LAND_ALT_LOW 10 m,
    RTL_LOIT_TIME 5 s). Every leg between two stops (shots, the take-off point, the point above
    home) is an S-curve along each straight segment: speed, acceleration and jerk limited along
    the track by the horizontal and vertical limits (ArduPilot's ``kinematic_limit``); at a
    pass-through point the next segment's acceleration overlaps the previous one's braking.
    ``stop_s`` is the settle per stop before the hold starts, ``land_detect_s`` the time from
    touching down to disarming; both calibrated on SITL flights (BENCHMARKS.md)."""

    speeds: Speeds
    accel_m_s2: float
    accel_z_m_s2: float
    jerk_m_s3: float
    yaw_accel_deg_s2: float
    land_speed_m_s: float
    land_alt_low_m: float
    rtl_loiter_s: float
    stop_s: float = 1.0
    land_detect_s: float = 1.0
    wind_m_s: float = 0.0

    def path_s(self, points: np.ndarray, stops: np.ndarray | None = None) -> float:
        """Time from rest at points[0] to rest at points[-1] through the points between; a point
        flagged in ``stops`` (per point) is a stop with a hold of ``CORNER_HOLD_S``."""
        if stops is not None and np.any(stops[1:-1]):
            cut = [0] + [i for i in range(1, len(points) - 1) if stops[i]] + [len(points) - 1]
            return sum(self.path_s(points[i:j + 1]) for i, j in zip(cut[:-1], cut[1:])) + CORNER_HOLD_S * (len(cut) - 2)
        p = np.asarray(points, float).reshape(-1, 3)
        d = np.diff(p, axis=0)
        lengths = np.linalg.norm(d, axis=1)
        keep = lengths > 1e-9
        if not keep.any():
            return 0.0
        total, prev_brake = 0.0, 0.0
        for delta, length in zip(d[keep], lengths[keep]):
            v, a = self._limits(delta / length)
            t, ramp = rest_to_rest_s(length, v, a, self.jerk_m_s3)
            total += t - min(prev_brake, ramp)
            prev_brake = ramp
        return total + self.stop_s

    def corner_cut_m(self, before: np.ndarray, corner: np.ndarray, after: np.ndarray) -> float:
        """How far the flown track may leave the polyline at a pass-through corner: the autopilot
        starts the next segment while braking on this one, so for the overlap (the shorter of the
        two ramps, R) the track is the sum of both motions; half-way through it has cut
        ``s * sin(turn)`` (s = distance braked in the last R/2; turns past 90 deg count as 90).
        Against ArduPilot SITL (missions 01, 30-32, turns of 18-84 deg) this is 0.6-1.4x the
        measured cut; ``position_error_m`` is added on top (BENCHMARKS.md)."""
        u, w = np.asarray(corner, float) - before, np.asarray(after, float) - corner
        lu, lw = float(np.linalg.norm(u)), float(np.linalg.norm(w))
        if lu < 1e-9 or lw < 1e-9:
            return 0.0
        turn = math.acos(max(-1.0, min(1.0, float(u @ w) / (lu * lw))))
        ramp = min(rest_to_rest_s(lu, *self._limits(u / lu), self.jerk_m_s3)[1],
                   rest_to_rest_s(lw, *self._limits(w / lw), self.jerk_m_s3)[1])
        a, j, half = min(self._limits(u / lu)[1], self._limits(w / lw)[1]), self.jerk_m_s3, ramp / 2.0
        t1 = min(half, a / j)
        braked = j * t1 ** 3 / 6.0 + (j * t1 * t1 / 2.0) * (half - t1) + a * (half - t1) ** 2 / 2.0
        return braked * math.sin(min(turn, math.pi / 2.0))

    def corner_cut_bound_m(self) -> float:
        """The largest ``corner_cut_m`` of any corner: a right angle between two long segments."""
        far = 10.0 * self.speeds.cruise_m_s ** 2
        return self.corner_cut_m(np.array([-far, 0.0, 0.0]), np.zeros(3), np.array([0.0, far, 0.0]))

    def turn_s(self, yaw_change_deg: float) -> float:
        """A heading change at the mission's yaw rate, with the yaw acceleration limit."""
        w, alpha = self.speeds.yaw_rate_deg_s, self.yaw_accel_deg_s2
        change = abs(float(yaw_change_deg))
        if change <= 0:
            return 0.0
        if change < w * w / alpha:
            return 2.0 * math.sqrt(change / alpha)
        return change / w + w / alpha

    def takeoff_s(self, height_m: float) -> float:
        return self.path_s(np.array([[0.0, 0.0, 0.0], [0.0, 0.0, height_m]]))

    def landing_s(self, height_m: float, rtl: bool = True) -> float:
        """From rest ``height_m`` above home to disarmed: RTL's loiter, the descent at the
        descent speed down to ``land_alt_low_m``, then at ``land_speed_m_s``."""
        h = max(float(height_m), 0.0)
        high = max(h - self.land_alt_low_m, 0.0)
        fast = self.path_s(np.array([[0.0, 0.0, h], [0.0, 0.0, h - high]])) - self.stop_s if high > 0 else 0.0
        slow = (h - high) / self.land_speed_m_s
        return (self.rtl_loiter_s if rtl else 0.0) + fast + slow + self.land_detect_s

    def _limits(self, unit: np.ndarray) -> tuple[float, float]:
        """Speed and acceleration along a unit direction within the horizontal and vertical limits."""
        s = self.speeds
        h, z = math.hypot(unit[0], unit[1]), float(unit[2])
        v_xy = max(s.cruise_m_s - self.wind_m_s, 1e-3)
        v = kinematic_limit(h, z, v_xy, s.climb_m_s, s.descent_m_s)
        a = kinematic_limit(h, z, self.accel_m_s2, self.accel_z_m_s2, self.accel_z_m_s2)
        return v, a


def kinematic_limit(h: float, z: float, xy_max: float, up_max: float, down_max: float) -> float:
    """The largest magnitude along (h, z) (h horizontal, z vertical part of a unit vector) whose
    horizontal part is <= xy_max and vertical part within the up / down limits."""
    out = math.inf
    if h > 1e-9:
        out = xy_max / h
    if z > 1e-9:
        out = min(out, up_max / z)
    elif z < -1e-9:
        out = min(out, down_max / -z)
    return out


def rest_to_rest_s(length_m: float, v_max: float, a_max: float, j_max: float) -> tuple[float, float]:
    """(time, ramp time) of a jerk-limited rest-to-rest move over ``length_m``: the closed form of
    the 7-phase S-curve (ramp = the time to reach the peak speed, the same to brake)."""

    def ramp_s(v: float) -> float:
        return v / a_max + a_max / j_max if v * j_max >= a_max * a_max else 2.0 * math.sqrt(v / j_max)

    full = ramp_s(v_max)
    if length_m >= v_max * full:
        return length_m / v_max + full, full
    # peak speed vp < v_max with vp * ramp(vp) = length
    vp = (length_m * math.sqrt(j_max) / 2.0) ** (2.0 / 3.0)
    if vp * j_max >= a_max * a_max:
        k = a_max / j_max
        vp = a_max * (-k + math.sqrt(k * k + 4.0 * length_m / a_max)) / 2.0
    ramp = ramp_s(vp)
    return 2.0 * ramp, ramp
