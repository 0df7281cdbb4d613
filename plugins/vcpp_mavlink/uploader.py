"""Upload a mission (and its geofence) to a vehicle, read it back and compare."""

from __future__ import annotations

from dataclasses import dataclass, field

from pymavlink.dialects.v20 import common as mav

from vcpp.errors import VcppError
from vcpp_mavlink import items as it
from vcpp_mavlink.dialects import FIRMWARE_ID
from vcpp_mavlink.items import MissionItem, e7
from vcpp_mavlink.link import LinkError, VehicleLink
from vcpp_mavlink.transfer import Timing, download, upload
from vcpp_mavlink.verify import mismatches


@dataclass(frozen=True)
class UploadReport:
    target: tuple[int, int]
    mission_items: int
    fence_items: int
    notes: tuple[str, ...] = field(default=())


class WrongAutopilotError(VcppError):
    """The mission's dialect is not the vehicle's autopilot (nothing was sent; exit code 2)."""


def check_autopilot(link: VehicleLink, firmware: str) -> str | None:
    """Refuse a mission written for the other autopilot than the one the heartbeat names: PX4 and
    ArduPilot read the same items differently (ArduPilot's seq 0 is home, PX4's a take-off).
    Another autopilot (e.g. MAV_AUTOPILOT_GENERIC) is not refused; the returned note says so."""
    entry = mav.enums["MAV_AUTOPILOT"].get(link.autopilot)
    name = entry.name if entry else f"autopilot {link.autopilot}"
    if link.autopilot == FIRMWARE_ID[firmware]:
        return None
    if link.autopilot in FIRMWARE_ID.values():
        raise WrongAutopilotError(f"the mission is written for {firmware} but system {link.target_system} is "
                                  f"{name}; export it with firmware = \"{_firmware_of(link.autopilot)}\"")
    return f"the vehicle's heartbeat names {name}, not {firmware}: the dialect could not be checked"


def _firmware_of(autopilot: int) -> str:
    return next(k for k, v in FIRMWARE_ID.items() if v == autopilot)


def fence_items(polygon_lat_lon: list[tuple[float, float]]) -> list[MissionItem]:
    """An inclusion polygon as MAV_CMD_NAV_FENCE_POLYGON_VERTEX_INCLUSION items (param1 = count)."""
    n = len(polygon_lat_lon)
    return [MissionItem(command=it.FENCE_VERTEX_INCLUSION, frame=it.FRAME_GLOBAL, param1=float(n),
                        x=e7(lat), y=e7(lon), z=0.0, mission_type=it.FENCE) for lat, lon in polygon_lat_lon]


def send_and_verify(link: VehicleLink, mission: list[MissionItem], firmware: str,
                    fence: list[MissionItem] | None = None, timing: Timing = Timing()) -> UploadReport:
    """Fence first (so the mission is never active without it), then the mission; each is read
    back and compared. Any refusal, timeout or difference raises LinkError naming it."""
    notes = []
    for kind, items, mission_type in (("fence", fence, it.FENCE), ("mission", mission, it.MISSION)):
        if not items:
            continue
        result = upload(link, items, mission_type, timing)
        if not result["acked"]:
            notes.append(f"{kind}: the final MISSION_ACK was lost; the read-back decides")
        if result.get("busy"):
            notes.append(f"{kind}: the vehicle was busy {result['busy']} time(s) before accepting the transfer")
        if result["resends"] or result["restarts"]:
            notes.append(f"{kind}: {result['resends']} message(s) resent after timeouts, "
                         f"{result['restarts']} transfer restart(s)")
        back = download(link, mission_type, timing)
        diff = mismatches(items, back, firmware)
        if diff:
            more = f" (+{len(diff) - 1} more)" if len(diff) > 1 else ""
            raise LinkError(f"{kind} read-back differs from what was sent: {diff[0]}{more}")
    return UploadReport(target=(link.target_system, link.target_component), mission_items=len(mission),
                        fence_items=len(fence or ()), notes=tuple(notes))
