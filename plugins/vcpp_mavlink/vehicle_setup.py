"""The vehicle set-up a mission needs (ArduPilot): fence enabled at the mission's ceiling, camera and gimbal."""

from __future__ import annotations

import math

from vcpp_mavlink import items as it
from vcpp_mavlink.items import MissionItem
from vcpp_mavlink.link import VehicleLink
from vcpp_mavlink.params import read_params, set_params

FENCE_TYPE_ALT_MAX, FENCE_TYPE_POLYGON = 1, 4
CAMERA_COMMANDS = (it.DIGICAM_CONTROL, it.IMAGE_START_CAPTURE)
GIMBAL_COMMANDS = (it.GIMBAL_PITCHYAW, it.MOUNT_CONTROL)


def fence_ceiling_m(mission: list[MissionItem], max_altitude_m: float | None) -> float:
    """FENCE_ALT_MAX for the mission: the plan's ceiling, else its highest item rounded up (m above home)."""
    if max_altitude_m is not None:
        return float(max_altitude_m)
    rel = [i.z for i in mission if i.has_position and i.frame in (it.FRAME_RELATIVE_ALT, 6)]
    return float(math.ceil(max(rel, default=0.0)) + 5.0)


def wanted_fence_params(current: dict, ceiling_m: float) -> dict[str, float]:
    """The fence parameters to change so the uploaded polygon and the ceiling are enforced."""
    want = {}
    kind = int(current.get("FENCE_TYPE") or 0)
    if kind & (FENCE_TYPE_ALT_MAX | FENCE_TYPE_POLYGON) != FENCE_TYPE_ALT_MAX | FENCE_TYPE_POLYGON:
        want["FENCE_TYPE"] = float(kind | FENCE_TYPE_ALT_MAX | FENCE_TYPE_POLYGON)
    if current.get("FENCE_ALT_MAX") is None or abs(current["FENCE_ALT_MAX"] - ceiling_m) > 0.01:
        want["FENCE_ALT_MAX"] = ceiling_m
    if current.get("FENCE_ENABLE") != 1.0:
        want["FENCE_ENABLE"] = 1.0
    return want


def prepare_vehicle(link: VehicleLink, mission: list[MissionItem], fence_sent: bool, ceiling_m: float,
                    apply: bool) -> list[str]:
    """Read the vehicle's fence, camera and gimbal parameters; set the fence ones when ``apply``
    (the user's consent), else say exactly which to set. Returns warning lines (empty: ready)."""
    names = ["FENCE_ENABLE", "FENCE_TYPE", "FENCE_ALT_MAX", "CAM1_TYPE", "MNT1_TYPE"]
    current = read_params(link, names)
    lines = []
    if fence_sent:
        want = wanted_fence_params(current, ceiling_m)
        if want and apply:
            set_params(link, want)
            lines.append("set " + ", ".join(f"{k}={v:g}" for k, v in want.items()) + " (--set-fence-params)")
        elif want:
            lines.append("WARNING: the geofence is uploaded but not enforced; set "
                         + " ".join(f"{k}={v:g}" for k, v in want.items())
                         + " on the vehicle, or re-run with --set-fence-params")
    if any(i.command in CAMERA_COMMANDS for i in mission) and current.get("CAM1_TYPE") == 0.0:
        lines.append("WARNING: CAM1_TYPE = 0 (no camera): the mission's shutter commands will do nothing; "
                     "configure the camera (CAM1_TYPE, e.g. 1 = servo)")
    if any(i.command in GIMBAL_COMMANDS for i in mission) and current.get("MNT1_TYPE") == 0.0:
        lines.append("WARNING: MNT1_TYPE = 0 (no gimbal): the mission's gimbal commands will do nothing; "
                     "configure the mount (MNT1_TYPE, e.g. 1 = servo)")
    return lines
