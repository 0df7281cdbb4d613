"""Everything the flight exporters share: checked sorties, their items and the settings used."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np

from vcpp.geo import LocalFrame
from vcpp.model.plan import Plan
from vcpp.stages import Flight, FlightLimits
from vcpp.options import PLAIN_FILE_NAME, Annotated, Ge, Gt, Options
from vcpp_mavlink.dialects import ItemSettings, sortie_items
from vcpp_mavlink.flight import Sortie, plan_frame
from vcpp_mavlink.items import MissionItem
from vcpp_mavlink.safety import SafetyReport, check_sorties, plan_limits, safe_sorties


@dataclass(frozen=True, kw_only=True)
class FlightOptions(Options):
    """Options every flight exporter takes. Speeds, hold time and clearance default to the
    platform's (``route.flight``); set them here to override."""

    firmware: Literal["ardupilot", "px4"] = "ardupilot"
    """autopilot dialect of the mission items (ArduPilot Copter or PX4)"""
    gimbal: Literal["gimbal-manager", "mount-control"] = "gimbal-manager"
    """gimbal command per shot: DO_GIMBAL_MANAGER_PITCHYAW (earth-frame yaw lock) or DO_MOUNT_CONTROL (ArduPilot only)"""
    shutter: Literal["digicam", "image-capture"] | None = None
    """trigger per shot: DO_DIGICAM_CONTROL (ArduPilot only) or IMAGE_START_CAPTURE (none: digicam on ArduPilot, image-capture on PX4)"""
    end: Literal["rtl", "land"] = "rtl"
    """last item: return to launch (NAV_RTL) or land at home (NAV_LAND)"""
    stem: Annotated[str, PLAIN_FILE_NAME] = "mission"
    """start of every written file's name (mission_ardupilot.plan, mission.geojson ...)"""
    clearance_m: Annotated[float, Ge(0)] | None = None
    """least distance from any surface the exported flight is proven to keep (none: the platform's, from the plan)"""
    cruise_speed_m_s: Annotated[float, Gt(0)] | None = None
    """ground speed set by the mission's DO_CHANGE_SPEED after take-off (none: the platform's, from the plan)"""
    hold_s: Annotated[float, Ge(0)] | None = None
    """hold at each shot's waypoint, rounded up to whole seconds for ArduPilot (none: the platform's, from the plan)"""
    yaw_rate_deg_s: Annotated[float, Gt(0)] | None = None
    """turn rate of ArduPilot's CONDITION_YAW before each shot (none: the platform's, from the plan)"""
    acceptance_radius_m: Annotated[float, Ge(0)] = 0.5
    """distance from a waypoint at which the autopilot counts it as reached (NAV_WAYPOINT param 2)"""

    def __post_init__(self) -> None:
        if self.firmware == "px4" and self.gimbal == "mount-control":
            raise ValueError("gimbal: PX4 missions use 'gimbal-manager' (DO_GIMBAL_MANAGER_PITCHYAW)")
        if self.firmware == "px4" and self.shutter == "digicam":
            raise ValueError("shutter: PX4 missions use 'image-capture' (IMAGE_START_CAPTURE)")


@dataclass(frozen=True)
class FlightBundle:
    sorties: list[Sortie]
    items: list[list[MissionItem]]
    settings: ItemSettings
    safety: SafetyReport
    limits: FlightLimits
    frame: LocalFrame
    options: FlightOptions
    flight: Flight | None  # the platform's, None when the plan's platform does not fly

    def name(self, sortie: Sortie, ext: str) -> str:
        fleet = len({s.vehicle for s in self.sorties}) > 1
        own = [s for s in self.sorties if s.vehicle == sortie.vehicle]
        suffix = (f"_vehicle{sortie.vehicle}" if fleet else "") + ("" if len(own) == 1 else f"_sortie{sortie.number}")
        return f"{self.options.stem}_{self.options.firmware}{suffix}.{ext}"

    def vehicles(self) -> dict[int, list[int]]:
        """Each fleet vehicle's sortie indices; {} when one vehicle flies everything."""
        out: dict[int, list[int]] = {}
        for i, s in enumerate(self.sorties):
            out.setdefault(s.vehicle, []).append(i)
        return out if len(out) > 1 else {}

    def ceiling_m(self) -> float | None:
        """The plan's max_altitude_m (above the ground at home), the fence's ceiling."""
        return float(self.limits.max_altitude_m) if np.isfinite(self.limits.max_altitude_m) else None

    def fence_lat_lon(self) -> list[tuple[float, float]] | None:
        if self.limits.geofence_m is None:
            return None
        ring = np.column_stack([self.limits.geofence_m, np.zeros(len(self.limits.geofence_m))])
        return [(float(g[0]), float(g[1])) for g in self.frame.to_geodetic(ring)]


def flight_bundle(plan: Plan, o: FlightOptions) -> FlightBundle:
    """Check the plan (UnsafePlanError when it fails) and build every sortie's items."""
    frame = plan_frame(plan)
    flight = plan.route.flight
    sorties = safe_sorties(plan, o.clearance_m)
    limits = plan_limits(plan, o.clearance_m)
    settings = ItemSettings(
        firmware=o.firmware,
        cruise_speed_m_s=_pick(o.cruise_speed_m_s, flight and flight.cruise_speed_m_s, 5.0),
        yaw_rate_deg_s=_pick(o.yaw_rate_deg_s, flight and flight.yaw_rate_deg_s, 45.0),
        hold_s=_pick(o.hold_s, flight and flight.hold_s, 1.0),
        acceptance_radius_m=o.acceptance_radius_m,
        gimbal=o.gimbal,
        shutter=o.shutter or ("digicam" if o.firmware == "ardupilot" else "image-capture"),
        end=o.end,
    )
    items = [sortie_items(s, settings) for s in sorties]
    return FlightBundle(sorties=sorties, items=items, settings=settings,
                        safety=check_sorties(plan, sorties, limits), limits=limits, frame=frame, options=o,
                        flight=flight)


def _pick(option: float | None, platform: float | None, default: float) -> float:
    """The exporter's option, else the platform's setting, else ``default``."""
    return float(next(v for v in (option, platform, default) if v is not None))
