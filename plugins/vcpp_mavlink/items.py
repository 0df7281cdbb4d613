"""Mission items exactly as MAVLink's MISSION_ITEM_INT carries them (one per autopilot command)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace

from pymavlink.dialects.v20 import common as mav

NAV_WAYPOINT = mav.MAV_CMD_NAV_WAYPOINT
NAV_TAKEOFF = mav.MAV_CMD_NAV_TAKEOFF
NAV_RTL = mav.MAV_CMD_NAV_RETURN_TO_LAUNCH
NAV_LAND = mav.MAV_CMD_NAV_LAND
CONDITION_YAW = mav.MAV_CMD_CONDITION_YAW
GIMBAL_PITCHYAW = mav.MAV_CMD_DO_GIMBAL_MANAGER_PITCHYAW
MOUNT_CONTROL = mav.MAV_CMD_DO_MOUNT_CONTROL
DIGICAM_CONTROL = mav.MAV_CMD_DO_DIGICAM_CONTROL
IMAGE_START_CAPTURE = mav.MAV_CMD_IMAGE_START_CAPTURE
CHANGE_SPEED = mav.MAV_CMD_DO_CHANGE_SPEED
FENCE_VERTEX_INCLUSION = mav.MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION
SET_ROI_WPNEXT_OFFSET = mav.MAV_CMD_DO_SET_ROI_WPNEXT_OFFSET

FRAME_GLOBAL = mav.MAV_FRAME_GLOBAL
FRAME_RELATIVE_ALT = mav.MAV_FRAME_GLOBAL_RELATIVE_ALT
FRAME_MISSION = mav.MAV_FRAME_MISSION
POSITION_FRAMES = (FRAME_GLOBAL, FRAME_RELATIVE_ALT, mav.MAV_FRAME_GLOBAL_INT,
                   mav.MAV_FRAME_GLOBAL_RELATIVE_ALT_INT)

POSITION_DO_COMMANDS = (mav.MAV_CMD_DO_SET_HOME, mav.MAV_CMD_DO_LAND_START, mav.MAV_CMD_DO_REPOSITION,
                        mav.MAV_CMD_DO_SET_ROI_LOCATION, mav.MAV_CMD_DO_SET_ROI)


def carries_position(command: int) -> bool:
    """Does the command's x/y hold a latitude/longitude (NAV_*, fence and rally points, a few DO_*)?
    ArduPilot reports every other command in frame 0 (GLOBAL) although x/y are plain params."""
    return command < 100 or 5000 <= command < 5200 or command in POSITION_DO_COMMANDS


MISSION = mav.MAV_MISSION_TYPE_MISSION
FENCE = mav.MAV_MISSION_TYPE_FENCE
RALLY = mav.MAV_MISSION_TYPE_RALLY

NAN = float("nan")


@dataclass(frozen=True)
class MissionItem:
    """One item. ``x``/``y`` are latitude/longitude in 1e7 degrees for position frames, else
    integer params 5/6; ``z`` is altitude in metres (relative to home in FRAME_RELATIVE_ALT) or
    param 7."""

    command: int
    frame: int = FRAME_MISSION
    param1: float = 0.0
    param2: float = 0.0
    param3: float = 0.0
    param4: float = 0.0
    x: int = 0
    y: int = 0
    z: float = 0.0
    autocontinue: int = 1
    mission_type: int = MISSION
    via_float: bool = field(default=False, compare=False)  # read back as MISSION_ITEM (float32 lat/lon)

    @property
    def params(self) -> tuple[float, float, float, float]:
        return (self.param1, self.param2, self.param3, self.param4)

    @property
    def has_position(self) -> bool:
        return self.frame in POSITION_FRAMES and carries_position(self.command)

    @property
    def lat_deg(self) -> float:
        return self.x / 1e7

    @property
    def lon_deg(self) -> float:
        return self.y / 1e7

    @property
    def name(self) -> str:
        entry = mav.enums["MAV_CMD"].get(self.command)
        return entry.name.removeprefix("MAV_CMD_") if entry else str(self.command)

    def with_(self, **changes) -> "MissionItem":
        return replace(self, **changes)


def e7(deg: float) -> int:
    """Degrees to MAVLink's 1e7-degree integers (rounded to nearest, about 1 cm)."""
    return int(round(deg * 1e7))


def same_float(a: float, b: float, tol: float) -> bool:
    """Equal within ``tol``; NaN equals NaN (MAVLink's 'unused')."""
    if math.isnan(a) or math.isnan(b):
        return math.isnan(a) and math.isnan(b)
    return abs(a - b) <= tol
