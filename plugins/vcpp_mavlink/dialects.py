"""Mission items for a sortie in each autopilot's dialect (ArduPilot Copter, PX4)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from pymavlink.dialects.v20 import common as mav

from vcpp_mavlink import items as it
from vcpp_mavlink.flight import Sortie, Step
from vcpp_mavlink.items import MissionItem, e7

Firmware = Literal["ardupilot", "px4"]
FIRMWARE_ID = {"ardupilot": mav.MAV_AUTOPILOT_ARDUPILOTMEGA, "px4": mav.MAV_AUTOPILOT_PX4}
SPEED_GROUND = 1.0
CORNER_HOLD_S = 1.0  # the platform's hold at a corner that must not be cut (ArduPilot: whole seconds)


@dataclass(frozen=True, kw_only=True)
class ItemSettings:
    """What the items need besides the path: speeds, hold, gimbal and shutter commands, ending."""

    firmware: Firmware = "ardupilot"
    cruise_speed_m_s: float = 5.0
    yaw_rate_deg_s: float = 45.0
    hold_s: float = 1.0
    acceptance_radius_m: float = 0.5
    gimbal: Literal["gimbal-manager", "mount-control"] = "gimbal-manager"
    shutter: Literal["digicam", "image-capture"] = "digicam"
    end: Literal["rtl", "land"] = "rtl"


def sortie_items(sortie: Sortie, s: ItemSettings) -> list[MissionItem]:
    """Take-off first, speed, per point/shot items, RTL (or land at home) last. No home item:
    ``with_home`` adds ArduPilot's item 0."""
    lat, lon, _ = sortie.home_lat_lon_alt
    first_heading = sortie.steps[0].heading_deg if sortie.steps else 0.0
    out = [MissionItem(command=it.NAV_TAKEOFF, frame=it.FRAME_RELATIVE_ALT,
                       param4=_wrap180(first_heading) if s.firmware == "px4" else 0.0,
                       x=e7(lat), y=e7(lon), z=_alt(sortie.takeoff_rel_alt_m)),
           MissionItem(command=it.CHANGE_SPEED, param1=SPEED_GROUND, param2=s.cruise_speed_m_s,
                       param3=-1.0, param4=0.0)]
    photo = 0
    for step in sortie.steps:
        if step.shot is None:
            out.append(_waypoint(step, CORNER_HOLD_S if step.stop else 0.0, s))
            continue
        photo += 1
        out.extend(_shot_items(step, photo, s))
    if s.end == "land":
        out.append(MissionItem(command=it.NAV_LAND, frame=it.FRAME_RELATIVE_ALT,
                               param4=math.nan if s.firmware == "px4" else 0.0,
                               x=e7(lat), y=e7(lon), z=0.0))
    else:
        out.append(MissionItem(command=it.NAV_RTL))
    return out


def with_home(items: list[MissionItem], sortie: Sortie) -> list[MissionItem]:
    """ArduPilot's convention: item 0 is home (absolute altitude; the vehicle overwrites it)."""
    lat, lon, alt = sortie.home_lat_lon_alt
    home = MissionItem(command=it.NAV_WAYPOINT, frame=it.FRAME_GLOBAL, x=e7(lat), y=e7(lon), z=_alt(alt))
    return [home] + list(items)


def _shot_items(step: Step, photo: int, s: ItemSettings) -> list[MissionItem]:
    gimbal = _gimbal(step, s)
    shutter = _shutter(photo, s)
    if s.firmware == "px4":
        return [gimbal, _waypoint(step, s.hold_s, s), shutter]
    yaw = MissionItem(command=it.CONDITION_YAW, param1=round(step.heading_deg, 2) % 360.0,
                      param2=s.yaw_rate_deg_s, param3=0.0, param4=0.0)
    return [yaw, gimbal, _waypoint(step, s.hold_s, s), shutter]


def _waypoint(step: Step, hold_s: float, s: ItemSettings) -> MissionItem:
    if s.firmware == "ardupilot":
        hold = float(math.ceil(hold_s - 1e-9))  # Copter stores whole seconds
        yaw = 0.0  # Copter ignores param 4; the heading is the CONDITION_YAW before it
    else:
        hold, yaw = float(hold_s), _wrap180(step.heading_deg)
    return MissionItem(command=it.NAV_WAYPOINT, frame=it.FRAME_RELATIVE_ALT, param1=hold,
                       param2=s.acceptance_radius_m, param3=0.0, param4=yaw,
                       x=e7(step.lat_deg), y=e7(step.lon_deg), z=_alt(step.rel_alt_m))


def _gimbal(step: Step, s: ItemSettings) -> MissionItem:
    pitch, yaw = step.pitch_deg, _wrap180(step.heading_deg)
    if s.firmware == "ardupilot":  # Copter stores gimbal angles as whole degrees
        pitch, yaw = float(round(pitch)), float(round(yaw))
    if s.gimbal == "mount-control":
        return MissionItem(command=it.MOUNT_CONTROL, param1=pitch, param2=0.0, param3=yaw,
                           z=float(mav.MAV_MOUNT_MODE_MAVLINK_TARGETING))
    # earth-frame yaw (YAW_LOCK): the camera points where the plan says whatever the vehicle heading
    rate = 0.0 if s.firmware == "ardupilot" else math.nan  # Copter keeps rates in integers
    return MissionItem(command=it.GIMBAL_PITCHYAW, param1=pitch, param2=yaw, param3=rate,
                       param4=rate, x=mav.GIMBAL_MANAGER_FLAGS_YAW_LOCK, y=0, z=0.0)


def _shutter(photo: int, s: ItemSettings) -> MissionItem:
    if s.firmware == "ardupilot" and s.shutter == "digicam":
        return MissionItem(command=it.DIGICAM_CONTROL, x=1)  # param 5 'shoot' = 1
    return MissionItem(command=it.IMAGE_START_CAPTURE, param1=0.0, param2=0.0, param3=1.0,
                       param4=float(photo))


def _alt(v: float) -> float:
    return round(float(v), 2)  # autopilots store centimetres


def _wrap180(deg: float) -> float:
    return round((deg + 180.0) % 360.0 - 180.0, 2)
