"""The `multirotor` platform's options (the mission's [platform] table)."""

from __future__ import annotations

from dataclasses import dataclass

from vcpp.options import Annotated, Ge, Gt, Interval, LatLonDeg, MinLen, Options
from vcpp_multirotor.timing import ARDUCOPTER

Pairs = Annotated[tuple[tuple[float, float], ...], MinLen(3)]


@dataclass(frozen=True, kw_only=True)
class MultirotorOptions(Options):
    """Speeds in m/s, yaw rate in deg/s, altitudes in metres above the scene's ground, the
    geofence as a polygon of local (east, north) metres or (lat, lon) degrees, ``battery_s`` the
    flight time one battery allows (None: one sortie) of which ``battery_reserve`` is kept
    unused, ``hover_s`` the hold per shot (the thesis's omega_0). The flown time is modelled with
    the autopilot's acceleration (``accel_m_s2`` horizontal, ``accel_z_m_s2`` vertical), jerk and
    yaw acceleration limits (defaults: ArduPilot Copter's WPNAV_ACCEL, WPNAV_ACCEL_Z, WPNAV_JERK,
    ATC_ACCEL_Y_MAX; climb/descent: WPNAV_SPEED_UP/DN), its landing (LAND_SPEED below
    LAND_ALT_LOW, RTL_LOIT_TIME) and a steady head wind of ``wind_m_s`` on every leg.
    ``position_error_m``: how far the vehicle may stray from the planned path (GNSS and tracking);
    the clearance is planned and proven with it added."""

    home_m: tuple[float, float, float] | None = None
    """take-off and landing point, local (east, north, up) metres (default: 10 m + clearance beyond the scene's south-west corner, on the ground)"""
    home_latlon_deg: LatLonDeg | None = None
    """take-off point as (lat, lon) degrees instead of home_m (none: home_m, or its default)"""
    cruise_speed_m_s: Annotated[float, Gt(0)] = 5.0
    """horizontal flight speed"""
    climb_speed_m_s: Annotated[float, Gt(0)] = 2.5
    """vertical speed going up"""
    descent_speed_m_s: Annotated[float, Gt(0)] = 1.5
    """vertical speed going down"""
    yaw_rate_deg_s: Annotated[float, Gt(0)] = 45.0
    """turn rate between headings"""
    hover_s: Annotated[float, Ge(0)] = 2.0
    """settle time per shot (the thesis's omega_0)"""
    min_altitude_m: Annotated[float, Ge(0)] = 2.0
    """lowest camera altitude above the scene's ground"""
    max_altitude_m: float = 120.0
    """highest altitude above the scene's ground"""
    takeoff_altitude_m: float | None = None
    """altitude climbed to before leaving home (default: max(min_altitude_m, 2 x clearance_m, 5 m))"""
    clearance_m: Annotated[float, Ge(0)] = 2.0
    """least distance from any surface for candidates and legs"""
    geofence_m: Pairs | None = None
    """polygon of local (east, north) metres the vehicle must stay inside (none: no fence)"""
    geofence_latlon_deg: Pairs | None = None
    """the geofence as (lat, lon) degrees instead of geofence_m (none: geofence_m)"""
    battery_s: Annotated[float, Gt(0)] | None = None
    """flight time one battery allows; longer tours are split into sorties (none: one sortie)"""
    battery_reserve: Annotated[float, Interval(ge=0, lt=1)] = 0.2
    """share of battery_s a sortie keeps unused (its planned flown time is at most battery_s x (1 - reserve))"""
    roadmap_step_m: Annotated[float, Gt(0)] | None = None
    """lattice spacing of the detour roadmap (default: max(clearance, scene extent / 40, 1 m))"""
    accel_m_s2: Annotated[float, Gt(0)] = ARDUCOPTER["accel_m_s2"]
    """horizontal acceleration limit of the autopilot (ArduPilot WPNAV_ACCEL)"""
    accel_z_m_s2: Annotated[float, Gt(0)] = ARDUCOPTER["accel_z_m_s2"]
    """vertical acceleration limit (ArduPilot WPNAV_ACCEL_Z)"""
    jerk_m_s3: Annotated[float, Gt(0)] = ARDUCOPTER["jerk_m_s3"]
    """jerk limit of the S-curves (ArduPilot WPNAV_JERK)"""
    yaw_accel_deg_s2: Annotated[float, Gt(0)] = ARDUCOPTER["yaw_accel_deg_s2"]
    """yaw acceleration limit (ArduPilot ATC_ACCEL_Y_MAX)"""
    land_speed_m_s: Annotated[float, Gt(0)] = ARDUCOPTER["land_speed_m_s"]
    """final descent speed below land_alt_low_m (ArduPilot LAND_SPEED)"""
    land_alt_low_m: Annotated[float, Ge(0)] = ARDUCOPTER["land_alt_low_m"]
    """height above home below which the landing slows to land_speed_m_s (ArduPilot LAND_ALT_LOW)"""
    rtl_loiter_s: Annotated[float, Ge(0)] = ARDUCOPTER["rtl_loiter_s"]
    """hover above home before the landing (ArduPilot RTL_LOIT_TIME)"""
    wind_m_s: Annotated[float, Ge(0)] = 0.0
    """steady head wind assumed on every leg (slows the horizontal speed; a time margin)"""
    position_error_m: Annotated[float, Ge(0)] = 0.5
    """how far the vehicle may stray from the planned path (GNSS, tracking); added to the clearance"""

    def __post_init__(self) -> None:  # checks across fields (each field's range is declared)
        if self.wind_m_s >= self.cruise_speed_m_s:
            raise ValueError(f"wind_m_s: a head wind of {self.wind_m_s:g} m/s stops a vehicle cruising at "
                             f"{self.cruise_speed_m_s:g} m/s")
        if self.min_altitude_m >= self.max_altitude_m:
            raise ValueError(f"min_altitude_m: must be below max_altitude_m "
                             f"({self.min_altitude_m} vs {self.max_altitude_m})")
        if self.home_m is not None and self.home_latlon_deg is not None:
            raise ValueError("home_m: give home_m or home_latlon_deg, not both")
        if self.geofence_m is not None and self.geofence_latlon_deg is not None:
            raise ValueError("geofence_m: give geofence_m or geofence_latlon_deg, not both")
        if self.takeoff_altitude_m is not None and not (
                self.min_altitude_m <= self.takeoff_altitude_m <= self.max_altitude_m):
            raise ValueError("takeoff_altitude_m: must lie within [min_altitude_m, max_altitude_m]")
