"""The `multirotor` platform's options (the mission's [platform] table)."""

from __future__ import annotations

from dataclasses import dataclass

from vcpp.options import Options

Pairs = tuple[tuple[float, float], ...]


@dataclass(frozen=True, kw_only=True)
class MultirotorOptions(Options):
    """Speeds in m/s, yaw rate in deg/s, altitudes in metres above the scene's ground, the
    geofence as a polygon of local (east, north) metres or (lat, lon) degrees, ``battery_s`` the
    flight time one battery allows (None: one sortie), ``hover_s`` the settle time per shot
    (the thesis's omega_0)."""

    home_m: tuple[float, float, float] | None = None
    """take-off and landing point, local (east, north, up) metres (default: 10 m + clearance beyond the scene's south-west corner, on the ground)"""
    home_latlon_deg: tuple[float, float] | None = None
    """take-off point as (lat, lon) degrees instead of home_m"""
    cruise_speed_m_s: float = 5.0
    """horizontal flight speed"""
    climb_speed_m_s: float = 2.5
    """vertical speed going up"""
    descent_speed_m_s: float = 1.5
    """vertical speed going down"""
    yaw_rate_deg_s: float = 45.0
    """turn rate between headings"""
    hover_s: float = 2.0
    """settle time per shot (the thesis's omega_0)"""
    min_altitude_m: float = 2.0
    """lowest camera altitude above the scene's ground"""
    max_altitude_m: float = 120.0
    """highest altitude above the scene's ground"""
    takeoff_altitude_m: float | None = None
    """altitude climbed to before leaving home (default: max(min_altitude_m, 2 x clearance_m, 5 m))"""
    clearance_m: float = 2.0
    """least distance from any surface for candidates and legs"""
    geofence_m: Pairs | None = None
    """polygon of local (east, north) metres the vehicle must stay inside (none: no fence)"""
    geofence_latlon_deg: Pairs | None = None
    """the geofence as (lat, lon) degrees instead of geofence_m"""
    battery_s: float | None = None
    """flight time one battery allows; longer tours are split into sorties (none: one sortie)"""
    roadmap_step_m: float | None = None
    """lattice spacing of the detour roadmap (default: max(clearance, scene extent / 40, 1 m))"""

    def __post_init__(self) -> None:
        for key in ("cruise_speed_m_s", "climb_speed_m_s", "descent_speed_m_s", "yaw_rate_deg_s"):
            if getattr(self, key) <= 0:
                raise ValueError(f"{key}: must be positive, got {getattr(self, key)}")
        if self.hover_s < 0 or self.clearance_m < 0:
            raise ValueError("hover_s, clearance_m: must be >= 0")
        if self.min_altitude_m < 0 or self.min_altitude_m >= self.max_altitude_m:
            raise ValueError(f"min_altitude_m: must be >= 0 and below max_altitude_m "
                             f"({self.min_altitude_m} vs {self.max_altitude_m})")
        if self.home_m is not None and self.home_latlon_deg is not None:
            raise ValueError("home_m: give home_m or home_latlon_deg, not both")
        if self.geofence_m is not None and self.geofence_latlon_deg is not None:
            raise ValueError("geofence_m: give geofence_m or geofence_latlon_deg, not both")
        for key in ("geofence_m", "geofence_latlon_deg"):
            fence = getattr(self, key)
            if fence is not None and len(fence) < 3:
                raise ValueError(f"{key}: a polygon needs at least 3 vertices, got {len(fence)}")
        if self.battery_s is not None and self.battery_s <= 0:
            raise ValueError(f"battery_s: must be positive, got {self.battery_s}")
        if self.takeoff_altitude_m is not None and not (
                self.min_altitude_m <= self.takeoff_altitude_m <= self.max_altitude_m):
            raise ValueError("takeoff_altitude_m: must lie within [min_altitude_m, max_altitude_m]")
        if self.roadmap_step_m is not None and self.roadmap_step_m <= 0:
            raise ValueError(f"roadmap_step_m: must be positive, got {self.roadmap_step_m}")
