"""Read-back comparison within what each autopilot's mission storage keeps.

ArduPilot (measured on Copter 4.7 SITL, and AP_Mission's storage format): commands without a
position (DO_*, CONDITION_*, RTL) come back in frame 0 (MAV_FRAME_GLOBAL); NAV_WAYPOINT's param2
(acceptance radius) and the params listed in ``ARDUPILOT_DROPS`` come back 0; altitudes are kept
in whole centimetres, truncated (``int32(float32(z) * 100)``: 4.43 m comes back 4.42 m), params
as float32. PX4 keeps what it was sent (float32). Anything else is a
difference and is reported by item, field and both values."""

from __future__ import annotations

import math

import numpy as np

from vcpp_mavlink import items as it
from vcpp_mavlink.items import MissionItem, same_float

RELATIVE_FRAMES = {it.FRAME_RELATIVE_ALT, 6}  # GLOBAL_RELATIVE_ALT and its _INT alias
ALT_TOL_M = 1e-4
# Params ArduPilot Copter does not keep for these commands (read back as 0 or repacked).
ARDUPILOT_DROPS = {
    it.NAV_WAYPOINT: (2, 3, 4), it.NAV_TAKEOFF: (1, 2, 3, 4), it.NAV_RTL: (1, 2, 3, 4),
    it.NAV_LAND: (1, 2, 3, 4), it.CHANGE_SPEED: (4,), it.DIGICAM_CONTROL: (1, 2, 3, 4),
    it.GIMBAL_PITCHYAW: (3, 4), it.IMAGE_START_CAPTURE: (1, 2, 4), it.MOUNT_CONTROL: (4,),
}


def mismatches(sent: list[MissionItem], got: list[MissionItem], firmware: str) -> list[str]:
    """Differences as sentences ('item 5 (NAV_WAYPOINT): param1 2 != 3'); empty when they match.
    ArduPilot's item 0 is home, which the vehicle replaces with its own, so it is not compared."""
    if len(sent) != len(got):
        return [f"the vehicle holds {len(got)} items, {len(sent)} were sent"]
    out = []
    first = 1 if firmware == "ardupilot" else 0
    for seq in range(first, len(sent)):
        out.extend(_item_diff(seq, sent[seq], got[seq], firmware))
    return out


def _item_diff(seq: int, a: MissionItem, b: MissionItem, firmware: str) -> list[str]:
    label = f"item {seq} ({a.name})"
    if a.command != b.command:
        return [f"{label}: command {b.command} came back"]
    out = []
    if not _same_frame(a, b, firmware):
        out.append(f"{label}: frame {a.frame} sent, {b.frame} came back")
    drops = ARDUPILOT_DROPS.get(a.command, ()) if firmware == "ardupilot" else ()
    tol = 0.5 if firmware == "ardupilot" else 0.0
    for k, (pa, pb) in enumerate(zip(a.params, b.params), start=1):
        if k in drops:
            continue
        pa32, pb32 = float(np.float32(pa)), float(np.float32(pb))
        if not same_float(pa32, pb32, tol + 1e-6 * abs(pa32)):
            out.append(f"{label}: param{k} {pa:g} sent, {pb:g} came back")
    if not _same_position(a, b):
        out.append(f"{label}: x/y {a.x},{a.y} sent, {b.x},{b.y} came back")
    tol = ALT_TOL_M if a.has_position else 1e-6 * max(1.0, abs(a.z))
    if not (same_float(a.z, b.z, tol) or same_float(stored_z(a, firmware), b.z, tol)):
        out.append(f"{label}: z {a.z:g} sent, {b.z:g} came back")
    return out


def stored_z(item: MissionItem, firmware: str) -> float:
    """The altitude the autopilot keeps for ``item`` (ArduPilot: truncated centimetres)."""
    if firmware != "ardupilot" or not item.has_position or math.isnan(item.z):
        return item.z
    return math.trunc(float(np.float32(item.z) * np.float32(100.0))) / 100.0


def _same_frame(a: MissionItem, b: MissionItem, firmware: str) -> bool:
    if a.frame == b.frame or {a.frame, b.frame} <= RELATIVE_FRAMES:
        return True
    return firmware == "ardupilot" and not a.has_position and b.frame == it.FRAME_GLOBAL


def _same_position(a: MissionItem, b: MissionItem) -> bool:
    """Exact in 1e7 degrees; a float MISSION_ITEM read-back only keeps float32 degrees."""
    if a.x == b.x and a.y == b.y:
        return True
    if not (b.via_float and a.has_position):
        return False
    f = lambda v: np.float32(v / 1e7)
    return f(a.x) == f(b.x) and f(a.y) == f(b.y)
